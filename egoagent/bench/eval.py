"""Benchmark: evaluation throughput, episodes per minute of the process pool (1 and 2 workers, ``smoke`` suite) and
of the Ray backend against the pool (2 CPUs each, on a larger fixed suite, ``ablation`` by default).

Ground-truth goals (the language model's load time is not the runner's); each run starts fresh in a temporary run
directory, worker start-up included. The speed-up is measured against the 1-worker run of the same invocation.

The Ray comparison: the 14 smoke episodes take a few seconds, too short to tell a throughput from start-up costs,
so both backends run the same larger suite in the same invocation, the pool with 2 workers, Ray on a local cluster
with 2 CPUs (2 actors). Starting the local Ray cluster (``ray.init``) is timed and reported apart
(``startup_s``); the measured interval of each backend is the ``run_batch`` call: for the pool it includes forking
its workers, for Ray creating its actors (each imports the agent), the language preflight, every episode and the
driver writing every record and trace.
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


def episodes_per_minute(workers: int, suite: str, out: Path, backend: str = "pool") -> tuple[float, float]:
    """(episodes per minute, SR in percent) of one fresh run."""
    config = load_config(None, ["eval.gt_goal=true", f"eval.backend={backend}", f"eval.workers={workers}"])
    eps = load_suite(suite)
    t0 = time.perf_counter()
    res = run_batch(eps, config, out, name=f"bench-{backend}-{workers}", workers=workers)
    elapsed = time.perf_counter() - t0
    sr = 100.0 * sum(r["success"] for r in res.records) / len(res.records)
    return 60.0 * len(eps) / elapsed, sr


def ray_against_pool(suite: str, tmp: Path) -> dict[str, float | int | str]:
    """The Ray backend's figures on ``suite`` with 2 CPUs, and its ratio to the 2-worker pool on the same suite."""
    from egoagent.evaluation.ray_backend import connect, require_ray

    require_ray()
    import ray

    pool_epm, pool_sr = episodes_per_minute(2, suite, tmp / "pool-2")
    print(f"{suite}, pool, 2 workers: {pool_epm:.1f} episodes/min (SR {pool_sr:.1f}%)", flush=True)
    t0 = time.perf_counter()
    connect(None, 2)
    startup = time.perf_counter() - t0
    try:
        ray_epm, ray_sr = episodes_per_minute(2, suite, tmp / "ray-2", backend="ray")
    finally:
        ray.shutdown()
    ratio = ray_epm / pool_epm
    print(
        f"{suite}, ray, local cluster of 2 CPUs: {ray_epm:.1f} episodes/min (SR {ray_sr:.1f}%), "
        f"{ratio:.2f}x the pool; cluster start-up {startup:.1f} s, not in the interval",
        flush=True,
    )
    return {
        "episodes_per_min": round(ray_epm, 2),
        "ratio_to_pool": round(ratio, 3),
        "pool_episodes_per_min": round(pool_epm, 2),
        "suite": suite,
        "episodes": len(load_suite(suite)),
        "cpus": 2,
        "startup_s": round(startup, 2),
        "same_sr": round(ray_sr, 2) == round(pool_sr, 2),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--suite", default="smoke")
    ap.add_argument(
        "--ray-suite", default="ablation", help="the suite both backends run for the Ray comparison"
    )
    ap.add_argument("--no-ray", action="store_true", help="leave out the Ray backend")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        figures: dict[str, float | str] = {"suite": args.suite}
        for w in (1, 2):
            epm, sr = episodes_per_minute(w, args.suite, Path(tmp) / f"w{w}")
            print(f"{w} worker(s): {epm:.1f} episodes/min (SR {sr:.1f}%)", flush=True)
            figures[f"episodes_per_min_{w}"] = round(epm, 2)
        ray_figures = None if args.no_ray else ray_against_pool(args.ray_suite, Path(tmp))
    speedup = float(figures["episodes_per_min_2"]) / float(figures["episodes_per_min_1"])
    print(f"speed-up with 2 workers: {speedup:.2f}x", flush=True)
    doc = {
        "episodes_per_min_1": figures["episodes_per_min_1"],
        "episodes_per_min_2": figures["episodes_per_min_2"],
        "speedup": round(speedup, 2),
        "suite": args.suite,
    }
    if ray_figures is not None:
        doc["ray"] = ray_figures
    emit("eval", doc)


if __name__ == "__main__":
    main()
