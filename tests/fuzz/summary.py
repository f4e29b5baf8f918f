"""``python -m tests.fuzz.summary DIR``: the counts each fuzzed surface wrote, as readable lines then one JSON line.

The JSON line is also written to ``DIR/summary.json``. Exit code 1 if a surface is missing (its run failed).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

SURFACES = ("plan", "task", "config", "parse", "trace")


def main(argv: list[str]) -> int:
    out = Path(argv[0] if argv else "results/fuzz")
    docs = {s: json.loads((out / f"{s}.json").read_text()) for s in SURFACES if (out / f"{s}.json").exists()}
    for name, d in docs.items():
        codes = ", ".join(f"exit {k}: {v}" for k, v in d["exit_codes"].items())
        print(
            f"{name:<7} {d['inputs']:>6} inputs, {d['calls']:>6} calls, {d['tracebacks']} tracebacks "
            f"({codes}) in {d['seconds']:.0f} s ({d.get('cpu_seconds', 0):.0f} s CPU), seed {d['seed']}; slowest "
            f"call {d['slowest_calls'][0][0] if d.get('slowest_calls') else 0:.2f} s"
        )
    missing = [s for s in SURFACES if s not in docs]
    if missing:
        print(f"missing: {', '.join(missing)} (their run failed or was not run)")
    summary = {
        "surfaces": {
            n: {
                k: d.get(k) for k in ("inputs", "calls", "tracebacks", "exit_codes", "seconds", "cpu_seconds")
            }
            for n, d in docs.items()
        },
        "seed": next(iter(docs.values()))["seed"] if docs else None,
        "missing": missing,
    }
    line = json.dumps(summary)
    out.mkdir(parents=True, exist_ok=True)
    (out / "summary.json").write_text(line + "\n")
    print(line)
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
