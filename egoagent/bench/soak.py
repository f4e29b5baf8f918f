"""Soak: thousands of episodes with faults on, on 2 workers, and a check that nothing leaked or was lost.

``make soak`` runs 2,000 episodes (``valid_unseen`` over and over, each pass with new placement seeds, so new
faults) with ``sim.faults`` on, goals from the language module and the ablation presets' cut-offs. It reports the
planner servers' peak resident memory (``VmHWM``, sampled from /proc every 0.5 s), the driver's child processes
and open files before and after the run, the run's processes left once it is over, the temporary files left (in
the run directory and in a private ``TMPDIR`` every process of the run writes to), and the episodes lost or
counted twice (records and traces against the episode list). Then the randomized kill test
(``egoagent.bench.kill_resume``) unless ``--kills 0``. One JSON line, also ``results/bench/soak.json``.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
import uuid
from pathlib import Path
from typing import Any

from egoagent.bench import procs
from egoagent.bench.common import emit
from egoagent.bench.procs import check_run
from egoagent.config import REPO_ROOT, load_config
from egoagent.evaluation.episodes import EpisodeSpec
from egoagent.evaluation.report import write_reports
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.suites import load_suite

SEED_STRIDE = 1_000_003  # pass k of the suite places its episodes with seed + k * SEED_STRIDE
CUT_OFFS = ["agent.episode_timeout_s=15", "planner.timeout_s=5", "eval.timeout_grace_s=10"]


def soak_episodes(n: int, suite: str = "valid_unseen") -> list[EpisodeSpec]:
    """``n`` distinct episodes: the suite's, then further passes over it with other placement seeds."""
    base = load_suite(suite)
    out = []
    for i in range(n):
        k, j = divmod(i, len(base))
        e = base[j]
        update: dict[str, Any] = {"episode_id": f"soak/{k}/{e.episode_id}"}
        if k:
            update |= {"seed": e.seed + k * SEED_STRIDE, "start_pose": None}
        out.append(e.model_copy(update=update))
    return out


def soak(n: int, workers: int, rate: float, out: Path, gt_goal: bool = False) -> dict[str, Any]:
    tag = os.environ[procs.TAG_VAR]
    private_tmp = out / "tmp"
    private_tmp.mkdir(parents=True, exist_ok=True)
    os.environ["TMPDIR"] = str(private_tmp)
    tempfile.tempdir = None  # gettempdir() reads TMPDIR again
    overrides = ["sim.faults.enabled=true", f"sim.faults.rate={rate}", *CUT_OFFS]
    config = load_config(None, overrides + (["eval.gt_goal=true"] if gt_goal else []))
    episodes = soak_episodes(n)
    import egoagent.agent.episode  # noqa: F401 - loaded before the counts, as run_batch would before forking

    before = {"children": len(procs.children()), "open_files": procs.open_files()}
    sampler = procs.Sampler(tag, exclude=os.getpid()).start()
    t0 = time.perf_counter()
    res = run_batch(episodes, config, out / "run", name="soak", resume=True, workers=workers)
    wall = time.perf_counter() - t0
    sampler.stop()
    left = procs.wait_gone(tag, exclude=os.getpid())
    after = {"children": len(procs.children()), "open_files": procs.open_files()}
    metrics = write_reports(res.run)
    return {
        "episodes": n,
        "ran_now": res.ran,
        "workers": workers,
        "fault_rate": rate,
        "wall_s": round(wall, 1),
        "episodes_per_min": round(60 * res.ran / wall, 1) if res.ran else None,
        "SR": metrics["SR"],
        "faults_injected": {k: v["injected"] for k, v in metrics.get("faults", {}).get("modes", {}).items()},
        "planner_server_peak_rss_mb": round(sampler.server_peak_kb / 1024, 1),
        "worker_peak_rss_mb": round(sampler.worker_peak_kb / 1024, 1),
        "planner_servers_started": len(sampler.servers),
        "most_processes_at_once": sampler.most_processes,
        "before": before,
        "after": after,
        "processes_left": len(left),
        "temp_files_left": len(procs.temp_files(out / "run")) + len(procs.private_tmp_left(private_tmp)),
        "check": check_run(out / "run", episodes),
    }


def main(argv: list[str] | None = None) -> None:
    args_in = sys.argv[1:] if argv is None else argv
    if procs.TAG_VAR not in os.environ:  # start again with the tag in the environment every process inherits
        env = {**os.environ, procs.TAG_VAR: uuid.uuid4().hex}
        os.execve(sys.executable, [sys.executable, "-m", "egoagent.bench.soak", *args_in], env)
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=2000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--rate", type=float, default=0.05, help="sim.faults.rate")
    ap.add_argument("--out", type=Path, default=REPO_ROOT / "results" / "soak")
    ap.add_argument("--kills", type=int, default=20, help="kills of the randomized kill test (0: none)")
    args = ap.parse_args(args_in)
    figures: dict[str, Any] = {}
    if args.episodes:
        s = soak(args.episodes, args.workers, args.rate, args.out)
        c = s["check"]
        print(
            f"soak: {s['ran_now']} episodes run in {s['wall_s']:.0f} s ({s['episodes_per_min']} a minute), "
            f"SR {s['SR']:.2f}, faults {sum(s['faults_injected'].values())}",
            flush=True,
        )
        print(
            f"planner server peak RSS {s['planner_server_peak_rss_mb']} MB "
            f"({s['planner_servers_started']} servers); worker peak RSS {s['worker_peak_rss_mb']} MB",
            flush=True,
        )
        print(
            f"driver before: {s['before']['children']} child processes, {s['before']['open_files']} open files; "
            f"after: {s['after']['children']}, {s['after']['open_files']}; processes of the run left: "
            f"{s['processes_left']}; temp files left: {s['temp_files_left']}",
            flush=True,
        )
        print(
            f"episodes: {c['records']} records and {c['traces']} traces of {c['episodes']}; lost {c['lost']}, "
            f"duplicated {c['duplicated']}, strays {c['strays']}",
            flush=True,
        )
        figures["soak"] = s
    if args.kills:
        from egoagent.bench.kill_resume import kill_test, report_line

        k = kill_test(args.out / "kills", kills=args.kills, seed=0, workers=args.workers)
        print(report_line(k), flush=True)
        figures["kills"] = k
    emit("soak", figures)


if __name__ == "__main__":
    main()
