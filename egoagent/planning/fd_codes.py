"""Fast Downward's exit codes and what each means for a planner call: the one place they are named.

The numbers are those of Fast Downward's driver (``driver/returncodes.py``); the final lines are the search
binary's last words before it exits with the code (its ``utils/system.cc``), which the planner server answers on
without waiting for the exit. A negative code is a process killed by that signal (``subprocess``'s convention).
"""

from __future__ import annotations

import signal
from typing import Literal

SUCCESS = 0
TRANSLATE_UNSOLVABLE = 10  # the translator proved the task unsolvable
SEARCH_UNSOLVABLE = 11  # an exhausted search proved it
SEARCH_UNSOLVED_INCOMPLETE = 12  # an incomplete search gave up
TRANSLATE_OUT_OF_MEMORY = 20
TRANSLATE_OUT_OF_TIME = 21
SEARCH_OUT_OF_MEMORY = 22
SEARCH_OUT_OF_TIME = 23
SEARCH_OUT_OF_MEMORY_AND_TIME = 24
TRANSLATE_CRITICAL_ERROR = 30
TRANSLATE_INPUT_ERROR = 31
SEARCH_CRITICAL_ERROR = 32
SEARCH_INPUT_ERROR = 33
SEARCH_UNSUPPORTED = 34

FINAL_LINES: dict[bytes, int] = {
    b"Solution found.": SUCCESS,
    b"Task is provably unsolvable.": SEARCH_UNSOLVABLE,
    b"Search stopped without finding a solution.": SEARCH_UNSOLVED_INCOMPLETE,
}

Outcome = Literal["solved", "unsolvable_proven", "unsolvable_incomplete", "timeout", "error"]

_TEXT = {
    TRANSLATE_OUT_OF_MEMORY: "the translator ran out of memory",
    SEARCH_OUT_OF_MEMORY: "the search ran out of memory",
    SEARCH_OUT_OF_MEMORY_AND_TIME: "the search ran out of memory and time",
    TRANSLATE_CRITICAL_ERROR: "the translator failed",
    TRANSLATE_INPUT_ERROR: "the translator could not read the PDDL",
    SEARCH_CRITICAL_ERROR: "the search failed",
    SEARCH_INPUT_ERROR: "the search could not read the translator's output",
    SEARCH_UNSUPPORTED: "the search does not support this task",
}


def outcome(code: int | None) -> Outcome:
    """What a call's exit code means; ``None`` is a call cut off at its deadline."""
    if code is None or code in (TRANSLATE_OUT_OF_TIME, SEARCH_OUT_OF_TIME):
        return "timeout"
    if code in (TRANSLATE_UNSOLVABLE, SEARCH_UNSOLVABLE):
        return "unsolvable_proven"
    if code == SEARCH_UNSOLVED_INCOMPLETE:
        return "unsolvable_incomplete"
    if code == SUCCESS:
        return "solved"
    return "error"


def describe(code: int | None) -> str:
    """A short phrase for a failing code, for the call's reason ("killed by SIGKILL", "ran out of memory")."""
    if code is None:
        return "the planner hit the time limit"
    if code < 0:
        try:
            name = signal.Signals(-code).name
        except ValueError:
            name = f"signal {-code}"
        return f"the planner process was killed by {name}"
    return _TEXT.get(code, f"the planner exited with code {code}")
