"""Staging goals over every object of a class (issue 28): false at the start, one instance hidden, solved by the
expert, and ALFRED's own tasks staged exactly as before."""

from __future__ import annotations

import hashlib

import pytest

from egoagent.errors import UserError
from egoagent.evaluation.suites import instantiate, load_suite
from egoagent.sim import vocab
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.expert import solve
from egoagent.sim.tasks import sample_task, task_from_goal, task_from_params

# one task of each universal type (the six families of issue 28: two-class, state change x3, ...)
FAMILIES = [
    ("FloorPlan1", "put_all_in_recep", {"object_target": "Egg", "parent_target": "Fridge"}),
    (
        "FloorPlan2",
        "put_all_two_in_recep",
        {"object_target": "Apple", "object2_target": "Tomato", "parent_target": "CounterTop"},
    ),
    ("FloorPlan3", "heat_all", {"object_target": "Potato"}),
    ("FloorPlan4", "cool_all", {"object_target": "Apple"}),
    ("FloorPlan5", "clean_all", {"object_target": "Mug"}),
    ("FloorPlan6", "close_all_recep", {"parent_target": "Cabinet"}),
    ("FloorPlan301", "turn_off_all", {"toggle_target": "DeskLamp"}),
    ("FloorPlan7", "remove_all_from_recep", {"object_target": "Apple", "parent_target": "CounterTop"}),
    ("FloorPlan402", "put_all_in_recep", {"object_target": "SoapBar", "parent_target": "CounterTop"}),
]


def _env(task):  # noqa: ANN001, ANN202
    env = HouseholdEnv()
    env.reset(task)
    return env


@pytest.mark.parametrize(("floor_plan", "task_type", "params"), FAMILIES)
def test_each_family_is_false_at_the_start_and_the_expert_makes_it_true(
    floor_plan: str, task_type: str, params: dict[str, str]
) -> None:
    task = task_from_params(floor_plan, task_type, params, seed=3)
    env = _env(task)
    met, total = env.goal_progress()
    assert met < total, "the goal already holds at the start"
    w = env.world
    assert w is not None
    cls = params.get("object_target") or params.get("toggle_target") or params["parent_target"]
    things = [t for t in w.things.values() if t.cls == cls]
    assert len(things) >= 2
    if task_type in ("put_all_in_recep", "put_all_two_in_recep", "heat_all", "cool_all", "clean_all"):
        assert any(w.enclosed(t.id) for t in things), "no instance hidden in a closed receptacle"
    if task_type == "close_all_recep":
        assert task.world["open"] and all(w.things[r].cls == cls for r in task.world["open"])
    if task_type == "turn_off_all":
        assert task.world["toggled"]
    if task_type == "clean_all":
        assert all(t.is_dirty for t in things)
    plan = solve(task)
    assert plan is not None and len(plan) == task.expert_path_length > 0
    for a in plan:
        _, _, info = env.step(a)
        assert info.success, info.error
    met, total = env.goal_progress()
    assert met == total
    # the expert found every one: each instance satisfies the goal on its own
    assert total >= len(things) or task_type == "close_all_recep"


def test_remove_all_starts_with_some_in_the_receptacle() -> None:
    task = task_from_params(
        "FloorPlan7", "remove_all_from_recep", {"object_target": "Apple", "parent_target": "CounterTop"}, 3
    )
    w = _env(task).world
    assert w is not None
    assert any(
        any(w.things[a].cls == "CounterTop" for a in w.ancestors(t.id))
        for t in w.things.values()
        if t.cls == "Apple"
    )


def test_a_quantified_pddl_goal_is_staged_and_solved() -> None:
    goal = (
        "(forall (?o - obj) (imply (objectType ?o EggType) "
        "(exists (?r - receptacle) (and (receptacleType ?r FridgeType) (inReceptacle ?o ?r)))))"
    )
    task = task_from_goal("FloorPlan1", goal, seed=5)
    assert task.task_type == "custom" and task.expert_path_length
    assert _env(task).goal_progress()[0] == 0


def test_a_goal_the_simulator_cannot_stage_is_a_user_error() -> None:
    goal = "(forall (?o - obj) (or (objectType ?o EggType) (isCooled ?o)))"
    with pytest.raises(UserError, match="cannot stage"):
        task_from_goal("FloorPlan1", goal, seed=5)


def test_universal_parameters_are_checked() -> None:
    with pytest.raises(UserError, match="openable"):
        task_from_params("FloorPlan1", "close_all_recep", {"parent_target": "CounterTop"}, 1)
    with pytest.raises(UserError, match="no reachable Fridge"):
        task_from_params("FloorPlan301", "cool_all", {"object_target": "Apple"}, 1)


def test_sampling_a_universal_type_is_deterministic() -> None:
    a = sample_task("FloorPlan12", "put_all_two_in_recep", 4)
    assert a == sample_task("FloorPlan12", "put_all_two_in_recep", 4)
    assert a.params.object_target and a.params.object2_target and not a.params.object_sliced


# valid_unseen's first episode of each ALFRED type, staged at 376e081 (before universal staging): the suites'
# figures depend on these worlds staying byte-identical.
BEFORE = {
    "valid_unseen/0": "75d0b9ec38dec648",
    "valid_unseen/143": "311c36009f281dbe",
    "valid_unseen/269": "90ff8ae2d6ad10b4",
    "valid_unseen/393": "944d70fbf96206cc",
    "valid_unseen/508": "47fef1908bc7bc12",
    "valid_unseen/620": "b6ea28b4ee33d92a",
    "valid_unseen/727": "ed0f23f48c3f6218",
}


def test_alfred_tasks_stage_as_before() -> None:
    eps = {e.episode_id: e for e in load_suite("valid_unseen")}
    for eid, digest in BEFORE.items():
        task = instantiate(eps[eid])
        assert hashlib.sha256(task.model_dump_json().encode()).hexdigest()[:16] == digest, eid


def test_the_universal_suite_covers_every_family_and_room() -> None:
    eps = load_suite("universal")
    assert len(eps) >= 140
    types = {e.task_type for e in eps}
    assert len(types) == 8
    rooms = {vocab.room_of(e.floor_plan) for e in eps}
    assert rooms == {"Kitchen", "LivingRoom", "Bedroom", "Bathroom"}
    assert not {e.floor_plan for e in eps} & {"FloorPlan10", "FloorPlan219", "FloorPlan308", "FloorPlan424"}
    assert all(e.description for e in eps)


@pytest.mark.slow
def test_the_descriptions_read_back_as_their_episodes() -> None:
    from egoagent.language.parser import load_parser

    parser = load_parser()
    eps = load_suite("universal")[::4]
    for e, parsed in zip(eps, parser.parse_many([e.description for e in eps]), strict=True):
        assert (parsed.task_type, parsed.params) == (e.task_type, e.params), e.description


@pytest.mark.slow
def test_the_universal_suite_file_is_what_the_generator_makes() -> None:
    from egoagent.evaluation.episodes import read_jsonl
    from egoagent.evaluation.suites import SUITE_DIR, generate_suite

    header, eps = generate_suite("universal")
    assert (header, eps) == read_jsonl(SUITE_DIR / "universal.jsonl")
    spec = eps[0]
    task = instantiate(spec)
    assert task.goal == spec.goal_pddl() and task.start_pose == spec.start_pose
