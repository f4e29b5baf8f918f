"""Mental state updates from perception and the problem written from it (relevance pruning, key locations)."""

from __future__ import annotations

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import build_problem
from egoagent.planning.api import ExploreSpec
from egoagent.sim import vocab
from egoagent.sim.api import ObjectState, ObjectView, Observation, Pose


def view(oid: str, cls: str, parent: str | None = None, dist: float = 1.0, **state: bool) -> ObjectView:
    return ObjectView(
        object_id=oid,
        object_type=cls,
        distance=dist,
        bbox=(10, 10, 20, 20),
        state=ObjectState(**state),
        parent_id=parent,
        is_receptacle=cls in vocab.STATIC_RECEPTACLES,
        properties=vocab.properties(cls),
    )


P0 = Pose(0.0, 0.0, 0, 30)
P1 = Pose(0.5, 0.0, 90, 0)


def kitchen() -> MentalState:
    ms = MentalState()
    ms.update(
        Observation(
            pose=P0,
            held_object=None,
            objects=(
                view("Apple|1", "Apple", "CounterTop|1"),
                view("CounterTop|1", "CounterTop"),
                view("Fridge|1", "Fridge", is_open=False),
                view("Statue|1", "Statue", "CounterTop|1"),
            ),
            navigable=((0.0, 0.25), (0.5, 0.0), (0.25, 0.0)),
        )
    )
    return ms


def test_objects_get_stable_names_and_poses() -> None:
    ms = kitchen()
    assert ms.objects["Apple|1"].name == "apple_1" and ms.objects["Apple|1"].parent == "CounterTop|1"
    assert not ms.objects["Fridge|1"].inspected and ms.objects["CounterTop|1"].inspected
    ms.update(
        Observation(pose=P1, held_object=None, objects=(view("Apple|2", "Apple", "CounterTop|1", dist=0.5),))
    )
    assert ms.objects["Apple|2"].name == "apple_2"


def test_an_object_missing_from_where_it_was_seen_loses_its_pose() -> None:
    ms = kitchen()
    ms.update(Observation(pose=P0, held_object=None, objects=(view("CounterTop|1", "CounterTop"),)))
    assert ms.objects["Apple|1"].pose is None and ms.objects["CounterTop|1"].pose is not None


def test_held_object_and_belief_of_goal() -> None:
    ms = kitchen()
    g = alfred_goal("pick_and_place_simple", TaskParams("Apple", "CounterTop"))
    assert ms.believes(g)
    ms.update(Observation(pose=P0, held_object="Apple|1", objects=(view("CounterTop|1", "CounterTop"),)))
    assert ms.held == "Apple|1" and not ms.believes(g)


def test_problem_keeps_only_what_the_goal_needs() -> None:
    ms = kitchen()
    g = alfred_goal("pick_cool_then_place_in_recep", TaskParams("Apple", "CounterTop"))
    bp = build_problem(ms, g, "p")
    names = set(bp.spec.objects)
    assert {"apple_1", "countertop_1", "fridge_1", "AppleType", "CounterTopType"} <= names
    assert "statue_1" not in names  # irrelevant to the goal
    init = bp.spec.init
    assert ("inReceptacle", "apple_1", "countertop_1") in init
    assert ("cooler", "fridge_1") in init and ("openable", "fridge_1") in init
    assert ("canContain", "fridge_1", "apple_1") in init and ("coolable", "apple_1") in init
    assert sum(1 for a in init if a[0] == "atLocation") == 1
    assert bp.spec.goal == g.to_pddl()


def test_explore_problem_marks_anchors_unvisited() -> None:
    ms = kitchen()
    g = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Potato", "CounterTop"))
    spec = ExploreSpec(anchors=("c_2_0", "fridge_1"), actions={"move": "?to", "openObject": "?r"})
    bp = build_problem(
        ms, g, "e", anchors_cells=[(2, 0)], anchor_receptacles=[ms.objects["Fridge|1"]], explore=spec
    )
    assert bp.spec.objects["c_2_0"] == "location" and bp.cells["c_2_0"] == (2, 0)
    assert ("unvisited", "c_2_0") in bp.spec.init and ("unvisited", "fridge_1") in bp.spec.init


def test_a_thing_sighted_beyond_reach_is_an_anchor_until_seen_within_it() -> None:
    from egoagent.agent.config import AgentConfig
    from egoagent.domains.alfred.anchors import CELL, RECEPTACLE, rank_anchors

    ms = MentalState()
    free = tuple((0.25 * i, 0.0) for i in range(12))
    ms.update(
        Observation(
            pose=P0,
            held_object=None,
            objects=(),
            navigable=free,
            sighted=(("Fridge_1", "Fridge", 2.5, 0.5, 0.9),),
        )
    )
    goal = alfred_goal("pick_cool_then_place_in_recep", TaskParams("Apple", "CounterTop"))
    anchors = rank_anchors(ms, goal, frozenset(), AgentConfig(frontier_spacing_m=5.0), (CELL, RECEPTACLE))
    cells = [a.ref for a in anchors]
    assert cells and all(abs(c[0] * 0.25 - 2.5) ** 2 + 0.25 <= 1.0 for c in cells)  # within 1 m of the fridge
    ms.update(Observation(pose=P0, held_object=None, objects=(view("Fridge_1", "Fridge"),), navigable=free))
    assert "Fridge_1" not in ms.sighted


def test_a_cabinet_sighted_high_up_is_a_place_a_universal_goal_looks_and_the_agent_looks_up_near_it() -> None:
    from egoagent.agent.config import AgentConfig
    from egoagent.domains.alfred.anchors import CELL, RECEPTACLE, hiding_anchors
    from egoagent.domains.alfred.skills import UP_HORIZON, ScanPolicy, look_around
    from egoagent.formulas import read_goal

    ms = MentalState()
    free = tuple((0.25 * i, 0.0) for i in range(12))
    high = (("Cabinet_1", "Cabinet", 2.5, 0.5, 2.3),)  # a wall cabinet across the room, seen only from afar
    ms.update(Observation(pose=P0, held_object=None, objects=(), navigable=free, sighted=high))
    goal = read_goal(
        "(forall (?o - obj) (imply (objectType ?o BowlType) (exists (?r - receptacle) "
        "(and (receptacleType ?r FridgeType) (inReceptacle ?o ?r)))))"
    )
    cfg = AgentConfig(frontier_spacing_m=50.0)  # no frontier: only the sighting can hide a bowl
    cells = [a.ref for a in hiding_anchors(ms, goal, frozenset(), cfg, (CELL, RECEPTACLE))]
    assert cells and all(
        abs(c[0] * 0.25 - 2.5) ** 2 + 0.25 <= 1.0 for c in cells
    )  # within 1 m of the cabinet
    # a cabinet cannot hide a lamp: a goal over lamps does not send the agent to it
    lamps = read_goal("(forall (?o - obj) (imply (objectType ?o DeskLampType) (not (isToggled ?o))))")
    assert not [a for a in hiding_anchors(ms, lamps, frozenset(), cfg, (CELL, RECEPTACLE)) if a.ref in cells]
    # standing near it, the look-around looks up too (from close by, a wall cabinet is above the view at 0)
    scan = ScanPolicy(find_target=True)
    ms.update(
        Observation(pose=Pose(2.0, 0.0, 0, 30), held_object=None, objects=(), navigable=free, sighted=high)
    )
    ups = [a.name for a in look_around(ms, scan)].count("LookUp")
    ms.update(Observation(pose=P0, held_object=None, objects=(), navigable=free, sighted=high))
    far = [a.name for a in look_around(ms, scan)].count("LookUp")
    assert ups > far and UP_HORIZON < 0


def test_a_lost_object_a_universal_goal_ranges_over_stays_in_the_problem() -> None:
    """A known apple not found again where it was seen (its whereabouts lost) and not yet heated: the goal "heat
    every apple" over the problem is what the agent believes (false, so the planner finds no plan and the agent
    explores), not vacuously true for want of the apple (a plan of no steps, made again and again). The planner
    is run: Fast Downward says unsolvable; an existential goal keeps leaving the lost apple out."""
    from egoagent.config import load_config
    from egoagent.domains.alfred.domain import PDDL_PATH
    from egoagent.formulas import read_goal
    from egoagent.planning.dispatch import plan

    ms = kitchen()
    ms.update(Observation(pose=P0, held_object=None, objects=(view("CounterTop|1", "CounterTop"),)))
    assert ms.objects["Apple|1"].pose is None  # lost
    every = read_goal("(forall (?o - obj) (imply (objectType ?o AppleType) (isHeated ?o)))")
    assert not ms.believes(every)
    bp = build_problem(ms, every, "p")
    assert bp.spec.objects.get("apple_1") == "obj"
    assert not any(a[0] == "objectAtLocation" and a[1] == "apple_1" for a in bp.spec.init)
    cfg = load_config()
    call = plan(bp.spec, cfg.planner, domain=PDDL_PATH, mode="solve")
    assert call.status == "unsolvable"
    # heated already (the agent did it out of sight): met over the lost apple, a plan of no steps is right
    ms.objects["Apple|1"].state = ObjectState(is_hot=True)
    assert ms.believes(every)
    call = plan(build_problem(ms, every, "q").spec, cfg.planner, domain=PDDL_PATH, mode="solve")
    assert call.status == "solved" and call.plan == []
    some = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Apple", "CounterTop"))
    assert "apple_1" not in build_problem(ms, some, "r").spec.objects


def test_no_apple_on_the_counter_is_planned_with_a_place_the_goal_does_not_name() -> None:
    """ "No apple on the counter": the goal names only the counter, yet each apple must go somewhere; the problem
    offers receptacles that take it (here the fridge), and the planner finds the plan."""
    from egoagent.config import load_config
    from egoagent.domains.alfred.domain import PDDL_PATH
    from egoagent.formulas import read_goal
    from egoagent.planning.dispatch import plan

    ms = kitchen()
    none_on = read_goal(
        "(forall (?o - obj) (imply (objectType ?o AppleType) (and (not (exists (?r - receptacle) (and"
        " (receptacleType ?r CounterTopType) (inReceptacle ?o ?r)))) (not (holds ?o)))))"
    )
    bp = build_problem(ms, none_on, "p")
    assert "fridge_1" in bp.spec.objects and "statue_1" not in bp.spec.objects
    call = plan(bp.spec, load_config().planner, domain=PDDL_PATH, mode="solve")
    assert call.status == "solved" and any("fridge_1" in step for step in call.plan)


def test_a_thing_on_a_receptacle_with_no_known_pose_is_on_it_in_the_problem() -> None:
    """The apple was seen on the counter, and the agent knows where to stand to reach the apple but not the counter
    (seen only from too far, say). The goal "no apple on the counter" is not met in the mental state, and it must
    not read as met in the problem either (a plan of no steps, made again and again): the apple is in the counter
    there too, and the planner finds the plan that takes it off."""
    from egoagent.config import load_config
    from egoagent.domains.alfred.domain import PDDL_PATH
    from egoagent.formulas import read_goal
    from egoagent.planning.dispatch import plan

    ms = kitchen()
    ms.objects["CounterTop|1"].pose = None
    none_on = read_goal(
        "(forall (?o - obj) (imply (objectType ?o AppleType) (and (not (exists (?r - receptacle) (and"
        " (receptacleType ?r CounterTopType) (inReceptacle ?o ?r)))) (not (holds ?o)))))"
    )
    assert not ms.believes(none_on)
    bp = build_problem(ms, none_on, "p")
    assert ("inReceptacle", "apple_1", "countertop_1") in bp.spec.init
    call = plan(bp.spec, load_config().planner, domain=PDDL_PATH, mode="solve")
    assert call.status == "solved" and call.plan and any("fridge_1" in step for step in call.plan)


def test_of_a_chest_of_drawers_the_lowest_unopened_drawer_is_offered_first() -> None:
    """Three drawers one above the other, seen through frames (depth placed them), and a drawer of another chest
    beside: "every card in the armchair" may hide a card in any. A drawer left open hides from a standing camera
    what is below it, so of the stack only the lowest is offered; once it is seen open, the next one up."""
    from dataclasses import replace

    from egoagent.agent.config import AgentConfig
    from egoagent.domains.alfred.anchors import CELL, RECEPTACLE, hiding_anchors
    from egoagent.formulas import read_goal

    def drawer(oid: str, x: float, y: float, **state: bool) -> ObjectView:
        return replace(view(oid, "Drawer", dist=0.8, **state), position=(x, y, 0.8))

    stack = [drawer("Drawer_1", 0.0, 0.39), drawer("Drawer_2", 0.02, 0.07), drawer("Drawer_3", 0.0, 0.23)]
    other = drawer("Drawer_4", 0.6, 0.39)
    free = tuple((0.25 * i, 0.0) for i in range(4))
    ms = MentalState()
    ms.update(Observation(pose=P0, held_object=None, objects=(*stack, other), navigable=free))
    cards = read_goal(
        "(forall (?o - obj) (imply (objectType ?o CreditCardType) (exists (?r - receptacle) "
        "(and (receptacleType ?r ArmChairType) (inReceptacle ?o ?r)))))"
    )
    cfg = AgentConfig(frontier_spacing_m=50.0)

    def offered() -> set[str]:
        return {a.ref.object_id for a in hiding_anchors(ms, cards, frozenset(), cfg, (CELL, RECEPTACLE))}

    assert offered() == {"Drawer_2", "Drawer_4"}
    opened = replace(stack[1], state=ObjectState(is_open=True))
    ms.update(
        Observation(pose=P0, held_object=None, objects=(stack[0], opened, stack[2], other), navigable=free)
    )
    assert offered() == {"Drawer_3", "Drawer_4"}
    # the simulator's own perception places nothing: every drawer is offered, as before
    ms = MentalState()
    blind = tuple(replace(v, position=None) for v in stack)
    ms.update(Observation(pose=P0, held_object=None, objects=blind, navigable=free))
    assert offered() == {"Drawer_1", "Drawer_2", "Drawer_3"}
