"""Fast Downward's translator run in a resident process, call after call, with no state carried between calls.

Runs in the planner process (``server.py``) and in its fallback. The translator's options are parsed once; its
counters and once-only warnings are reset per call; its input may come from the request's texts instead of files;
its proof of unsolvability (the trivially unsolvable task it writes) is noticed and becomes exit code 10.
"""

from __future__ import annotations

import argparse
import functools
import io
from typing import Any

from egoagent.planning import fd_codes

_PROVEN_UNSOLVABLE: list[str] = []  # why the translator proved this call's task unsolvable
_OPTIONS: dict[str, Any] = {}  # the translator's options for "DOMAIN PROBLEM --sas-file SAS", parsed once


def translate(domain: str, problem: str, sas: str, texts: dict[str, str] | None = None) -> int:
    """The translator on the files (or on ``texts``, by file name); Fast Downward's exit code for the outcome."""
    from fast_downward.translate import main as translator
    from fast_downward.translate import options, pddl_parser
    from fast_downward.translate.pddl_parser import pddl_file, warning

    pddl_file.file_open = functools.partial(
        _open_text, texts or {}
    )  # the parser's hook for opening its input
    watch_unsolvable(translator)
    _PROVEN_UNSOLVABLE.clear()
    translator.simplified_effect_condition_counter = 0  # statistics it prints, kept per process
    translator.added_implied_precondition_counter = 0
    warning.printed_warnings.clear()  # each warning once per call, not once per process
    # What options.set_options([domain, problem, "--sas-file", sas]) sets, without building its parser again.
    options.options = argparse.Namespace(
        **{**parsed_options(), "domain": domain, "problem": problem, "sas_file": sas}
    )
    try:
        translator.main()
    except pddl_parser.ParseError as e:
        print(e)
        return fd_codes.TRANSLATE_INPUT_ERROR
    except MemoryError:
        return fd_codes.TRANSLATE_OUT_OF_MEMORY
    return fd_codes.TRANSLATE_UNSOLVABLE if _PROVEN_UNSOLVABLE else fd_codes.SUCCESS


def _open_text(texts: dict[str, str], name: str, *args: Any, **kwargs: Any) -> Any:
    """A file of the request's texts as a stream of lines, or a real file."""
    if name in texts:
        return io.StringIO(texts[name])
    return open(name, *args, **kwargs)  # noqa: SIM115 - the parser reads it to its end


def parsed_options() -> dict[str, Any]:
    if not _OPTIONS:
        from fast_downward.translate import options

        _OPTIONS.update(vars(options.get_arg_parser().parse_args(["DOMAIN", "PROBLEM", "--sas-file", "SAS"])))
    return _OPTIONS


def watch_unsolvable(translator: Any) -> None:
    """Note when the translator writes its trivially unsolvable task (it does so only when it proves that)."""
    write_unsolvable = translator.unsolvable_sas_task
    if getattr(write_unsolvable, "egoagent_watch", False):
        return

    def unsolvable_sas_task(msg: str) -> Any:
        _PROVEN_UNSOLVABLE.append(msg)
        return write_unsolvable(msg)

    unsolvable_sas_task.egoagent_watch = True  # type: ignore[attr-defined]
    translator.unsolvable_sas_task = unsolvable_sas_task
