"""Episode traces: one JSON document per episode, versioned, validated against ``egoagent/schemas/trace.schema.json``.

Written atomically (temporary file in the same directory, then rename), so a killed run never leaves half a trace;
a trace that cannot be written (a read-only directory, a full disk) is a ``TraceWriteError``, one line, and leaves
no temporary file. Reading one refuses, in one line, a file that is not a trace.
"""

from __future__ import annotations

import functools
import json
import os
import tempfile
from pathlib import Path
from typing import Any, TypedDict

from egoagent.errors import UserError

SCHEMA_VERSION = 1
SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "trace.schema.json"


class TraceResult(TypedDict, total=False):
    """A trace's ``result``: the environment's judgement of the episode (the schema has every field)."""

    success: bool  # every goal condition met, by the environment's own judgement
    goal_conditions: dict[str, int]  # {"met": m, "total": n}
    path_length: int  # primitive steps taken
    expert_path_length: int | None  # the reference solution's length, None when unknown
    failures: int  # failed actions
    failure_mode: str | None  # one of egoagent.agent.domain.FAILURE_MODES, None on success
    reason: str  # why it ended, in words
    error: str | None
    reward: float | None  # BabyAI's summed reward; None where the environment has none
    stages: dict[str, int]  # {"done": d, "total": n}: an ordered goal's stages
    times: dict[str, float]  # seconds: simulator, planning, agent, total


class Trace(TypedDict, total=False):
    """One episode's trace as ``run_episode`` returns it (a plain dict of this shape) and ``egoagent run --trace``
    writes it: the schema ``egoagent/schemas/trace.schema.json`` (version ``SCHEMA_VERSION``) in Python types."""

    schema_version: int
    egoagent_version: str
    task: dict[str, Any]  # the task as given (``task_id`` and the task's fields)
    goal: str  # the goal pursued (ALFRED: a PDDL goal)
    config: dict[str, Any]  # the whole configuration
    seed: int
    faults: dict[str, Any]  # with sim.faults on: the settings, counts and every injected fault
    iterations: list[dict[str, Any]]  # each planning call: mode, plan, the call's record
    steps: list[dict[str, Any]]  # each primitive action: action, target, success, error
    result: TraceResult


@functools.cache
def schema() -> dict[str, Any]:
    return json.loads(SCHEMA_PATH.read_text())


class TraceWriteError(UserError):
    """The trace could not be written (the episode itself ran; its result was reported before this)."""


def validation_errors(trace: dict[str, Any]) -> list[str]:
    """Every way ``trace`` departs from the schema, as 'path: message' lines (empty when valid)."""
    import jsonschema

    v = jsonschema.Draft202012Validator(schema())
    try:
        return [_one_line(e) for e in v.iter_errors(trace)]
    except RecursionError:
        return ["(top): nested too deeply to check"]


def _one_line(e: Any) -> str:
    where = "/".join(str(p) for p in e.absolute_path) or "(top)"
    msg = " ".join(str(e.message).split())
    return f"{where[:200]}: {msg[:300] + ' ...' if len(msg) > 300 else msg}"


def write_trace(trace: dict[str, Any], path: str | Path) -> Path:
    """Write ``trace`` to ``path`` atomically; ``TraceWriteError`` (and no file left) if it cannot be written."""
    p = Path(path)
    tmp: str | None = None
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", dir=p.parent)
        with os.fdopen(fd, "w") as f:
            json.dump(trace, f, indent=1)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except OSError as e:
        _remove(tmp)
        why = e.strerror or type(e).__name__
        raise TraceWriteError(
            f"cannot write the trace to {p}: {why}", "free some space or give --trace a writable path"
        ) from None
    except BaseException:
        _remove(tmp)
        raise
    return p


def _remove(tmp: str | None) -> None:
    if tmp is not None:
        try:
            Path(tmp).unlink(missing_ok=True)
        except OSError:
            pass


def read_trace(path: str | Path) -> dict[str, Any]:
    """The JSON object in ``path``; ``UserError`` (one line) if it is missing, unreadable or not a JSON object."""
    p = Path(path)
    if not p.exists():
        raise UserError(f"trace {p} does not exist", "give the path `egoagent run --trace` wrote")
    if not p.is_file():
        raise UserError(f"trace {p} is not a file")
    try:
        doc = json.loads(p.read_bytes())
    except json.JSONDecodeError as e:
        raise UserError(f"trace {p} is not JSON (line {e.lineno}: {e.msg})") from None
    except UnicodeDecodeError:
        raise UserError(f"trace {p} is not JSON (it is not UTF-8 text)") from None
    except RecursionError:
        raise UserError(f"trace {p} is nested too deeply to be a trace") from None
    except ValueError as e:  # e.g. an integer longer than Python reads
        raise UserError(f"trace {p} is not JSON ({' '.join(str(e).split())[:200]})") from None
    except OSError as e:
        raise UserError(f"cannot read trace {p}: {e.strerror or type(e).__name__}") from None
    if not isinstance(doc, dict):
        raise UserError(f"trace {p} is not a JSON object")
    return doc


def read_valid_trace(path: str | Path) -> dict[str, Any]:
    """``read_trace``, then the schema: ``UserError`` naming the first problem if it is not a valid trace."""
    doc = read_trace(path)
    errors = validation_errors(doc)
    if errors:
        more = (
            f" (and {len(errors) - 1} more; `egoagent trace validate` lists them)" if len(errors) > 1 else ""
        )
        raise UserError(f"trace {path} is not a valid trace: {errors[0]}{more}")
    return doc
