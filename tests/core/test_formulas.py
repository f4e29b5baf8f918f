"""Quantified goals (``egoagent.formulas``): reading, writing, evaluation, the classes that could hide a
counterexample, and the one-line errors of malformed goals."""

from __future__ import annotations

import pytest

from egoagent.catalogue import UNIVERSAL_TASK_TYPES, TaskParams, alfred_goal
from egoagent.errors import UserError
from egoagent.formulas import FormulaGoal, read_goal
from egoagent.goals import Goal

EVERY_EGG_IN_FRIDGE = (
    "(forall (?o - obj) (imply (objectType ?o EggType) (exists (?r - receptacle) "
    "(and (receptacleType ?r FridgeType) (inReceptacle ?o ?r)))))"
)
NO_APPLE_IN_SINK = (
    "(forall (?o - obj ?r - receptacle) (imply (and (objectType ?o AppleType) "
    "(receptacleType ?r SinkBasinType)) (not (inReceptacle ?o ?r))))"
)
RECEPTACLES = {"Fridge", "SinkBasin", "Cabinet", "CounterTop"}


class World:
    """A tiny world: things by class, parents and flags."""

    def __init__(
        self, things: dict[str, str], parent: dict[str, str] | None = None, flags: set | None = None
    ):
        self.things, self.parent, self.flags = things, dict(parent or {}), set(flags or ())

    def candidates(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for i, c in self.things.items():
            out.setdefault(c, []).append(i)
        return out

    def truth(self, pred: str, ids: tuple[str, ...]) -> bool:
        if pred == "inReceptacle":
            return self.parent.get(ids[0]) == ids[1]
        return (pred, ids[0]) in self.flags

    def kind(self, cls: str) -> str:
        return "receptacle" if cls in RECEPTACLES else "obj"

    def evaluate(self, goal) -> tuple[int, int]:
        return goal.evaluate(self.candidates(), self.truth, self.kind)


def test_read_goal_keeps_conjunctions_as_goals_and_reads_the_rest_as_formulas() -> None:
    conj = "(exists (?o - obj ?r - receptacle) (and (objectType ?o EggType) (receptacleType ?r FridgeType) (inReceptacle ?o ?r)))"
    assert isinstance(read_goal(conj), Goal)
    g = read_goal(EVERY_EGG_IN_FRIDGE)
    assert isinstance(g, FormulaGoal)
    assert read_goal(g.to_pddl()) == g  # written and read back: the same formula
    assert g.types == {"Egg", "Fridge"} and g.predicates == {"inReceptacle"}


def test_every_egg_in_the_fridge_counts_one_condition_per_egg() -> None:
    g = read_goal(EVERY_EGG_IN_FRIDGE)
    w = World(
        {"e1": "Egg", "e2": "Egg", "f": "Fridge", "c": "CounterTop", "a": "Apple"}, {"e1": "f", "e2": "c"}
    )
    assert w.evaluate(g) == (1, 2)
    w.parent["e2"] = "f"
    assert w.evaluate(g) == (2, 2)
    no_eggs = World({"f": "Fridge", "a": "Apple"})
    assert no_eggs.evaluate(g) == (1, 1)  # vacuously true, one condition met
    assert g.hiding_classes() == frozenset({"Egg"})


def test_negative_goals_and_their_hiding_classes() -> None:
    g = read_goal(NO_APPLE_IN_SINK)
    w = World({"a1": "Apple", "a2": "Apple", "s": "SinkBasin"}, {"a1": "s"})
    assert w.evaluate(g) == (1, 2)
    del w.parent["a1"]
    assert w.evaluate(g) == (2, 2)
    assert g.hiding_classes() == frozenset({"Apple", "SinkBasin"})
    # "no egg is heated", written with a negated existential: its variable ranges universally
    h = read_goal("(not (exists (?o - obj) (and (objectType ?o EggType) (isHeated ?o))))")
    assert h.hiding_classes() == frozenset({"Egg"})
    hot = World({"e": "Egg"}, flags={("isHeated", "e")})
    assert hot.evaluate(h) == (0, 1)


def test_disjunctions_nesting_and_unguarded_variables() -> None:
    lamps = read_goal(
        "(forall (?o - obj) (imply (or (objectType ?o DeskLampType) (objectType ?o FloorLampType)) "
        "(not (isToggled ?o))))"
    )
    assert lamps.hiding_classes() == frozenset({"DeskLamp", "FloorLamp"})
    w = World({"d": "DeskLamp", "f": "FloorLamp", "x": "Apple"}, flags={("isToggled", "f")})
    assert w.evaluate(lamps) == (1, 2)
    # an existential goal with a disjunction: seeing more never makes it false
    either = read_goal(
        "(or (exists (?o - obj) (and (objectType ?o EggType) (isCooled ?o))) "
        "(exists (?o - obj) (and (objectType ?o AppleType) (isCooled ?o))))"
    )
    assert either.hiding_classes() == frozenset()
    assert World({"a": "Apple"}, flags={("isCooled", "a")}).evaluate(either) == (1, 1)
    # a universal with no class guard: any object could make it false
    every = read_goal("(forall (?o - obj) (isCooled ?o))")
    assert every.hiding_classes() is None
    assert World({"a": "Apple", "b": "Egg", "f": "Fridge"}, flags={("isCooled", "a")}).evaluate(every) == (
        1,
        2,
    )


def test_mixed_existential_and_universal_conjuncts() -> None:
    g = read_goal(
        "(and (exists (?m - obj) (and (objectType ?m MugType) (isCleaned ?m))) "
        "(forall (?r - receptacle) (imply (receptacleType ?r CabinetType) (not (isOpen ?r)))))"
    )
    w = World({"m": "Mug", "c1": "Cabinet", "c2": "Cabinet"}, flags={("isCleaned", "m"), ("isOpen", "c2")})
    assert w.evaluate(g) == (2, 3)
    assert g.hiding_classes() == frozenset({"Cabinet"})


@pytest.mark.parametrize("task_type", UNIVERSAL_TASK_TYPES)
def test_every_universal_task_type_has_a_goal_that_reads_back(task_type: str) -> None:
    p = TaskParams(
        object_target="Egg", object2_target="Apple", parent_target="Fridge", toggle_target="DeskLamp"
    )
    g = alfred_goal(task_type, p)
    assert isinstance(g, FormulaGoal)
    assert read_goal(g.to_pddl()) == g
    assert g.hiding_classes()  # each is over every object of a class


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("(forall (?o) (isHeated ?o))", "without a type"),
        ("(forall (?o - obj))", "variable list and one body"),
        ("(forall (?o - obj) (glows ?o))", "unknown goal predicate 'glows'"),
        ("(forall (?o - obj) (isOpen ?o))", "must be of type receptacle"),
        ("(forall (?o - location) (isHeated ?o))", "obj or receptacle"),
        ("(and (isHeated ?x))", "undeclared variable"),
        ("(forall (?o - obj) (imply (objectType ?o Egg) (isHeated ?o)))", "<Class>Type"),
        ("(forall (?o - obj) (imply (isHeated ?o)))", "exactly two formulas"),
        ("(forall (?o - obj) (isHeated ?o)", "missing ')'"),
        ("(not)", "exactly one formula"),
    ],
)
def test_malformed_goals_get_one_line_errors(text: str, says: str) -> None:
    with pytest.raises(UserError) as e:
        read_goal(text)
    line = str(e.value)
    assert says in line and "\n" not in line
