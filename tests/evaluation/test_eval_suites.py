"""Suites: sizes, mixes and floor plans, determinism, and external task lists."""

from __future__ import annotations

import json
from collections import Counter
from pathlib import Path

import pytest

from egoagent.catalogue import ALFRED_TASK_TYPES, NEW_TASK_TYPES
from egoagent.errors import UserError
from egoagent.evaluation.suites import (
    UNSEEN_FLOOR_PLANS,
    generate_suite,
    get_task,
    instantiate,
    load_suite,
    load_task_list,
    parse_floor_plans,
    suite_episode,
)


def test_suite_sizes_mixes_and_floor_plans() -> None:
    unseen = load_suite("valid_unseen")
    assert len(unseen) == 821
    assert {e.floor_plan for e in unseen} == set(UNSEEN_FLOOR_PLANS)
    assert set(Counter(e.task_type for e in unseen)) == set(ALFRED_TASK_TYPES)
    seen = load_suite("valid_seen")
    assert 700 <= len(seen) <= 820 and not {e.floor_plan for e in seen} & set(UNSEEN_FLOOR_PLANS)
    assert Counter(e.task_type for e in load_suite("new_tasks")) == dict.fromkeys(NEW_TASK_TYPES, 20)
    assert Counter(e.task_type for e in load_suite("smoke")) == dict.fromkeys(ALFRED_TASK_TYPES, 2)
    assert Counter(e.task_type for e in load_suite("ablation")) == dict.fromkeys(ALFRED_TASK_TYPES, 20)
    for name in ("valid_seen", "valid_unseen", "new_tasks", "smoke"):
        eps = load_suite(name)
        assert len({e.episode_id for e in eps}) == len(eps)
        assert all(e.description for e in eps)


def test_smoke_generation_is_deterministic_and_replays() -> None:
    assert generate_suite("smoke") == generate_suite("smoke")
    spec = suite_episode("smoke/3")
    task = instantiate(spec)
    assert task.start_pose == spec.start_pose and task.goal == spec.goal_pddl()
    assert task.expert_path_length is not None
    assert get_task("smoke", 3) == task


def test_unknown_suite_and_episode_are_user_errors() -> None:
    with pytest.raises(UserError, match="unknown suite"):
        load_suite("valid_unsen")
    with pytest.raises(UserError, match="smoke/0 to smoke/13"):
        suite_episode("smoke/99")
    with pytest.raises(UserError):
        parse_floor_plans("10,9999")


def _task_file(tmp_path: Path, rows: list[dict]) -> Path:
    p = tmp_path / "tasks.jsonl"
    p.write_text("\n".join(json.dumps(r) for r in rows) + "\n")
    return p


def test_task_list_one_episode_per_description(tmp_path: Path) -> None:
    rows = [
        {
            "task_id": "t1",
            "task_type": "pick_heat_then_place_in_recep",
            "pddl_params": {"object_target": "Potato", "parent_target": "CounterTop", "object_sliced": False},
            "descriptions": ["heat a potato and put it on the counter", "put a hot potato on the counter"],
        },
        {
            "task_id": "t2",
            "task_type": "pick_and_place_simple",
            "pddl_params": {"object_target": "SoapBar", "parent_target": "Cabinet"},
            "descriptions": ["put soap in the cabinet"],
            "floor_plan": "424",
        },
    ]
    eps, skipped = load_task_list(_task_file(tmp_path, rows), parse_floor_plans("10,219,308,424"))
    assert [e.episode_id for e in eps] == ["t1/0", "t1/1", "t2/0"] and not skipped
    assert eps[0].floor_plan == "FloorPlan10" and eps[2].floor_plan == "FloorPlan424"
    assert eps[0].seed == eps[1].seed  # one task instance, run once per description
    again, _ = load_task_list(_task_file(tmp_path, rows), parse_floor_plans("10,219,308,424"))
    assert again == eps


def test_bad_task_list_is_a_user_error(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="task_type"):
        load_task_list(_task_file(tmp_path, [{"pddl_params": {}}]))
    bad = {"task_type": "pick_and_place_simple", "pddl_params": {"object_target": "Apple"}}
    with pytest.raises(UserError, match="parent_target"):
        load_task_list(_task_file(tmp_path, [bad]))
    with pytest.raises(UserError, match="does not exist"):
        load_task_list(tmp_path / "none.jsonl")
