"""The plan validator's quantifiers over objects by type, and its type check of a step's arguments."""

from __future__ import annotations

from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.pddl import load_domain
from egoagent.planning.validate import validate_plan

OBJECTS = {"loc_0": "location", "loc_1": "location", "apple_1": "obj"}


def test_universal_and_unjoined_existential_goals_range_over_the_objects_of_a_type() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    init = {("atLocation", "loc_0")}
    everywhere_but = "(forall (?l - location) (or (atLocation ?l) (= ?l loc_0)))"
    assert not validate_plan(d, OBJECTS, init, everywhere_but, [])[0]
    assert validate_plan(d, OBJECTS, init, everywhere_but, [("move", "loc_0", "loc_1")])[0]
    somewhere_else = "(exists (?l - location) (not (atLocation ?l)))"  # no positive atom to join on
    assert validate_plan(d, OBJECTS, init, somewhere_else, [])[0]
    assert not validate_plan(d, OBJECTS, init, "(exists (?o - obj) (not (= ?o apple_1)))", [])[0]


def test_a_step_whose_argument_is_not_of_the_parameters_type_is_rejected() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    ok, why = validate_plan(d, OBJECTS, {("atLocation", "loc_0")}, "(and)", [("move", "loc_0", "apple_1")])
    assert not ok and "apple_1 is not an object of type location" in why
    ok, why = validate_plan(d, OBJECTS, {("atLocation", "loc_0")}, "(and)", [("move", "loc_0", "loc_9")])
    assert not ok and "loc_9 is not an object" in why


def test_a_prepared_start_gives_the_same_verdicts_as_building_it_then() -> None:
    """dispatch builds the validator's starting point while the planner runs; the verdicts must not change."""
    from egoagent.planning.validate import prepare

    from .conftest import SKILLS, skill_problem

    dom = load_domain(DEFAULT_DOMAIN)
    for name in SKILLS:
        spec, plan_steps = skill_problem(name)
        for steps in (plan_steps, plan_steps[:-1], list(reversed(plan_steps))):
            fresh = validate_plan(dom, spec.objects, spec.init, spec.goal, steps)
            start = prepare(dom, spec.objects, spec.init)
            assert validate_plan(dom, spec.objects, spec.init, spec.goal, steps, start) == fresh, (
                name,
                steps,
            )
