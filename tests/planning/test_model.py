"""Fast tests of the planning layer without a planner: PDDL reading, ExploreAct, STRIPS compilation, validation."""

from __future__ import annotations

import pytest

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.errors import UserError
from egoagent.planning.api import ExploreSpec, ProblemSpec
from egoagent.planning.dispatch import DEFAULT_DOMAIN, resolve
from egoagent.planning.explore import explore_problem, map_back
from egoagent.planning.pddl import load_domain, parse_domain, parse_problem
from egoagent.planning.strips import GOAL_ACTION, to_strips
from egoagent.planning.validate import validate_plan
from egoagent.planning.write import write_pddl

from .conftest import DATA, SKILLS, fridge_exploration, skill_problem

SKILL_ACTIONS = set(SKILLS)


def test_domain_has_every_skill_with_the_agreed_parameters() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    assert set(d.actions) == SKILL_ACTIONS
    assert [p for p, _ in d.actions["pickupObjectFromObject"].parameters] == ["?l", "?o", "?m"]
    assert "unknown" not in d.predicates and "unvisited" in d.predicates


@pytest.mark.parametrize("skill", SKILLS)
def test_expected_skill_plans_validate(skill: str) -> None:
    spec, expected = skill_problem(skill)
    d = load_domain(DEFAULT_DOMAIN)
    ok, why = validate_plan(d, spec.objects, spec.init, spec.goal, expected)
    assert ok, why
    assert not validate_plan(d, spec.objects, spec.init, spec.goal, [])[0]


def test_validator_rejects_inapplicable_steps() -> None:
    spec, _ = skill_problem("putObject")
    d = load_domain(DEFAULT_DOMAIN)
    ok, why = validate_plan(
        d, spec.objects, spec.init, spec.goal, [("putObject", "loc_1", "apple_1", "countertop_1")]
    )
    assert not ok and "precondition" in why
    ok, why = validate_plan(d, spec.objects, spec.init, spec.goal, [("fly", "loc_1")])
    assert not ok and "no action" in why


def test_validator_ignores_case_and_applies_deletes() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    objs = {"Loc_0": "location", "LOC_1": "location"}
    init = {("ATLOCATION", "Loc_0")}
    assert validate_plan(d, objs, init, "(atLocation loc_1)", [("MOVE", "loc_0", "Loc_1")])[0]
    back_twice = [("move", "loc_0", "loc_1"), ("move", "loc_0", "loc_1")]  # (atLocation loc_0) is gone
    ok, why = validate_plan(d, objs, init, "(atLocation loc_1)", back_twice)
    assert not ok and "step 2" in why


def test_exploration_domain_reuses_the_original_actions_text() -> None:
    """Writing an exploration domain with its original as ``base`` gives the text written from scratch."""
    d = load_domain(DEFAULT_DOMAIN)
    spec = fridge_exploration()
    ed, ep, _ = explore_problem(d, spec)
    fresh = write_pddl(ed, ep.name, ep.objects, ep.init, ep.goal)
    assert write_pddl(ed, ep.name, ep.objects, ep.init, ep.goal, base=d) == fresh
    assert "move__explore__loc_2" in fresh[0] and "(:action openObject" in fresh[0]
    other = load_domain(DATA / "gripper_rooms.pddl")  # not a base of ed: everything is written
    assert write_pddl(ed, ep.name, ep.objects, ep.init, ep.goal, base=other) == fresh


def test_existential_goal_is_checked_by_binding_variables() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    goal = alfred_goal("pick_and_place_simple", TaskParams("Apple", "CounterTop")).to_pddl()
    objs = {
        "loc_0": "location",
        "apple_1": "obj",
        "countertop_1": "receptacle",
        "AppleType": "itemtype",
        "CounterTopType": "itemtype",
    }
    init = {
        ("atLocation", "loc_0"),
        ("objectType", "apple_1", "AppleType"),
        ("receptacleType", "countertop_1", "CounterTopType"),
    }
    assert not validate_plan(d, objs, init, goal, [])[0]
    assert validate_plan(d, objs, init | {("inReceptacle", "apple_1", "countertop_1")}, goal, [])[0]


def test_explore_act_on_a_non_alfred_domain() -> None:
    d = load_domain(DATA / "gripper_rooms.pddl")
    objs = {"room_a": "room", "room_b": "room", "room_c": "room", "ball_1": "ball"}
    spec = ProblemSpec(
        "rooms",
        objs,
        {("at-robby", "room_a"), ("connected", "room_a", "room_b")},
        "(and)",
        ExploreSpec(("room_b", "room_c"), {"move": "?to"}, exclude_actions=("drop",)),
    )
    ed, ep, copies = explore_problem(d, spec)
    assert set(copies) == {"move__explore__room_b", "move__explore__room_c"}
    assert "drop" not in ed.actions and "pick" in ed.actions
    assert ep.goal == "(and (explored) (not (holdsAny)))"
    assert ("unvisited", "room_b") in ep.init and "room_b" in ed.constants and "room_b" not in ep.objects
    assert map_back(("move__explore__room_b", "room_a"), copies) == ("move", "room_a", "room_b")
    ok, why = validate_plan(ed, ep.objects, ep.init, ep.goal, [("move__explore__room_b", "room_a")])
    assert ok, why
    assert not validate_plan(ed, ep.objects, ep.init, ep.goal, [("move__explore__room_c", "room_a")])[0]
    # holding a ball that no known place can take, the agent explores carrying it: no free hand asked for
    spec.init |= {("holding", "ball_1"), ("holdsAny",)}
    spec.explore = ExploreSpec(("room_b",), {"move": "?to"}, hand_empty=False)
    ed, ep, _ = explore_problem(d, spec)
    assert ep.goal == "(explored)"
    assert validate_plan(ed, ep.objects, ep.init, ep.goal, [("move__explore__room_b", "room_a")])[0]


def test_strips_compilation_removes_negation_equality_and_quantifier() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    goal = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Potato", "CounterTop")).to_pddl()
    objs = {
        "loc_0": "location",
        "loc_1": "location",
        "potato_1": "obj",
        "PotatoType": "itemtype",
        "CounterTopType": "itemtype",
    }
    sd, sobjs, sinit, sgoal = to_strips(d, objs, {("atLocation", "loc_0")}, goal)
    dom_text, prob_text = write_pddl(sd, "p", sobjs, sinit, sgoal)
    assert "(not (" not in dom_text.split(":action move")[1].split(":effect")[0]
    assert "exists" not in dom_text + prob_text
    assert ("neq-location-location", "loc_0", "loc_1") in sinit and ("not-holdsAny",) in sinit
    assert GOAL_ACTION in sd.actions and "PotatoType" in sd.constants and "PotatoType" not in sobjs


def test_reader_round_trips_a_written_problem() -> None:
    spec, _ = skill_problem("putObject")
    d = load_domain(DEFAULT_DOMAIN)
    dom_text, prob_text = write_pddl(d, spec.name, spec.objects, spec.init, spec.goal)
    assert set(parse_domain(dom_text).actions) == SKILL_ACTIONS
    _, back = parse_problem(prob_text)
    assert back.objects == spec.objects and back.init == spec.init


def test_unknown_planner_lists_installed_engines() -> None:
    with pytest.raises(UserError) as e:
        resolve("no-such-planner")
    assert "fast-downward" in str(e.value) and "pyperplan" in str(e.value)


def test_pruning_keeps_what_the_goal_needs_and_plans_still_validate() -> None:
    from egoagent.planning.prune import prune

    d = load_domain(DEFAULT_DOMAIN)
    goal = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Potato", "CounterTop")).to_pddl()
    objs = {
        "loc_0": "location",
        "loc_1": "location",
        "loc_2": "location",
        "potato_1": "obj",
        "mug_1": "obj",
        "countertop_1": "receptacle",
        "microwave_1": "receptacle",
        "shelf_1": "receptacle",
        "PotatoType": "itemtype",
        "MugType": "itemtype",
        "CounterTopType": "itemtype",
        "ShelfType": "itemtype",
        "MicrowaveType": "itemtype",
    }
    init = {
        ("atLocation", "loc_0"),
        ("objectType", "potato_1", "PotatoType"),
        ("objectType", "mug_1", "MugType"),
        ("receptacleType", "countertop_1", "CounterTopType"),
        ("receptacleType", "shelf_1", "ShelfType"),
        ("receptacleType", "microwave_1", "MicrowaveType"),
        ("heater", "microwave_1"),
        ("heatable", "potato_1"),
        ("pickupable", "potato_1"),
        ("pickupable", "mug_1"),
        ("receptacleAtLocation", "countertop_1", "loc_0"),
        ("receptacleAtLocation", "microwave_1", "loc_1"),
        ("receptacleAtLocation", "shelf_1", "loc_2"),
        ("inReceptacle", "potato_1", "shelf_1"),
        ("isInReceptacle", "potato_1"),
        ("objectAtLocation", "potato_1", "loc_2"),
        ("objectAtLocation", "mug_1", "loc_0"),
        ("canContain", "countertop_1", "potato_1"),
    }
    spec = ProblemSpec("p", objs, init, goal)
    small = prune(d, spec)
    assert {"potato_1", "countertop_1", "microwave_1", "shelf_1", "loc_0", "loc_1", "loc_2"} <= set(
        small.objects
    )
    assert "mug_1" not in small.objects and "MugType" not in small.objects
    assert all("mug_1" not in a for a in small.init)
    plan = [
        ("move", "loc_0", "loc_2"),
        ("pickupObjectFrom", "loc_2", "potato_1", "shelf_1"),
        ("move", "loc_2", "loc_1"),
        ("heatObject", "loc_1", "potato_1", "microwave_1"),
        ("move", "loc_1", "loc_0"),
        ("putObject", "loc_0", "potato_1", "countertop_1"),
    ]
    assert validate_plan(d, small.objects, small.init, goal, plan)[0]
    assert validate_plan(d, objs, init, goal, plan)[0]


def test_a_directory_given_as_a_pddl_file_is_named_as_one(tmp_path):
    from egoagent.planning.pddl import load_problem

    with pytest.raises(UserError, match="is a directory"):
        load_domain(tmp_path)
    with pytest.raises(UserError, match="is a directory"):
        load_problem(tmp_path)
    with pytest.raises(UserError, match="does not exist"):
        load_problem(tmp_path / "missing.pddl")
