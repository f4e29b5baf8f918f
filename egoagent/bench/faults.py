"""Benchmark: success rate against the rate of faults injected into the world, with fault recovery on and off.

``make faults`` runs the ``ablation`` suite (140 episodes of ``valid_unseen``) under the presets ``base`` and
``no_fault_recovery`` with ``sim.faults`` on at 0, 2, 5, 10 and 20% per action, twice: under ALFRED's limit of 10
failed actions (the presets' own), and with that limit lifted (``sim.max_failures=1000``), where what recovery
itself buys shows. Each run is an ordinary resumable run directory, ``results/faults/<limit>/<preset>/rate_NN/``,
with its metrics and tables (the injected faults by fault mode among them); an interrupted sweep carries on where
it stopped. The presets' cut-offs bound each episode (15 s of wall clock, 5 s a planning call). It writes
``results/faults/sr_vs_rate.png`` (copied to ``--figure`` if given), ``results/faults/summary.md``, and one JSON
line (also ``results/bench/faults.json``) with every run's SR and time.
"""

from __future__ import annotations

import argparse
import shutil
import time
from pathlib import Path
from typing import Any

from egoagent.bench.common import emit
from egoagent.config import REPO_ROOT, load_config
from egoagent.evaluation.report import write_reports
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.suites import load_suite

RATES = (0.0, 0.02, 0.05, 0.10, 0.20)
PRESETS = {"base": "recovery on", "no_fault_recovery": "recovery off"}
LIMITS = {"alfred": [], "lifted": ["sim.max_failures=1000"]}
LIMIT_TITLES = {"alfred": "ALFRED's limit: 10 failed actions", "lifted": "failure limit lifted (1000)"}


def run_dir(out: Path, limit: str, preset: str, rate: float) -> Path:
    return out / limit / preset / f"rate_{round(rate * 100):02d}"


def one_run(
    out: Path, limit: str, preset: str, rate: float, workers: int, n: int | None, gt_goal: bool
) -> dict[str, Any]:
    """Run (or resume) one cell of the sweep; its SR, GC, fault counts and wall time."""
    overrides = ["sim.faults.enabled=true", f"sim.faults.rate={rate}", *LIMITS[limit]]
    if gt_goal:
        overrides.append("eval.gt_goal=true")
    config = load_config(REPO_ROOT / "configs" / "ablations" / f"{preset}.yaml", overrides)
    episodes = load_suite("ablation")[:n]
    path = run_dir(out, limit, preset, rate)
    t0 = time.perf_counter()
    res = run_batch(
        episodes, config, path, name=f"faults-{limit}-{preset}-{path.name}", resume=True, workers=workers
    )
    wall = time.perf_counter() - t0
    m = write_reports(res.run)
    faults = m.get("faults", {}).get("modes", {})
    return {
        "limit": limit,
        "preset": preset,
        "rate": rate,
        "SR": m["SR"],
        "GC": m["GC"],
        "episodes": m["episodes"],
        "ran_now": res.ran,
        "wall_s": round(wall, 1),
        "injected": {k: v["injected"] for k, v in faults.items()},
        "failure_modes": {k: v for k, v in m["failures"]["counts"].items() if v},
    }


def plot(rows: list[dict[str, Any]], path: Path, episodes: int) -> None:
    """SR against the fault rate, one panel per failure limit, one line per preset (matplotlib, Agg)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    limits = [lim for lim in LIMITS if any(r["limit"] == lim for r in rows)]
    fig, axes = plt.subplots(1, len(limits), figsize=(5.2 * len(limits), 4.0), sharey=True, squeeze=False)
    for ax, lim in zip(axes[0], limits, strict=True):
        for preset, label in PRESETS.items():
            pts = sorted((r["rate"], r["SR"]) for r in rows if r["limit"] == lim and r["preset"] == preset)
            if pts:
                ax.plot([100 * x for x, _ in pts], [y for _, y in pts], marker="o", label=label)
        ax.set_title(LIMIT_TITLES[lim], fontsize=10)
        ax.set_xlabel("injected fault rate (% of actions)")
        ax.set_xticks([100 * r for r in RATES])
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("SR (%)")
    axes[0][0].legend()
    fig.suptitle(
        f"SR against injected world faults: ablation suite, {episodes} episodes a point", fontsize=11
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def summary(rows: list[dict[str, Any]]) -> str:
    """A Markdown table: SR with recovery on and off at each rate, per limit, and the gap."""
    lines = [
        "| failure limit | fault rate | SR, recovery on | SR, recovery off | gap |",
        "|---|---:|---:|---:|---:|",
    ]
    for lim in LIMITS:
        for rate in RATES:
            got = {r["preset"]: r["SR"] for r in rows if r["limit"] == lim and r["rate"] == rate}
            if len(got) == 2:
                on, off = got["base"], got["no_fault_recovery"]
                lines.append(f"| {lim} | {100 * rate:g}% | {on:.2f} | {off:.2f} | {on - off:+.2f} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=REPO_ROOT / "results" / "faults")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--rates", type=lambda s: [float(x) for x in s.split(",")], default=list(RATES))
    ap.add_argument("--limits", default=",".join(LIMITS), help="alfred, lifted, or both")
    ap.add_argument("--episodes", type=int, default=None, help="the first N of the suite (default: all 140)")
    ap.add_argument(
        "--gt-goal", action="store_true", help="ground-truth goals instead of the language module"
    )
    ap.add_argument("--figure", type=Path, default=None, help="also copy the plot here (the README's figure)")
    args = ap.parse_args(argv)
    limits = [x for x in args.limits.split(",") if x]
    for lim in limits:
        if lim not in LIMITS:
            ap.error(f"unknown limit {lim!r}: use {', '.join(LIMITS)}")
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    for lim in limits:
        for rate in args.rates:
            for preset in PRESETS:
                row = one_run(args.out, lim, preset, rate, args.workers, args.episodes, args.gt_goal)
                rows.append(row)
                print(
                    f"{lim:6s} {preset:17s} rate {100 * rate:4.0f}%: SR {row['SR']:6.2f}  GC {row['GC']:6.2f}  "
                    f"{row['episodes']} episodes ({row['ran_now']} run now) in {row['wall_s']:.0f} s",
                    flush=True,
                )
    episodes = rows[0]["episodes"] if rows else 0
    png = args.out / "sr_vs_rate.png"
    plot(rows, png, episodes)
    if args.figure:
        args.figure.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(png, args.figure)
    table = summary(rows)
    (args.out / "summary.md").write_text(table)
    print(table, end="", flush=True)
    total = time.perf_counter() - t0
    print(f"sweep: {len(rows)} runs in {total:.0f} s; plot in {png}", flush=True)
    emit("faults", {"suite": "ablation", "episodes": episodes, "wall_s": round(total, 1), "runs": rows})


if __name__ == "__main__":
    main()
