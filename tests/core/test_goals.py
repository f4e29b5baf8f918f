"""The goal model and ALFRED's catalogue: goals per task type, PDDL round trips, evaluation (success and GC), the
predicates' signatures against the PDDL domain, bad input."""

from __future__ import annotations

import pytest

from egoagent.catalogue import (
    REQUIRED_PARAMS,
    TASK_TYPES,
    TaskParams,
    alfred_goal,
    parse_structured_goal,
)
from egoagent.errors import UserError
from egoagent.goals import PREDICATES, Condition, Goal, Var

PARAMS = {
    "object_target": "Apple",
    "parent_target": "CounterTop",
    "mrecep_target": "Bowl",
    "toggle_target": "DeskLamp",
    "object2_target": "Tomato",
}


@pytest.mark.parametrize("task_type", TASK_TYPES)
def test_every_task_type_round_trips_through_pddl(task_type: str) -> None:
    p = TaskParams(**{k: PARAMS[k] for k in REQUIRED_PARAMS[task_type]})
    g = alfred_goal(task_type, p)
    back = Goal.from_pddl(g.to_pddl())
    assert set(back.conditions) == set(g.conditions)
    assert set(back.variables) == set(g.variables)
    assert set(back.distinct) == set(g.distinct)


def test_heat_goal_is_the_papers_listing_2() -> None:
    g = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Potato", "DiningTable"))
    text = g.to_pddl()
    assert "(objectType ?o PotatoType)" in text
    assert "(receptacleType ?r DiningTableType)" in text
    assert "(isHeated ?o)" in text and "(inReceptacle ?o ?r)" in text


def test_sliced_adds_a_condition_and_two_objects_must_differ() -> None:
    g = alfred_goal("pick_two_obj_and_place", TaskParams("Apple", "Fridge", object_sliced=True))
    assert Condition("isSliced", ("o",)) in g.conditions and Condition("isSliced", ("o2",)) in g.conditions
    assert g.distinct == (("o", "o2"),)
    assert "(not (= ?o ?o2))" in g.to_pddl()


def test_evaluate_counts_the_best_binding() -> None:
    g = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Potato", "CounterTop"))
    cands = {"Potato": ["p1", "p2"], "CounterTop": ["c1"]}
    facts = {("isHeated", ("p2",)), ("inReceptacle", ("p1", "c1"))}
    assert g.evaluate(cands, lambda pred, ids: (pred, ids) in facts) == (1, 2)
    facts.add(("inReceptacle", ("p2", "c1")))
    assert g.evaluate(cands, lambda pred, ids: (pred, ids) in facts) == (2, 2)
    assert g.evaluate({"Potato": ["p1"]}, lambda *_: True) == (0, 2)  # no counter top at all


def test_two_objects_need_two_distinct_instances() -> None:
    g = alfred_goal("pick_two_obj_and_place", TaskParams("Apple", "Fridge"))
    facts = {("inReceptacle", ("a1", "f"))}
    met, total = g.evaluate({"Apple": ["a1"], "Fridge": ["f"]}, lambda p, i: (p, i) in facts)
    assert (met, total) == (0, 2)  # one apple cannot be both
    met, total = g.evaluate({"Apple": ["a1", "a2"], "Fridge": ["f"]}, lambda p, i: (p, i) in facts)
    assert (met, total) == (1, 2)


def test_structured_goal() -> None:
    assert parse_structured_goal("pick_heat_then_place_in_recep:Potato:DiningTable") == (
        "pick_heat_then_place_in_recep",
        TaskParams("Potato", "DiningTable"),
    )
    tt, p = parse_structured_goal("pick_and_place_simple:Apple:Fridge:sliced")
    assert p.object_sliced and tt == "pick_and_place_simple"


@pytest.mark.parametrize(
    "text",
    [
        "bogus_type:Apple",
        "pick_and_place_simple:Apple",
        "(exists (?o - obj) (and (flying ?o)))",
        "(exists (?o",
        "",
    ],
)
def test_bad_goals_are_user_errors(text: str) -> None:
    with pytest.raises(UserError):
        if text.startswith("(") or not text:
            Goal.from_pddl(text)
        else:
            parse_structured_goal(text)


def test_condition_kinds_are_checked() -> None:
    with pytest.raises(UserError, match="kind"):
        Goal((Var("r", "receptacle", "Fridge"),), (Condition("holds", ("r",)),))


def test_goal_predicates_have_the_pddl_domains_signatures() -> None:
    from egoagent.domains.alfred.domain import PDDL_PATH
    from egoagent.planning.pddl import load_domain

    dom = load_domain(PDDL_PATH)
    for pred, kinds in PREDICATES.items():
        if pred == "near":  # written out as (atLocation ?l) (objectAtLocation ?o ?l)
            assert {"atLocation", "objectAtLocation"} <= set(dom.predicates)
            continue
        assert tuple(t for _, t in dom.predicates[pred]) == kinds, pred
