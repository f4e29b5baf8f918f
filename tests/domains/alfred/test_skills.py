"""The skill layer: each abstract plan step becomes the right primitive actions."""

from __future__ import annotations

import pytest

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import BuiltProblem, build_problem
from egoagent.domains.alfred.skills import ScanPolicy, SkillError, expand
from egoagent.domains.alfred.spatial_graph import PoseKey
from egoagent.sim import vocab
from egoagent.sim.api import ObjectState, ObjectView, Observation, Pose

P0 = Pose(0.0, 0.0, 0, 30)


def view(oid: str, cls: str, parent: str | None = None, **state: bool) -> ObjectView:
    return ObjectView(
        oid,
        cls,
        1.0,
        (0, 0, 10, 10),
        ObjectState(**state),
        parent,
        cls in vocab.STATIC_RECEPTACLES,
        vocab.properties(cls),
    )


def kitchen(*views: ObjectView, held: str | None = None) -> tuple[MentalState, BuiltProblem]:
    ms = MentalState()
    ms.update(Observation(pose=P0, held_object=held, objects=views, navigable=((0.0, 0.25), (0.0, 0.5))))
    goal = alfred_goal("pick_heat_then_place_in_recep", TaskParams("Potato", "CounterTop"))
    return ms, build_problem(ms, goal, "t")


def names(ms: MentalState, step: tuple[str, ...], bp: BuiltProblem) -> list[str]:
    return [str(a) for a in expand(step, bp, ms, ScanPolicy())]


def test_heat_is_the_microwave_routine() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"), view("Microwave|1", "Microwave"), held="Potato|1")
    loc = next(iter(bp.poses))
    got = names(ms, ("heatObject", loc, "potato_1", "microwave_1"), bp)
    assert got == [
        "OpenObject(Microwave|1)",
        "PutObject(Microwave|1)",
        "CloseObject(Microwave|1)",
        "ToggleObjectOn(Microwave|1)",
        "ToggleObjectOff(Microwave|1)",
        "OpenObject(Microwave|1)",
        "PickupObject(Potato|1)",
    ]


def test_put_into_a_closed_fridge_opens_it_first_but_not_an_open_one() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"), view("Fridge|1", "Fridge"), held="Potato|1")
    bp.objects["fridge_1"] = ms.objects["Fridge|1"]
    loc = next(iter(bp.poses))
    assert names(ms, ("putObject", loc, "potato_1", "fridge_1"), bp) == [
        "OpenObject(Fridge|1)",
        "PutObject(Fridge|1)",
    ]
    ms2, bp2 = kitchen(view("Potato|1", "Potato"), view("Fridge|1", "Fridge", is_open=True), held="Potato|1")
    bp2.objects["fridge_1"] = ms2.objects["Fridge|1"]
    assert names(ms2, ("putObject", loc, "potato_1", "fridge_1"), bp2) == ["PutObject(Fridge|1)"]


def test_an_open_step_on_a_receptacle_seen_open_by_then_sends_no_open() -> None:
    """An exploration plan puts the potato in the fridge and then opens the fridge to look in: the put opened it, and
    an open of an open thing is a refusal that counts (ALFRED's failure limit). Believed closed, it is opened."""
    ms, bp = kitchen(view("Fridge|1", "Fridge"))
    bp.objects["fridge_1"] = ms.objects["Fridge|1"]
    loc = next(iter(bp.poses))
    assert names(ms, ("openObject", loc, "fridge_1"), bp) == ["OpenObject(Fridge|1)"]
    ms2, bp2 = kitchen(view("Fridge|1", "Fridge", is_open=True))
    bp2.objects["fridge_1"] = ms2.objects["Fridge|1"]
    assert "OpenObject(Fridge|1)" not in names(ms2, ("openObject", loc, "fridge_1"), bp2)


def test_clean_uses_the_faucet_of_that_basin() -> None:
    ms, bp = kitchen(
        view("Potato|1", "Potato"),
        view("SinkBasin|a", "SinkBasin"),
        view("Faucet|b", "Faucet", parent="SinkBasin|b"),
        view("Faucet|a", "Faucet", parent="SinkBasin|a"),
        held="Potato|1",
    )
    bp.objects["sinkbasin_1"] = ms.objects["SinkBasin|a"]
    loc = next(iter(bp.poses))
    got = names(ms, ("cleanObject", loc, "potato_1", "sinkbasin_1"), bp)
    assert got == [
        "PutObject(SinkBasin|a)",
        "ToggleObjectOn(Faucet|a)",
        "ToggleObjectOff(Faucet|a)",
        "PickupObject(Potato|1)",
    ]


def test_clean_never_runs_the_faucet_of_a_basin_across_the_room() -> None:
    """Seen through frames, a basin seen only in part may have no faucet as its own: a faucet of no basin near it
    is its own, but not the bathtub's across the bathroom (universal/77: the agent walked to the tub, ran its tap,
    and believed the soap bar left in the sink washed)."""
    ms, bp = kitchen(
        view("SoapBar|1", "SoapBar"),
        view("SinkBasin|a", "SinkBasin"),
        view("Faucet|tub", "Faucet", parent="BathtubBasin|t"),
        view("Faucet|far", "Faucet"),
        held="SoapBar|1",
    )
    ms.objects["SinkBasin|a"].seen_at = (0.0, 1.0)
    ms.objects["Faucet|tub"].seen_at = (-3.0, 1.0)
    ms.objects["Faucet|far"].seen_at = (0.0, 3.5)
    bp.objects["sinkbasin_1"] = ms.objects["SinkBasin|a"]
    loc = next(iter(bp.poses))
    with pytest.raises(SkillError, match="no faucet in view at the sink"):
        names(ms, ("cleanObject", loc, "soapbar_1", "sinkbasin_1"), bp)
    ms.objects["Faucet|far"].seen_at = (0.2, 1.3)  # at the basin's back edge: its own
    got = names(ms, ("cleanObject", loc, "soapbar_1", "sinkbasin_1"), bp)
    assert got[:2] == ["PutObject(SinkBasin|a)", "ToggleObjectOn(Faucet|far)"]


def test_move_walks_the_graph_and_a_frontier_cell_gets_a_look_around() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"))
    bp.poses["far"] = PoseKey(0, 2, 0, 30)
    assert names(ms, ("move", "here", "far"), bp) == ["MoveAhead", "MoveAhead"]
    bp.cells["c_0_2"] = (0, 2)
    got = names(ms, ("move", "here", "c_0_2"), bp)
    assert (
        got[:2] == ["MoveAhead", "MoveAhead"]
        and got.count("RotateRight") == 3
        and got.count("RotateLeft") == 3
    )


def test_steps_it_cannot_carry_out_are_skill_errors() -> None:
    ms, bp = kitchen(view("Potato|1", "Potato"))
    bp.poses["island"] = PoseKey(9, 9, 0, 0)
    for step, why in [
        (("move", "here", "nowhere"), "does not have"),
        (("pickupObject", "x", "ghost_1"), "does not have"),
        (("fly", "x"), "no skill"),
        (("move", "here", "island"), "no known path"),
    ]:
        with pytest.raises(SkillError, match=why):
            names(ms, step, bp)


def test_a_drawer_left_open_over_the_one_to_open_is_shut_first_through_frames() -> None:
    """Seen through frames, a drawer left open right above the one about to be opened (slid out over it, it hides
    what the lower one holds) is shut first, once something was seen in it; one open beside it, or closed, or open
    with nothing seen in it yet (its inside may not have been in view), is left alone, and so is everything with the
    simulator's views (no place of the agent's own, no doors)."""
    from dataclasses import replace

    at = {
        "Drawer|top": (1.56, 0.46, -0.99),
        "Drawer|low": (1.6, 0.17, -0.99),
        "Drawer|side": (1.6, 0.17, -0.5),
        "KeyChain|1": (1.5, 0.5, -0.99),
    }
    cases = [(True, False, True), (True, False, False), (False, False, True), (False, True, True)]
    for top_open, side_open, keychain_seen in cases:
        views = [
            view("Drawer|top", "Drawer", is_open=top_open),
            view("Drawer|low", "Drawer"),
            view("Drawer|side", "Drawer", is_open=side_open),
        ]
        if keychain_seen:  # something seen in the top drawer and the side one
            views.append(view("KeyChain|1", "KeyChain", parent="Drawer|top"))
            views.append(view("KeyChain|2", "KeyChain", parent="Drawer|side"))
        ms, bp = kitchen(*views)
        ms.update(
            Observation(
                pose=P0,
                held_object=None,
                objects=tuple(replace(v, position=at.get(v.object_id, at["KeyChain|1"])) for v in views),
                navigable=((0.0, 0.25), (0.0, 0.5)),
                frames=object(),  # seen through frames
            )
        )
        bp.objects["drawer_2"] = ms.objects["Drawer|low"]
        loc = next(iter(bp.poses))
        got = [str(a) for a in expand(("openObject", loc, "drawer_2"), bp, ms, ScanPolicy(find_target=True))]
        shut = ["CloseObject(Drawer|top)"] if top_open and keychain_seen else []
        assert got == [*shut, "OpenObject(Drawer|low)"]
        assert names(ms, ("openObject", loc, "drawer_2"), bp) == ["OpenObject(Drawer|low)"]
    ms, bp = kitchen(
        view("Drawer|top", "Drawer", is_open=True),
        view("Drawer|low", "Drawer"),
        view("KeyChain|1", "KeyChain", parent="Drawer|top"),
    )
    bp.objects["drawer_2"] = ms.objects["Drawer|low"]
    loc = next(iter(bp.poses))
    steps = [str(a) for a in expand(("openObject", loc, "drawer_2"), bp, ms, ScanPolicy(find_target=True))]
    assert steps == ["OpenObject(Drawer|low)"]  # the simulator's views: no centres, nothing shut
