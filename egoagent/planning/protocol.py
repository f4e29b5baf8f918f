"""What a planner call asks of the planner process: one request type per kind, with named fields.

The caller (``client.py``) sends a request as one JSON line ``{"kind", "fields", "log", "texts"}``; the server
(``server.py``) reads it back into the same type. The fallback without a server runs one call as
``python -m egoagent.planning.server --once KIND FIELD...``, with the fields in their order here.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, ClassVar


@dataclass(frozen=True)
class FdCall:
    """Fast Downward: the translator on DOMAIN and PROBLEM into SAS, then the search binary, its plan to PLAN_FILE."""

    kind: ClassVar[str] = "fd"
    domain: str
    problem: str
    sas: str
    plan_file: str
    search: str  # the search binary's --search option
    binary: str  # the search binary
    search_log: str  # where the search's output goes


@dataclass(frozen=True)
class TranslateCall:
    """Fast Downward's translator alone."""

    kind: ClassVar[str] = "translate"
    domain: str
    problem: str
    sas: str


@dataclass(frozen=True)
class PyperplanCall:
    """pyperplan on STRIPS files; it prints its times and plan as one JSON line."""

    kind: ClassVar[str] = "pyperplan"
    domain: str
    problem: str
    search: str
    heuristic: str


@dataclass(frozen=True)
class UpCall:
    """UP's own path with an installed engine; it prints the outcome as one JSON line."""

    kind: ClassVar[str] = "up"
    domain: str
    problem: str
    engine: str
    timeout: str  # seconds, as text (it is a command-line argument in the fallback)


Call = FdCall | TranslateCall | PyperplanCall | UpCall
KINDS: dict[str, type[Any]] = {c.kind: c for c in (FdCall, TranslateCall, PyperplanCall, UpCall)}


def fields(call: Call) -> dict[str, str]:
    return dataclasses.asdict(call)


def decode(kind: str, values: dict[str, Any]) -> Call:
    """The request of ``kind`` with these fields; ``ValueError`` for an unknown kind or wrong fields."""
    cls = KINDS.get(kind)
    if cls is None:
        raise ValueError(f"unknown kind of planner call {kind!r}")
    names = [f.name for f in dataclasses.fields(cls)]
    if not isinstance(values, dict) or sorted(values) != sorted(names):
        raise ValueError(f"a {kind} call has the fields {names}")
    return cls(**{n: str(values[n]) for n in names})  # type: ignore[no-any-return]


def from_args(kind: str, args: list[str]) -> Call:
    """The request of ``kind`` from its fields in order (the ``--once`` command line)."""
    cls = KINDS.get(kind)
    if cls is None:
        raise ValueError(f"unknown kind of planner call {kind!r}")
    names = [f.name for f in dataclasses.fields(cls)]
    if len(args) != len(names):
        raise ValueError(f"a {kind} call takes {' '.join(n.upper() for n in names)}")
    return decode(kind, dict(zip(names, args, strict=True)))


def to_args(call: Call) -> list[str]:
    return list(fields(call).values())
