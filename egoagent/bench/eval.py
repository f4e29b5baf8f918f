"""Benchmark: evaluation throughput, episodes per minute on the ``smoke`` suite with 1 and 2 worker processes.

Ground-truth goals (the language model's load time is not the runner's); each run starts fresh in a temporary run
directory, worker start-up included. The speed-up is measured against the 1-worker run of the same invocation.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from egoagent.bench.common import emit
from egoagent.config import load_config
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.suites import load_suite


def episodes_per_minute(workers: int, suite: str, out: Path) -> tuple[float, float]:
    """(episodes per minute, SR in percent) of one fresh run."""
    config = load_config(None, ["eval.gt_goal=true"])
    eps = load_suite(suite)
    t0 = time.perf_counter()
    res = run_batch(eps, config, out, name=f"bench-{workers}", workers=workers)
    elapsed = time.perf_counter() - t0
    sr = 100.0 * sum(r["success"] for r in res.records) / len(res.records)
    return 60.0 * len(eps) / elapsed, sr


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--suite", default="smoke")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        figures: dict[str, float | str] = {"suite": args.suite}
        for w in (1, 2):
            epm, sr = episodes_per_minute(w, args.suite, Path(tmp) / f"w{w}")
            print(f"{w} worker(s): {epm:.1f} episodes/min (SR {sr:.1f}%)", flush=True)
            figures[f"episodes_per_min_{w}"] = round(epm, 2)
    speedup = float(figures["episodes_per_min_2"]) / float(figures["episodes_per_min_1"])
    print(f"speed-up with 2 workers: {speedup:.2f}x", flush=True)
    emit(
        "eval",
        {
            "episodes_per_min_1": figures["episodes_per_min_1"],
            "episodes_per_min_2": figures["episodes_per_min_2"],
            "speedup": round(speedup, 2),
            "suite": args.suite,
        },
    )


if __name__ == "__main__":
    main()
