"""ALFRED's metrics: SR, GC and their path-length-weighted forms, per episode and averaged over a run.

An episode's path-length weight is ``L* / max(L*, L)`` (L* the expert's path length, L the agent's, both in primitive
actions), so an agent never gains by being shorter than the expert. PLWSR = SR x weight and PLWGC = GC x weight are
computed per episode and then averaged, as ALFRED's leaderboard does. Figures are reported in percent.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

FAILURE_MODES: dict[str, str] = {
    "object_not_found": "Object not found",
    "collision": "Blocked or collision",
    "interaction_failed": "Interaction failed",
    "object_in_closed_receptacle": "Object in closed receptacle",
    "language_error": "Language error",
    "planner_timeout": "Planner timeout",
    "planner_error": "Planner error",
    "step_or_failure_limit": "Step or failure limit",
    "bad_mask": "Bad interact mask (target not in view)",
    "belief_mismatch": "Believed achieved, was not",
    "no_plan": "No plan, nothing left to explore",
    "agent_limit": "Agent's iteration or time limit",
    "skill_refused": "Skill refused, nothing left to explore for it",
    "no_progress": "Same plan ran to its end, goal still not believed",
    "premature_success": "Claimed a universal goal with a matching object unseen",
    "other": "Other",
    "error": "Episode raised an error",
}


def path_weight(path_length: int, expert_path_length: int | None) -> float | None:
    """``L* / max(L*, L)``; None when the expert's length is unknown."""
    if expert_path_length is None:
        return None
    denom = max(expert_path_length, path_length)
    return 1.0 if denom == 0 else expert_path_length / denom


def episode_metrics(record: Mapping[str, Any]) -> dict[str, float | None]:
    """SR, GC, PLWSR, PLWGC of one episode record (fractions in [0, 1]; PLW None without an expert length)."""
    sr = 1.0 if record["success"] else 0.0
    total = int(record.get("gc_total") or 0)
    gc = int(record.get("gc_met") or 0) / total if total else sr
    w = path_weight(int(record.get("path_length") or 0), record.get("expert_path_length"))
    return {
        "SR": sr,
        "GC": gc,
        "PLWSR": None if w is None else sr * w,
        "PLWGC": None if w is None else gc * w,
    }


def _mean(values: list[float]) -> float:
    return round(100.0 * sum(values) / len(values), 4) if values else 0.0


def summarize(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Averages (percent) over the records: SR, GC, PLWSR, PLWGC and the episode count; mean steps (primitive
    actions) and, where the environment has a reward (BabyAI), mean reward, both as plain numbers."""
    recs = list(records)
    rows = [episode_metrics(r) for r in recs]
    plw = [r for r in rows if r["PLWSR"] is not None]
    rewards = [float(r["reward"]) for r in recs if r.get("reward") is not None]
    return {
        "SR": _mean([r["SR"] or 0.0 for r in rows]),
        "GC": _mean([r["GC"] or 0.0 for r in rows]),
        "PLWSR": _mean([r["PLWSR"] or 0.0 for r in plw]),
        "PLWGC": _mean([r["PLWGC"] or 0.0 for r in plw]),
        "episodes": len(rows),
        "plw_episodes": len(plw),
        "mean_steps": round(sum(int(r.get("path_length") or 0) for r in recs) / len(recs), 2)
        if recs
        else 0.0,
        "mean_reward": round(sum(rewards) / len(rewards), 4) if rewards else None,
    }


def failure_breakdown(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Failed episodes by failure mode: counts and percent of all failures (the paper's failure table)."""
    failed = [r for r in records if not r["success"]]
    counts = Counter(str(r.get("failure_mode") or "other") for r in failed)
    n = len(failed)
    modes = list(FAILURE_MODES) + sorted(set(counts) - set(FAILURE_MODES))
    return {
        "failed": n,
        "counts": {m: counts.get(m, 0) for m in modes},
        "percent": {m: round(100.0 * counts.get(m, 0) / n, 2) if n else 0.0 for m in modes},
    }


FAULT_LABELS: dict[str, str] = {
    "interaction_failed": "Interaction failed (injected)",
    "move_blocked": "MoveAhead blocked (injected)",
    "object_moved": "Seen object moved",
    "contents_changed": "Closed receptacle's contents changed",
    "detection_missed": "Detection missed (objects)",
}


def fault_breakdown(records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """Injected faults by fault mode (``sim.faults``): how many, in how many episodes, and how many of those failed.

    A record's ``faults`` maps each mode to the faults injected in its episode (missed detections count objects)."""
    rows = list(records)
    modes: dict[str, dict[str, int]] = {}
    for m in FAULT_LABELS:
        hit = [r for r in rows if (r.get("faults") or {}).get(m)]
        modes[m] = {
            "injected": sum(int(r["faults"][m]) for r in hit),
            "episodes": len(hit),
            "failed": sum(1 for r in hit if not r["success"]),
        }
    faulted = [r for r in rows if any((r.get("faults") or {}).values())]
    return {
        "episodes_with_faults": len(faulted),
        "failed_with_faults": sum(1 for r in faulted if not r["success"]),
        "modes": modes,
    }


def aggregate(records: Sequence[Mapping[str, Any]], type_order: Iterable[str] = ()) -> dict[str, Any]:
    """The content of ``metrics.json``: overall metrics, ``per_type`` metrics and ``failures``."""
    overall = summarize(records)
    order = list(type_order)
    types = order + sorted({str(r["task_type"]) for r in records} - set(order))
    per_type = {
        t: summarize(rs) | {"failures": failure_breakdown(rs)["counts"]}
        for t in types
        if (rs := [r for r in records if r["task_type"] == t])
    }
    doc = {
        **overall,
        "errors": sum(1 for r in records if r.get("failure_mode") == "error"),
        "units": "percent",
        "per_type": per_type,
        "failures": failure_breakdown(records),
    }
    if any("faults" in r for r in records):  # a run with sim.faults on
        doc["faults"] = fault_breakdown(records)
    return doc
