"""Task generation: parameters valid for the room, seeded placement, replay, custom goals, bad input."""

from __future__ import annotations

import json

import pytest

from egoagent.catalogue import TASK_TYPES, TaskParams, alfred_goal
from egoagent.errors import UserError
from egoagent.sim import vocab
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.expert import solve
from egoagent.sim.tasks import goal_of, sample_task, supported_task_types, task_from_goal, task_from_params

SCENE_OF = {
    "Kitchen": "FloorPlan1",
    "LivingRoom": "FloorPlan201",
    "Bedroom": "FloorPlan301",
    "Bathroom": "FloorPlan401",
}


def replay_succeeds(task) -> bool:  # noqa: ANN001
    plan = solve(task)
    assert plan is not None and len(plan) == task.expert_path_length
    env = HouseholdEnv()
    env.reset(task)
    for a in plan:
        env.step(a)
    met, total = env.goal_progress()
    return met == total


@pytest.mark.parametrize("task_type", TASK_TYPES)
def test_every_type_samples_a_solvable_task(task_type: str) -> None:
    room = next(
        r for r in sorted(vocab.ALL_GOALS_VALID[task_type]) if r != "Bathroom" or "clean" in task_type
    )
    task = sample_task(SCENE_OF[room], task_type, 1)
    assert task.task_type == task_type and task.expert_path_length and task.expert_path_length > 0
    assert 1 <= len({o["class"] for o in task.world["objects"]})
    assert replay_succeeds(task)


def test_sampling_is_deterministic_and_replays_from_json() -> None:
    a = sample_task("FloorPlan1", "pick_cool_then_place_in_recep", 7)
    b = sample_task("FloorPlan1", "pick_cool_then_place_in_recep", 7)
    assert a == b and a.seed == 7
    again = type(a).model_validate(json.loads(a.model_dump_json()))
    assert replay_succeeds(again)
    counts: dict[str, int] = {}
    for o in a.world["objects"]:
        counts[o["class"]] = counts.get(o["class"], 0) + 1
    assert max(counts.values()) <= 3


def test_some_objects_start_inside_closed_receptacles() -> None:
    task = sample_task("FloorPlan1", "pick_and_place_simple", 0)
    parents = {o["parent"].split("|")[0] for o in task.world["objects"]}
    assert parents & {"Cabinet", "Drawer", "Fridge", "Microwave"}


def test_task_from_alfred_params() -> None:
    params = {
        "object_target": "Tomato",
        "parent_target": "Fridge",
        "mrecep_target": "Pan",
        "toggle_target": None,
        "object_sliced": True,
    }
    task = task_from_params(
        "FloorPlan1", "pick_and_place_with_movable_recep", params, seed=3, task_id="trial_x"
    )
    assert task.task_id == "trial_x" and task.params.mrecep_target == "Pan"
    assert goal_of(task) == alfred_goal("pick_and_place_with_movable_recep", TaskParams(**params))
    assert replay_succeeds(task)


def test_swapped_alfred_params_are_read_as_meant() -> None:
    swapped = {
        "object_target": "Apple",
        "parent_target": "Pan",
        "mrecep_target": "CounterTop",
        "object_sliced": True,
    }
    task = task_from_params("FloorPlan1", "pick_and_place_with_movable_recep", swapped, 0)
    assert (task.params.mrecep_target, task.params.parent_target) == ("Pan", "CounterTop")


def test_custom_pddl_goal() -> None:
    pddl = (
        "(exists (?o - obj ?r - receptacle) (and (objectType ?o MugType) (receptacleType ?r CabinetType)"
        " (isCleaned ?o) (isHeated ?o) (inReceptacle ?o ?r)))"
    )
    task = task_from_goal("FloorPlan1", pddl, seed=0)
    assert task.task_type == "custom" and goal_of(task).to_pddl() == pddl
    assert replay_succeeds(task)


def test_bad_input_names_the_choices() -> None:
    with pytest.raises(UserError, match="pick_and_place_simple"):
        sample_task("FloorPlan1", "make_coffee", 0)
    with pytest.raises(UserError, match="Kitchen"):
        sample_task("FloorPlan301", "pick_heat_then_place_in_recep", 0)
    with pytest.raises(UserError, match="FloorPlan1-30"):
        sample_task("FloorPlan0", "pick_and_place_simple", 0)
    with pytest.raises(UserError, match="receptacle it has"):
        task_from_params(
            "FloorPlan1", "pick_and_place_simple", {"object_target": "Apple", "parent_target": "Bed"}, 0
        )
    wrong = {"object_target": "Apple", "parent_target": "CounterTop", "mrecep_target": "Fridge"}
    with pytest.raises(UserError, match="Bowl, Box"):
        task_from_params("FloorPlan1", "pick_and_place_with_movable_recep", wrong, 0)
    with pytest.raises(UserError, match="unknown task parameter"):
        task_from_params("FloorPlan1", "pick_and_place_simple", {"object": "Apple"}, 0)


def test_supported_types_follow_the_room_table() -> None:
    kitchen = supported_task_types("FloorPlan1")
    assert "pick_heat_then_place_in_recep" in kitchen and "look_at_obj_in_light" not in kitchen
    assert "look_at_obj_in_light" in supported_task_types("FloorPlan301")
