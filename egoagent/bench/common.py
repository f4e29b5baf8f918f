"""The benchmark output convention: human-readable lines, then the figures as one JSON line, also saved to disk."""

from __future__ import annotations

import json
import os
import platform
import statistics
from pathlib import Path
from typing import Any

from egoagent.config import REPO_ROOT


def percentile(values: list[float], q: float) -> float:
    """The q-th percentile (0-100) by linear interpolation; 0.0 for no values."""
    if not values:
        return 0.0
    if len(values) == 1:
        return values[0]
    return statistics.quantiles(sorted(values), n=100, method="inclusive")[max(0, min(98, round(q) - 1))]


def emit(name: str, figures: dict[str, Any], out_dir: Path | None = None) -> Path:
    """Print ``figures`` (with ``"bench": name`` first) as the last line and write results/bench/<name>.json."""
    doc = {"bench": name, **figures}
    doc.setdefault("machine", {"cpus": os.cpu_count(), "python": platform.python_version()})
    out = (out_dir or REPO_ROOT / "results" / "bench") / f"{name}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(doc, indent=2) + "\n")
    tmp.replace(out)
    print(json.dumps(doc), flush=True)
    return out
