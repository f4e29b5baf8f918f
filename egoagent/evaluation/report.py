"""Reports of a run: ``metrics.json``, CSV and Markdown tables laid out like the paper's, and a per-type PNG.

Tables: overall (SR, GC, PLWSR, PLWGC), per task type, the failure-mode breakdown (percent of failed episodes), the
injected faults by fault mode (runs with ``sim.faults`` on), and for a directory of runs (the ablations) one row per
run.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from egoagent.catalogue import TASK_TYPES
from egoagent.errors import UserError
from egoagent.evaluation.metrics import FAILURE_MODES, FAULT_LABELS, aggregate
from egoagent.evaluation.store import RunDir, write_json_atomic

METRIC_COLUMNS = ("SR", "GC", "PLWSR", "PLWGC")


def run_metrics(run: RunDir) -> dict[str, Any]:
    """Metrics of the finished episodes of a run, with the run's name, size and commit."""
    manifest = run.manifest()
    records = run.records()
    doc = aggregate(records, TASK_TYPES)
    doc["run"] = {
        "name": manifest.get("name"),
        "source": manifest.get("source"),
        "planned_episodes": manifest.get("episodes"),
        "complete": len(records) == manifest.get("episodes"),
        "git_commit": manifest.get("git_commit"),
        "gt_goal": manifest.get("config", {}).get("eval", {}).get("gt_goal"),
    }
    return doc


def _fmt(x: Any) -> str:
    return f"{x:.2f}" if isinstance(x, float) else str(x)


def _markdown(header: list[str], rows: list[list[Any]]) -> str:
    lines = [
        "| " + " | ".join(header) + " |",
        "|" + "|".join("---" if i == 0 else "---:" for i in range(len(header))) + "|",
    ]
    lines += ["| " + " | ".join(_fmt(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _csv(header: list[str], rows: list[list[Any]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows([[_fmt(c) for c in row] for row in rows])
    return buf.getvalue()


def tables(metrics: dict[str, Any], name: str) -> dict[str, tuple[list[str], list[list[Any]]]]:
    """The run's tables as (header, rows): ``overall``, ``per_type``, ``failures``."""
    overall = (
        ["Run", *METRIC_COLUMNS, "Episodes"],
        [[name, *(metrics[c] for c in METRIC_COLUMNS), metrics["episodes"]]],
    )
    per_type = (
        ["Task type", *METRIC_COLUMNS, "Episodes"],
        [[t, *(m[c] for c in METRIC_COLUMNS), m["episodes"]] for t, m in metrics["per_type"].items()],
    )
    fails = metrics["failures"]
    failures = (
        ["Failure mode", "% of failures", "Episodes"],
        [
            [FAILURE_MODES.get(k, k), fails["percent"][k], fails["counts"][k]]
            for k in fails["counts"]
            if k != "error" or fails["counts"][k]
        ],
    )
    out = {"overall": overall, "per_type": per_type, "failures": failures}
    if "faults" in metrics:
        modes = metrics["faults"]["modes"]
        out["faults"] = (
            ["Fault mode", "Injected", "Episodes hit", "Of which failed"],
            [[FAULT_LABELS[m], v["injected"], v["episodes"], v["failed"]] for m, v in modes.items()],
        )
    return out


def markdown_report(metrics: dict[str, Any], name: str) -> str:
    t = tables(metrics, name)
    info = metrics.get("run", {})
    head = f"## {name}\n\n{metrics['episodes']} of {info.get('planned_episodes', '?')} episodes"
    head += f", commit {info.get('git_commit')}" if info.get("git_commit") else ""
    head += ", ground-truth goals" if info.get("gt_goal") else ", goals from the language module"
    if metrics.get("errors"):
        head += f", {metrics['errors']} episode(s) raised"
    parts = [head + ". Figures in percent.", "### Overall", _markdown(*t["overall"])]
    parts += ["### Per task type", _markdown(*t["per_type"])]
    parts += [
        f"### Failure modes ({metrics['failures']['failed']} failed episodes)",
        _markdown(*t["failures"]),
    ]
    if "faults" in t:
        f = metrics["faults"]
        parts += [
            f"### Injected faults ({f['episodes_with_faults']} episodes hit, {f['failed_with_faults']} of them failed)",
            _markdown(*t["faults"]),
        ]
    return "\n\n".join(parts) + "\n"


def plot_per_type(metrics: dict[str, Any], path: Path, title: str) -> None:
    """A bar chart of SR and GC per task type (matplotlib, Agg backend)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    types = list(metrics["per_type"])
    sr = [metrics["per_type"][t]["SR"] for t in types]
    gc = [metrics["per_type"][t]["GC"] for t in types]
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(types) + 2), 4.5))
    xs = range(len(types))
    ax.bar([x - 0.2 for x in xs], sr, width=0.4, label="SR")
    ax.bar([x + 0.2 for x in xs], gc, width=0.4, label="GC")
    ax.set_xticks(list(xs), [t.replace("_", " ") for t in types], rotation=30, ha="right", fontsize=8)
    ax.set_ylim(0, 100)
    ax.set_ylabel("percent")
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_reports(run: RunDir) -> dict[str, Any]:
    """Write metrics.json, the tables (CSV, Markdown) and per_type.png into the run directory."""
    metrics = run_metrics(run)
    name = str(metrics["run"]["name"] or run.path.name)
    write_json_atomic(run.path / "metrics.json", metrics)
    for key, (header, rows) in tables(metrics, name).items():
        (run.path / f"{key}.csv").write_text(_csv(header, rows))
    (run.path / "tables.md").write_text(markdown_report(metrics, name))
    if metrics["per_type"]:
        plot_per_type(metrics, run.path / "per_type.png", f"{name}: SR and GC per task type")
    return metrics


def find_runs(path: Path) -> list[RunDir]:
    """The run directories directly under ``path`` (sorted by name, ``base`` first)."""
    runs = [RunDir(p) for p in sorted(path.iterdir()) if (p / "run.json").exists()] if path.is_dir() else []
    return sorted(runs, key=lambda r: (r.path.name != "base", r.path.name))


def comparison(path: Path) -> tuple[str, dict[str, Any]]:
    """Markdown and CSV of one row per run under ``path`` (the paper's ablation table); also written there."""
    runs = find_runs(path)
    if not runs:
        raise UserError(f"{path} holds no evaluation runs", "give a run directory or a directory of runs")
    rows: list[list[Any]] = []
    docs: dict[str, Any] = {}
    for r in runs:
        m = run_metrics(r)
        docs[r.path.name] = {k: m[k] for k in (*METRIC_COLUMNS, "episodes", "errors")} | {"run": m["run"]}
        rows.append([r.path.name, *(m[c] for c in METRIC_COLUMNS), m["episodes"]])
    header = ["Ablation", *METRIC_COLUMNS, "Episodes"]
    md = _markdown(header, rows) + "\n"
    (path / "ablations.md").write_text(md)
    (path / "ablations.csv").write_text(_csv(header, rows))
    write_json_atomic(path / "ablations.json", docs)
    return md, docs


def per_type_side_by_side(runs: list[RunDir]) -> str:
    """The paper's per-task table: one row per task type, SR and GC of each run side by side (Markdown)."""
    metrics = [(r.path.name, run_metrics(r)) for r in runs]
    types = [t for t in TASK_TYPES if any(t in m["per_type"] for _, m in metrics)]
    header = ["Task type"] + [f"{name} {c}" for name, _ in metrics for c in ("SR", "GC")]
    rows: list[list[Any]] = []
    for t in types:
        row: list[Any] = [t]
        for _, m in metrics:
            pt = m["per_type"].get(t)
            row += [pt["SR"], pt["GC"]] if pt else ["-", "-"]
        rows.append(row)
    rows.append(["overall"] + [x for _, m in metrics for x in (m["SR"], m["GC"])])
    return _markdown(header, rows) + "\n"


def load_metrics(path: Path) -> dict[str, Any]:
    return json.loads((path / "metrics.json").read_text())
