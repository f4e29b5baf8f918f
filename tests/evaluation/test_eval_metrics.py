"""ALFRED's metrics against hand-computed cases."""

from __future__ import annotations

import pytest

from egoagent.evaluation.metrics import aggregate, episode_metrics, failure_breakdown, path_weight


def rec(
    success: bool, met: int, total: int, length: int, expert: int | None, task_type: str = "t", mode=None
):
    return {
        "success": success,
        "gc_met": met,
        "gc_total": total,
        "path_length": length,
        "expert_path_length": expert,
        "task_type": task_type,
        "failure_mode": mode,
    }


def test_path_weight_shorter_and_longer_than_expert() -> None:
    assert path_weight(40, 50) == 1.0  # L < L*: no bonus for beating the expert
    assert path_weight(200, 50) == 0.25  # L > L*: L*/L
    assert path_weight(0, 0) == 1.0
    assert path_weight(10, None) is None


def test_episode_metrics_by_hand() -> None:
    m = episode_metrics(rec(True, 3, 3, 100, 25))
    assert m == {"SR": 1.0, "GC": 1.0, "PLWSR": 0.25, "PLWGC": 0.25}
    m = episode_metrics(rec(False, 1, 4, 30, 60))
    assert m == {"SR": 0.0, "GC": 0.25, "PLWSR": 0.0, "PLWGC": 0.25}


def test_aggregate_averages_per_episode() -> None:
    records = [
        rec(True, 2, 2, 20, 40, "a"),  # SR 1, GC 1, w 1
        rec(True, 2, 2, 80, 40, "a"),  # SR 1, GC 1, w 0.5
        rec(False, 1, 2, 100, 50, "b", "collision"),  # SR 0, GC .5, w .5 -> PLWGC .25
        rec(False, 0, 3, 10, 10, "b", "language_error"),  # all 0
    ]
    m = aggregate(records, ["b", "a"])
    assert m["SR"] == pytest.approx(50.0)
    assert m["GC"] == pytest.approx(100 * 2.5 / 4)
    assert m["PLWSR"] == pytest.approx(100 * 1.5 / 4)
    assert m["PLWGC"] == pytest.approx(100 * 1.75 / 4)
    assert m["episodes"] == 4
    assert list(m["per_type"]) == ["b", "a"]
    assert m["per_type"]["a"]["PLWSR"] == pytest.approx(75.0)
    assert m["per_type"]["b"]["GC"] == pytest.approx(25.0)
    assert m["failures"]["counts"]["collision"] == 1
    assert m["failures"]["percent"]["language_error"] == 50.0


def test_failure_breakdown_sums_to_hundred() -> None:
    modes = ["object_not_found", "object_not_found", "other", "planner_timeout"]
    b = failure_breakdown([rec(False, 0, 1, 1, 1, mode=x) for x in modes] + [rec(True, 1, 1, 1, 1)])
    assert b["failed"] == 4
    assert b["percent"]["object_not_found"] == 50.0
    assert sum(b["percent"].values()) == pytest.approx(100.0)


def test_unknown_expert_length_is_left_out_of_plw_only() -> None:
    m = aggregate([rec(True, 1, 1, 10, None), rec(True, 1, 1, 20, 10)])
    assert m["SR"] == 100.0 and m["plw_episodes"] == 1 and m["PLWSR"] == 50.0
