"""`make bench-universal`: the universal suite's figures (issue 28) as JSON: goals over every object of a class.

Three columns, each an `egoagent eval` run of the ``universal`` suite (resumable, under ``--out``): the oracle's
perception with ground-truth goals (``oracle_gt``), the oracle's perception with goals parsed from the generated
descriptions (``oracle_text``), and ``gt-frames`` perception with ground-truth goals (``gt_frames_gt``). Each gives
SR, the premature-success count (the agent claimed the goal while a matching object was somewhere it had not
looked), the steps an episode takes beside the expert's (mean and median), SR per task type and the failures by
mode, with the issue's targets (SR >= 95% / 90% / 85%, premature success 0). ``--every N`` runs one episode in N
of a column (``--every-text``, ``--every-frames`` for the other two; every column runs the whole suite unless told,
gt-frames in about 15 minutes on one core); ``--from-runs`` only reads the runs already in ``--out``.
"""

from __future__ import annotations

import argparse
import os
import statistics
from collections import Counter
from pathlib import Path
from typing import Any

from egoagent.bench.common import emit
from egoagent.config import load_config

# column -> (config overrides, the SR target in percent)
COLUMNS: dict[str, tuple[tuple[str, ...], float]] = {
    "oracle_gt": (("eval.gt_goal=true",), 95.0),
    "oracle_text": ((), 90.0),
    "gt_frames_gt": (("eval.gt_goal=true", "agent.perception=gt-frames"), 85.0),
}
PREMATURE_TARGET = 0  # for the oracle's columns


def figures(records: list[dict[str, Any]], target: float) -> dict[str, Any]:
    """SR, premature successes, steps beside the expert's, per-type SR and failure modes of a run's records."""
    n = len(records)
    ok = sum(bool(r["success"]) for r in records)
    steps = [int(r.get("path_length") or 0) for r in records]
    expert = [int(r["expert_path_length"]) for r in records if r.get("expert_path_length") is not None]
    won = [int(r.get("path_length") or 0) for r in records if r["success"]]
    modes = Counter(str(r.get("failure_mode") or "other") for r in records if not r["success"])
    per_type: dict[str, list[int]] = {}
    for r in records:
        per_type.setdefault(str(r["task_type"]), []).append(int(bool(r["success"])))
    sr = round(100.0 * ok / n, 2) if n else 0.0
    return {
        "episodes": n,
        "SR": sr,
        "target_SR": target,
        "meets_target": n > 0 and sr >= target,
        "premature_success": modes.get("premature_success", 0),
        "steps_mean": round(statistics.mean(steps), 1) if steps else 0.0,
        "steps_median": statistics.median(steps) if steps else 0,
        "steps_of_successes_mean": round(statistics.mean(won), 1) if won else 0.0,
        "expert_steps_mean": round(statistics.mean(expert), 1) if expert else 0.0,
        "expert_steps_median": statistics.median(expert) if expert else 0,
        "SR_per_type": {t: round(100.0 * sum(v) / len(v), 1) for t, v in sorted(per_type.items())},
        "failure_modes": dict(modes.most_common()),
    }


def run_column(name: str, out: Path, every: int, limit: int | None, overrides: list[str]) -> Path:
    from egoagent.evaluation.runner import run_batch
    from egoagent.evaluation.suites import load_suite

    eps = load_suite("universal")[:: max(1, every)]
    if limit:
        eps = eps[:limit]
    cfg = load_config(None, [*COLUMNS[name][0], "eval.workers=1", *overrides])
    run_dir = out / name
    done = {"n": 0}

    def on_done(record: dict[str, Any]) -> None:
        done["n"] += 1
        print(
            f"  {name:<13} {done['n']:>3} {record['episode_id']:<16} {record['task_type']:<22} "
            f"{'ok ' if record['success'] else 'FAIL'} {record.get('path_length')} steps "
            f"(expert {record.get('expert_path_length')}) {record.get('failure_mode') or ''}",
            flush=True,
        )

    source = f"suite universal, one episode in {every}" if every > 1 else "suite universal"
    run_batch(eps, cfg, run_dir, name=f"universal-{name}", source=source, resume=True, on_done=on_done)
    return run_dir


def main(argv: list[str] | None = None) -> None:
    from egoagent.evaluation.store import RunDir

    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("results/universal"), help="the runs' directory")
    ap.add_argument("--columns", default=",".join(COLUMNS), help="which columns (comma-separated)")
    ap.add_argument("--every", type=int, default=1, help="one episode in N (oracle_gt)")
    ap.add_argument("--every-text", type=int, default=1, help="one episode in N (oracle_text)")
    ap.add_argument("--every-frames", type=int, default=1, help="one episode in N (gt_frames_gt)")
    ap.add_argument("--limit", type=int, default=None, help="at most N episodes a column")
    ap.add_argument("--set", action="append", default=[], help="config override for every column")
    ap.add_argument("--from-runs", action="store_true", help="only read the runs already in --out")
    args = ap.parse_args(argv)
    every = {"oracle_gt": args.every, "oracle_text": args.every_text, "gt_frames_gt": args.every_frames}
    out: dict[str, Any] = {}
    for name in [c.strip() for c in args.columns.split(",") if c.strip()]:
        if name not in COLUMNS:
            raise SystemExit(f"unknown column {name!r}: choose from {', '.join(COLUMNS)}")
        run_dir = args.out / name
        if not args.from_runs:
            run_column(name, args.out, every[name], args.limit, args.set)
        run = RunDir(run_dir)
        if not run.exists():
            print(f"{name}: no run in {run_dir}")
            continue
        f = figures(run.records(), COLUMNS[name][1])
        f["source"] = run.manifest().get("source")
        f["git_commit"] = run.manifest().get("git_commit")
        out[name] = f
        print(
            f"{name}: SR {f['SR']}% of {f['episodes']} (target {f['target_SR']}%), premature success "
            f"{f['premature_success']}, steps mean {f['steps_mean']} / median {f['steps_median']} "
            f"(expert {f['expert_steps_mean']} / {f['expert_steps_median']})"
        )
    out["load_average_1min"] = round(os.getloadavg()[0], 2)
    emit("universal", out)


if __name__ == "__main__":
    main()
