"""Episode traces: one JSON document per episode, versioned, validated against ``egoagent/schemas/trace.schema.json``.

Written atomically (temporary file in the same directory, then rename), so a killed run never leaves half a trace.
"""

from __future__ import annotations

import functools
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from egoagent.errors import UserError

SCHEMA_VERSION = 1
SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "trace.schema.json"


@functools.cache
def schema() -> dict[str, Any]:
    return json.loads(SCHEMA_PATH.read_text())


def validation_errors(trace: dict[str, Any]) -> list[str]:
    """Every way ``trace`` departs from the schema, as 'path: message' lines (empty when valid)."""
    import jsonschema

    v = jsonschema.Draft202012Validator(schema())
    return [
        f"{'/'.join(str(p) for p in e.absolute_path) or '(top)'}: {e.message}" for e in v.iter_errors(trace)
    ]


def write_trace(trace: dict[str, Any], path: str | Path) -> Path:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", dir=p.parent)
    try:
        with os.fdopen(fd, "w") as f:
            json.dump(trace, f, indent=1)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, p)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return p


def read_trace(path: str | Path) -> dict[str, Any]:
    p = Path(path)
    if not p.exists():
        raise UserError(f"trace {p} does not exist", "give the path `egoagent run --trace` wrote")
    try:
        doc = json.loads(p.read_text())
    except json.JSONDecodeError as e:
        raise UserError(f"trace {p} is not JSON (line {e.lineno}: {e.msg})") from None
    if not isinstance(doc, dict):
        raise UserError(f"trace {p} is not a JSON object")
    return doc
