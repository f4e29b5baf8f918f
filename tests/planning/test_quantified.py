"""Quantified goals (forall, not, or, imply, nesting) through both planners: Fast Downward reads them as they are,
pyperplan gets them grounded over the known objects (``ground.py``, ``strips.py``); the two must agree, and every
plan must reach the goal as written, checked by the validator on the whole problem."""

from __future__ import annotations

import functools
import re
from collections.abc import Callable

import pytest

from egoagent.bench.planning import build_problem
from egoagent.cli import main
from egoagent.errors import UserError
from egoagent.planning import ground, strips
from egoagent.planning.api import ProblemSpec
from egoagent.planning.config import PlannerConfig
from egoagent.planning.dispatch import DEFAULT_DOMAIN, plan
from egoagent.planning.ground import check_goal, ground_goal
from egoagent.planning.pddl import load_domain
from egoagent.planning.strips import NotStrips, to_strips
from egoagent.planning.validate import validate_plan


@functools.cache
def _scene(name: str) -> ProblemSpec:
    """The goal problem of a real floor plan with all its receptacles known (the planning bench's builder)."""
    return build_problem(name, 1.0)[0]


def _of(spec: ProblemSpec, cls: str) -> list[str]:
    return sorted(
        a[1] for a in spec.init if a[0] in ("objectType", "receptacleType") and a[2] == cls + "Type"
    )


def _variant(
    scene: str, name: str, goal: str, change: Callable[[ProblemSpec], None] | None = None
) -> ProblemSpec:
    base = _scene(scene)
    spec = ProblemSpec(name, dict(base.objects), set(base.init), goal)
    if change is not None:
        change(spec)
    return spec


def _open(cls: str, n: int) -> Callable[[ProblemSpec], None]:
    def change(spec: ProblemSpec) -> None:
        spec.init |= {("isOpen", r) for r in _of(spec, cls)[:n]}

    return change


def _lamps_on(n: int) -> Callable[[ProblemSpec], None]:
    def change(spec: ProblemSpec) -> None:
        spec.init |= {("isToggled", o) for o in _of(spec, "DeskLamp")[:n]}

    return change


def _hold(cls: str) -> Callable[[ProblemSpec], None]:
    def change(spec: ProblemSpec) -> None:
        o = _of(spec, cls)[0]
        spec.init = {a for a in spec.init if not (a[0] in _PLACED and a[1] == o)}
        spec.init |= {("holds", o), ("holdsAny",)}

    return change


def _no_objects(spec: ProblemSpec) -> None:
    """Nothing but the room seen yet: no object of type obj at all."""
    gone = {o for o, t in spec.objects.items() if t == "obj"}
    spec.objects = {o: t for o, t in spec.objects.items() if o not in gone}
    spec.init = {a for a in spec.init if gone.isdisjoint(a[1:])}


def _declare(*types: str) -> Callable[[ProblemSpec], None]:
    """Item types the scene has no object of, declared (a goal may name a class not seen)."""

    def change(spec: ProblemSpec) -> None:
        spec.objects |= {t: "itemtype" for t in types}

    return change


def _in_first(cls: str) -> Callable[[ProblemSpec], None]:
    """The objects of ``cls`` all in the scene's first sink basin (one apple in the sink, to be taken out)."""

    def change(spec: ProblemSpec) -> None:
        sink = _of(spec, "SinkBasin")[0]
        loc = next(a[2] for a in spec.init if a[0] == "receptacleAtLocation" and a[1] == sink)
        for o in _of(spec, cls):
            spec.init = {a for a in spec.init if not (a[0] in _PLACED and a[1] == o)}
            spec.init |= {("inReceptacle", o, sink), ("isInReceptacle", o), ("objectAtLocation", o, loc)}
            spec.init |= {("canContain", sink, o)}

    return change


_PLACED = ("inReceptacle", "isInReceptacle", "objectAtLocation")

EVERY_IN = (
    "(forall (?o - obj) (imply (objectType ?o {o}Type) (exists (?r - receptacle)"
    " (and (receptacleType ?r {r}Type) (inReceptacle ?o ?r)))))"
)
ALL_CLOSED = "(forall (?r - receptacle) (imply (receptacleType ?r {r}Type) (not (isOpen ?r))))"
NONE_IN = (
    "(forall (?o - obj ?r - receptacle) (imply (and (objectType ?o {o}Type) (receptacleType ?r {r}Type))"
    " (not (inReceptacle ?o ?r))))"
)
LAMPS = "(forall (?o - obj) (imply (objectType ?o DeskLampType) {state}))"

# name -> (floor plan, goal, change to the initial state, expected status, whether the empty plan reaches it)
CASES: dict[str, tuple[str, str, Callable[[ProblemSpec], None] | None, str, bool]] = {
    "every-tomato-in-the-fridge": (
        "FloorPlan1",
        EVERY_IN.format(o="Tomato", r="Fridge"),
        None,
        "solved",
        False,
    ),
    "every-mug-in-some-cabinet": ("FloorPlan1", EVERY_IN.format(o="Mug", r="Cabinet"), None, "solved", False),
    "every-mug-in-a-cabinet-or-a-drawer": (
        "FloorPlan1",
        "(forall (?o - obj) (imply (objectType ?o MugType) (exists (?r - receptacle) (and (inReceptacle ?o ?r)"
        " (or (receptacleType ?r CabinetType) (receptacleType ?r DrawerType))))))",
        None,
        "solved",
        False,
    ),
    "every-cabinet-closed": (
        "FloorPlan1",
        ALL_CLOSED.format(r="Cabinet"),
        _open("Cabinet", 3),
        "solved",
        False,
    ),
    "every-cabinet-closed-already": ("FloorPlan1", ALL_CLOSED.format(r="Cabinet"), None, "solved", True),
    "no-apple-in-the-sink": (
        "FloorPlan1",
        NONE_IN.format(o="Apple", r="SinkBasin"),
        _in_first("Apple"),
        "solved",
        False,
    ),
    "no-object-seen-yet": ("FloorPlan1", "(forall (?o - obj) (isCooled ?o))", _no_objects, "solved", True),
    "every-watch-in-the-fridge-none-here": (
        "FloorPlan1",
        EVERY_IN.format(o="Watch", r="Fridge"),
        _declare("WatchType"),
        "solved",
        True,
    ),
    "every-spoon-cooled-not-coolable": (
        "FloorPlan1",
        "(forall (?o - obj) (imply (objectType ?o SpoonType) (isCooled ?o)))",
        None,
        "unsolvable",
        False,
    ),
    "every-receptacle-a-fridge": (
        "FloorPlan1",
        "(forall (?r - receptacle) (receptacleType ?r FridgeType))",
        None,
        "unsolvable",
        False,
    ),
    "fridges-open-unless-not-openable": (
        "FloorPlan1",
        "(forall (?r - receptacle) (imply (receptacleType ?r FridgeType) (or (isOpen ?r) (not (openable ?r)))))",
        None,
        "solved",
        False,
    ),
    "no-apple-in-hand": (
        "FloorPlan1",
        "(not (exists (?o - obj) (and (objectType ?o AppleType) (holds ?o))))",
        _hold("Apple"),
        "solved",
        False,
    ),
    "two-foralls": (
        "FloorPlan1",
        f"(and {EVERY_IN.format(o='Tomato', r='Fridge')} {ALL_CLOSED.format(r='Cabinet')})",
        _open("Cabinet", 2),
        "solved",
        False,
    ),
    "exists-and-forall": (
        "FloorPlan1",
        "(and (exists (?o - obj) (and (objectType ?o AppleType) (isCooled ?o)))"
        f" {ALL_CLOSED.format(r='Drawer')})",
        _open("Drawer", 2),
        "solved",
        False,
    ),
    "no-apple-in-any-sink-nested": (
        "FloorPlan1",
        "(forall (?r - receptacle) (imply (receptacleType ?r SinkBasinType)"
        " (not (exists (?o - obj) (and (objectType ?o AppleType) (inReceptacle ?o ?r))))))",
        _in_first("Apple"),
        "solved",
        False,
    ),
    "every-desk-lamp-off": (
        "FloorPlan305",
        LAMPS.format(state="(not (isToggled ?o))"),
        _lamps_on(3),
        "solved",
        False,
    ),
    "every-desk-lamp-on": (
        "FloorPlan305",
        LAMPS.format(state="(isToggled ?o)"),
        _lamps_on(3),
        "solved",
        False,
    ),
    "a-lamp-on-or-every-lamp-off-already": (
        "FloorPlan305",
        f"(or (holds {'{lamp}'}) {LAMPS.format(state='(not (isToggled ?o))')})",
        None,
        "solved",
        True,
    ),
    "every-soap-bar-clean": (
        "FloorPlan402",
        "(forall (?o - obj) (imply (objectType ?o SoapBarType) (isCleaned ?o)))",
        None,
        "solved",
        False,
    ),
    "no-key-chain-on-the-sofa-or-the-ottoman": (
        "FloorPlan203",
        "(forall (?o - obj) (imply (objectType ?o KeyChainType) (forall (?r - receptacle)"
        " (imply (or (receptacleType ?r SofaType) (receptacleType ?r OttomanType)) (not (inReceptacle ?o ?r))))))",
        None,
        "solved",
        False,
    ),
}


def _spec(name: str) -> ProblemSpec:
    scene, goal, change, _, _ = CASES[name]
    if "{lamp}" in goal:
        goal = goal.replace("{lamp}", _of(_scene(scene), "DeskLamp")[0])
    return _variant(scene, name, goal, change)


@pytest.mark.parametrize("name", sorted(CASES))
def test_both_planners_agree_and_their_plans_reach_the_goal_as_written(name: str) -> None:
    spec = _spec(name)
    _, _, _, expected, empty = CASES[name]
    dom = load_domain(DEFAULT_DOMAIN)
    for planner in ("fast-downward", "pyperplan"):
        call = plan(spec, PlannerConfig(name=planner, timeout_s=60, validate_plans=True))
        assert call.status == expected, (planner, call.reason)
        if expected == "solved":
            assert call.validated, planner
            assert validate_plan(dom, spec.objects, spec.init, spec.goal, call.plan) == (True, ""), planner
            assert (call.plan == []) == empty, (planner, call.plan)
            if not empty:  # the plan was needed: the goal does not hold at the start
                assert not validate_plan(dom, spec.objects, spec.init, spec.goal, [])[0]


def test_fast_downward_gets_the_goal_as_written_with_its_requirements(tmp_path) -> None:
    spec = _spec("every-cabinet-closed")
    call = plan(spec, PlannerConfig(name="fast-downward", timeout_s=60, save_pddl_dir=str(tmp_path)))
    assert call.status == "solved" and call.pddl_dir
    domain = (tmp_path / call.pddl_dir.rsplit("/", 1)[-1] / "domain.pddl").read_text()
    problem = (tmp_path / call.pddl_dir.rsplit("/", 1)[-1] / "problem.pddl").read_text()
    goal = problem.split("(:goal", 1)[1]
    assert "(forall (?r - receptacle)" in goal and "(not (receptacleType ?r CabinetType))" in goal
    reqs = domain.split("(:requirements", 1)[1].split(")", 1)[0].split()
    assert {":universal-preconditions", ":disjunctive-preconditions", ":negative-preconditions"} <= set(reqs)


def test_a_variable_that_shadows_an_enclosing_one_is_its_own() -> None:
    """The inner ?o is a receptacle: the writer renames it, the validator and the grounding bind it anew."""
    goal = (
        "(forall (?o - obj) (imply (objectType ?o TomatoType) (exists (?o - receptacle)"
        " (and (receptacleType ?o FridgeType) (openable ?o)))))"
    )
    spec = _variant("FloorPlan1", "shadow", goal)
    for planner in ("fast-downward", "pyperplan"):
        call = plan(spec, PlannerConfig(name=planner, timeout_s=60))
        assert call.status == "solved" and call.plan == [], planner  # the fridge is openable: true already
    dom = load_domain(DEFAULT_DOMAIN)
    assert ground_goal(dom, spec.objects, spec.init, goal) is True
    assert validate_plan(dom, spec.objects, spec.init, goal, [])[0]


def test_grounding_expands_universals_and_folds_static_atoms() -> None:
    spec = _variant("FloorPlan1", "g", ALL_CLOSED.format(r="Cabinet"))
    dom = load_domain(DEFAULT_DOMAIN)
    out = ground_goal(dom, spec.objects, spec.init, spec.goal)
    assert isinstance(out, list) and len(out) == 1
    cabinets = _of(spec, "Cabinet")
    assert sorted(map(str, out[0].literals)) == sorted(str(["not", ["isOpen", c]]) for c in cabinets)
    assert not out[0].params
    # every mug in some cabinet: one cabinet variable per mug, each over the cabinets only
    mugs = ground_goal(dom, spec.objects, spec.init, EVERY_IN.format(o="Mug", r="Cabinet"))
    assert isinstance(mugs, list) and len(mugs) == 1
    assert len(mugs[0].params) == len(_of(spec, "Mug")) == 2
    assert all(sorted(c) == cabinets for c in mugs[0].candidates.values())
    # a choice among classes is the objects it allows, not one disjunct per class and mug
    either = ground_goal(dom, spec.objects, spec.init, CASES["every-mug-in-a-cabinet-or-a-drawer"][1])
    assert isinstance(either, list) and len(either) == 1
    assert all(sorted(c) == sorted(cabinets + _of(spec, "Drawer")) for c in either[0].candidates.values())


def test_independent_existentials_are_reached_in_a_goal_phase_not_one_action_over_their_product() -> None:
    spec = _variant("FloorPlan1", "g", EVERY_IN.format(o="Mug", r="Cabinet"))
    dom = load_domain(DEFAULT_DOMAIN)
    d, _, init, goal = to_strips(dom, spec.objects, spec.init, spec.goal)
    assert goal == [strips.GOAL_FACT]
    parts = [a for a in d.actions.values() if "-part-" in a.name]
    assert len(parts) == 2 and all(len(a.parameters) == 1 for a in parts)
    assert (strips.ACTING,) in init
    assert all(
        strips.ACTING in str(a.precondition) for n, a in d.actions.items() if not strips.is_goal_step(n)
    )


def test_the_blow_up_is_bounded_with_a_message_naming_fast_downward(monkeypatch) -> None:
    spec = _variant("FloorPlan1", "g", "(forall (?a ?b - location) (or (atLocation ?a) (atLocation ?b)))")
    dom = load_domain(DEFAULT_DOMAIN)
    monkeypatch.setattr(ground, "MAX_GROUND_BINDINGS", 10)
    with pytest.raises(NotStrips, match="fast-downward"):
        to_strips(dom, spec.objects, spec.init, spec.goal)
    monkeypatch.setattr(ground, "MAX_GROUND_BINDINGS", 200_000)
    many = "(and " + " ".join(f"(or (holds {m}) (isCooled {m}))" for m in _of(spec, "Spoon") * 3) + ")"
    monkeypatch.setattr(ground, "MAX_DISJUNCTS", 8)
    with pytest.raises(NotStrips, match="disjuncts.*fast-downward"):
        to_strips(dom, spec.objects, spec.init, many)
    call = plan(ProblemSpec("many", spec.objects, spec.init, many), PlannerConfig(name="pyperplan"))
    assert call.status == "error" and "fast-downward" in call.reason


MALFORMED = {
    "(forall (?o) )": "forall takes a variable list and one formula",
    "(forall (?o - obj))": "forall takes a variable list and one formula",
    "(forall (o - obj) (isCooled o))": "bad variable list",
    "(forall (?o - ) (isCooled ?o))": "bad variable list",
    "(exists (?o - gadget) (isCooled ?o))": "unknown type 'gadget'",
    "(forall (?o - obj) (isFrozen ?o))": "unknown predicate 'isFrozen'",
    "(forall (?o - obj) (inReceptacle ?o))": "inReceptacle takes 2 arguments",
    "(forall (?o - obj) (isCooled ?x))": "variable ?x",
    "(forall (?o - obj) (imply (isCooled ?o)))": "imply takes two formulas",
    "(forall (?o - obj) (not (isCooled ?o) (isHeated ?o)))": "not takes one formula",
    "(forall (?o - obj) (isCooled ?o)": "missing ')'",
    "(forall (?r - receptacle) (isCooled ?r))": "is a receptacle, isCooled takes a obj",
}


@pytest.mark.parametrize("goal", sorted(MALFORMED))
def test_a_malformed_quantified_goal_is_a_one_line_user_error(goal: str) -> None:
    spec, dom = _scene("FloorPlan1"), load_domain(DEFAULT_DOMAIN)
    with pytest.raises(UserError, match=re.escape(MALFORMED[goal])) as e:
        check_goal(dom, spec.objects, goal)
    assert "\n" not in str(e.value)
    call = plan(ProblemSpec("bad", spec.objects, spec.init, goal), PlannerConfig(name="fast-downward"))
    assert call.status == "error" and call.reason.startswith("bad problem")


def _problem_file(tmp_path, goal: str):  # noqa: ANN202 - a Path
    p = tmp_path / "p.pddl"
    p.write_text(
        "(define (problem p) (:domain alfred)"
        " (:objects loc_0 loc_1 - location fridge_1 drawer_1 - receptacle FridgeType DrawerType - itemtype)"
        " (:init (atLocation loc_0) (receptacleAtLocation fridge_1 loc_1) (receptacleAtLocation drawer_1 loc_1)"
        " (openable fridge_1) (openable drawer_1) (isOpen fridge_1) (isOpen drawer_1)"
        " (receptacleType fridge_1 FridgeType) (receptacleType drawer_1 DrawerType))"
        f" (:goal {goal}))"
    )
    return p


def test_cli_plans_a_quantified_goal_and_refuses_a_malformed_one_with_exit_2(tmp_path, capsys) -> None:
    every_closed = "(forall (?r - receptacle) (not (isOpen ?r)))"
    problem = _problem_file(tmp_path, every_closed)
    for planner in ("fast-downward", "pyperplan"):
        assert main(["plan", str(DEFAULT_DOMAIN), str(problem), "--planner", planner]) == 0
        out = capsys.readouterr().out
        assert "(closeobject loc_1 fridge_1)" in out.lower() and "(closeobject loc_1 drawer_1)" in out.lower()
    fridges_only = "(forall (?r - receptacle) (imply (receptacleType ?r FridgeType) (not (isOpen ?r))))"
    assert main(["plan", str(DEFAULT_DOMAIN), str(problem), "--goal", fridges_only]) == 0
    out = capsys.readouterr().out.lower()
    assert "(closeobject loc_1 fridge_1)" in out and "drawer_1)" not in out
    for bad in (
        "(forall (?r - receptacle))",
        "(forall (r) (isOpen r))",
        "(forall (?r - receptacle) (isShut ?r))",
    ):
        assert main(["plan", str(DEFAULT_DOMAIN), str(problem), "--goal", bad]) == 2
        err = capsys.readouterr().err.strip()
        assert err and "\n" not in err and "Traceback" not in err
    assert (
        main(["plan", str(DEFAULT_DOMAIN), str(_problem_file(tmp_path, "(forall (?r - receptacle))"))]) == 2
    )


def test_the_validator_joins_an_existential_on_a_variable_bound_outside_it() -> None:
    """(exists (?r) (and (inReceptacle ?o ?r) ...)) under a forall over ?o: the join must take ?o's value."""
    dom = load_domain(DEFAULT_DOMAIN)
    objects = {"mug_1": "obj", "mug_2": "obj", "cab_1": "receptacle", "MugType": "itemtype"}
    objects |= {"CabinetType": "itemtype", "sink_1": "receptacle", "SinkBasinType": "itemtype"}
    init = {("objectType", "mug_1", "MugType"), ("objectType", "mug_2", "MugType")}
    init |= {("receptacleType", "cab_1", "CabinetType"), ("receptacleType", "sink_1", "SinkBasinType")}
    goal = (
        "(forall (?o - obj) (imply (objectType ?o MugType) (exists (?r - receptacle)"
        " (and (inReceptacle ?o ?r) (receptacleType ?r CabinetType)))))"
    )
    both = init | {("inReceptacle", "mug_1", "cab_1"), ("inReceptacle", "mug_2", "cab_1")}
    one = init | {("inReceptacle", "mug_1", "cab_1"), ("inReceptacle", "mug_2", "sink_1")}
    assert validate_plan(dom, objects, both, goal, [])[0]
    assert not validate_plan(dom, objects, one, goal, [])[0]
    shadowed = (  # the inner ?o is a receptacle, not the mug
        "(forall (?o - obj) (imply (objectType ?o MugType) (exists (?o - receptacle)"
        " (and (receptacleType ?o CabinetType) (not (isOpen ?o))))))"
    )
    assert validate_plan(dom, objects, init, shadowed, [])[0]
    assert not validate_plan(dom, objects, init | {("isOpen", "cab_1")}, shadowed, [])[0]
