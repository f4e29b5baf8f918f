"""Every action of HouseholdEnv with its state change and its failure cases."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.errors import UserError
from egoagent.sim.api import VIEW_SIZE, Action, Environment
from egoagent.sim.config import SimConfig
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import (
    APPLE,
    CABINET,
    COUNTER,
    FRIDGE,
    KNIFE,
    MICROWAVE,
    MUG,
    PLATE,
    SINK,
    kitchen_task,
    snapshot,
    walk_to,
)


def act(env: HouseholdEnv, name: str, target: str | None = None):  # noqa: ANN201
    return env.step(Action(name, target))


def test_protocol_and_observation(env: HouseholdEnv) -> None:
    assert isinstance(env, Environment)
    obs = env.reset(kitchen_task())
    ids = {o.object_id for o in obs.objects}
    assert {APPLE, COUNTER, KNIFE} <= ids and MUG not in ids  # the mug is in a closed cabinet
    for o in obs.objects:
        x0, y0, x1, y1 = o.bbox
        assert 0 <= x0 < x1 <= VIEW_SIZE and 0 <= y0 < y1 <= VIEW_SIZE
        assert o.distance <= 1.5
    apple = obs.visible(APPLE)
    assert apple is not None and apple.parent_id == COUNTER and "pickupable" in apple.properties
    assert obs.navigable == ()  # facing the counter top
    obs, _, _ = env.step(Action("RotateRight"))
    assert (0.5, -1.75) in obs.navigable
    assert all((round(x * 4), round(z * 4)) in env.world.geo.cells for x, z in obs.navigable)


def test_navigation(env: HouseholdEnv) -> None:
    obs, cost, info = act(env, "MoveAhead")  # facing the counter: blocked
    assert not info.success and "blocked" in info.error and obs.failures == 1 and cost == 1.0
    obs, _, info = act(env, "RotateLeft")
    assert info.success and obs.pose.rotation == 90
    obs, _, _ = act(env, "RotateRight")
    obs, _, _ = act(env, "RotateRight")
    assert obs.pose.rotation == 270
    obs, _, info = act(env, "MoveAhead")
    assert info.success and (obs.pose.x, obs.pose.z) == (0.5, -1.75)
    for _ in range(2):
        obs, _, info = act(env, "LookDown")
    assert info.success and obs.pose.horizon == 60
    _, _, info = act(env, "LookDown")
    assert not info.success and "horizon" in info.error
    for _ in range(6):
        obs, _, info = act(env, "LookUp")
    assert obs.pose.horizon == -30
    _, _, info = act(env, "LookUp")
    assert not info.success


def test_pickup_and_put(env: HouseholdEnv) -> None:
    _, _, info = act(env, "PickupObject", COUNTER)
    assert not info.success and "not pickupable" in info.error
    obs, _, info = act(env, "PickupObject", APPLE)
    assert info.success and obs.held_object == APPLE
    before = snapshot(env)
    _, _, info = act(env, "PickupObject", KNIFE)
    assert not info.success and "holding" in info.error and snapshot(env) == before
    _, _, info = act(env, "PutObject", CABINET)
    assert not info.success  # closed, and cabinets do not take apples
    _, _, info = act(env, "PutObject", PLATE)  # a movable receptacle
    assert info.success and env.world.things[APPLE].parent == PLATE
    obs, _, info = act(env, "PickupObject", PLATE)  # carries the apple along
    assert info.success and obs.visible(APPLE) is not None
    _, _, info = act(env, "PutObject", COUNTER)
    assert info.success and env.truth("inReceptacle", (APPLE, COUNTER))
    _, _, info = act(env, "PutObject", COUNTER)
    assert not info.success and "not holding" in info.error


def test_open_close_and_enclosed_objects(env: HouseholdEnv) -> None:
    walk_to(env, CABINET)
    _, _, info = act(env, "PickupObject", MUG)
    assert not info.success and "not visible" in info.error
    _, _, info = act(env, "CloseObject", CABINET)
    assert not info.success and "already closed" in info.error
    obs, _, info = act(env, "OpenObject", CABINET)
    assert info.success and obs.visible(MUG) is not None and obs.visible(CABINET).state.is_open
    _, _, info = act(env, "OpenObject", CABINET)
    assert not info.success and "already open" in info.error
    _, _, info = act(env, "PickupObject", MUG)
    assert info.success
    _, _, info = act(env, "CloseObject", CABINET)
    assert info.success
    _, _, info = act(env, "PutObject", CABINET)
    assert not info.success and "closed" in info.error
    _, _, info = act(env, "OpenObject", KNIFE)
    assert not info.success and "not openable" in info.error


def test_heat_in_running_microwave(env: HouseholdEnv) -> None:
    act(env, "PickupObject", APPLE)
    walk_to(env, MICROWAVE)
    _, _, info = act(env, "PutObject", MICROWAVE)
    assert not info.success and "closed" in info.error
    act(env, "OpenObject", MICROWAVE)
    assert act(env, "PutObject", MICROWAVE)[2].success
    assert not env.world.things[APPLE].is_hot
    act(env, "CloseObject", MICROWAVE)
    assert act(env, "ToggleObjectOn", MICROWAVE)[2].success
    assert env.world.things[APPLE].is_hot
    _, _, info = act(env, "ToggleObjectOn", MICROWAVE)
    assert not info.success and "already on" in info.error
    assert act(env, "ToggleObjectOff", MICROWAVE)[2].success
    assert not act(env, "ToggleObjectOff", MICROWAVE)[2].success


def test_cool_in_fridge(env: HouseholdEnv) -> None:
    act(env, "PickupObject", APPLE)
    walk_to(env, FRIDGE)
    act(env, "OpenObject", FRIDGE)
    assert act(env, "PutObject", FRIDGE)[2].success
    assert env.world.things[APPLE].is_cool and not env.world.things[APPLE].is_hot


def test_clean_under_running_faucet(env: HouseholdEnv) -> None:
    walk_to(env, CABINET)
    act(env, "OpenObject", CABINET)
    act(env, "PickupObject", MUG)
    walk_to(env, SINK)
    assert act(env, "PutObject", SINK)[2].success
    mug = env.world.things[MUG]
    assert mug.is_dirty and not mug.is_clean
    faucet = env.world.faucets[SINK]
    obs, _, info = act(env, "ToggleObjectOn", faucet)
    assert info.success and mug.is_clean and not mug.is_dirty
    assert obs.visible(faucet) is not None and obs.visible(faucet).state.is_toggled
    _, _, info = act(env, "ToggleObjectOn", SINK)
    assert not info.success and "not toggleable" in info.error


def test_slice_needs_a_knife(env: HouseholdEnv) -> None:
    _, _, info = act(env, "SliceObject", APPLE)
    assert not info.success and "knife" in info.error
    act(env, "PickupObject", KNIFE)
    _, _, info = act(env, "SliceObject", PLATE)
    assert not info.success and "not sliceable" in info.error
    obs, _, info = act(env, "SliceObject", APPLE)
    assert info.success and obs.visible(APPLE).state.is_sliced
    _, _, info = act(env, "SliceObject", APPLE)
    assert not info.success and "already sliced" in info.error


def test_bad_targets_fail_without_crashing(env: HouseholdEnv) -> None:
    before = snapshot(env)
    _, _, info = act(env, "PickupObject", "Apple|+09.00|+00.00|+09.00")
    assert not info.success and "invalid" in info.error
    _, _, info = act(env, "PickupObject", MUG)  # not visible
    assert not info.success
    _, _, info = act(env, "OpenObject", FRIDGE)  # too far away
    assert not info.success and "within" in info.error
    _, _, info = act(env, "PickupObject")
    assert not info.success
    assert snapshot(env) == before and env.failures == 4
    with pytest.raises(UserError, match="MoveAhead"):
        act(env, "Teleport")


def test_mask_targets_the_most_overlapped_object(env: HouseholdEnv) -> None:
    obs = env.reset(kitchen_task())
    fr = env.frames()  # the rendered instance frame: the mask rule reads it
    obs, _, info = env.step(Action("PickupObject", mask=fr.instance == fr.ids_of(APPLE)))
    assert info.success and obs.held_object == APPLE
    obs, _, info = env.step(Action("PutObject", mask=np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=bool)))
    assert not info.success and "mask" in info.error


def test_episode_limits() -> None:
    env = HouseholdEnv(SimConfig(max_steps=1000, max_failures=3, visibility_distance=1.5))
    env.reset(kitchen_task())
    for _ in range(3):
        obs, _, info = act(env, "MoveAhead")
    assert obs.done and info.done_reason == "max_failures"
    obs, _, info = act(env, "RotateLeft")
    assert not info.success and obs.pose.rotation == 180
    env = HouseholdEnv(SimConfig(max_steps=2, max_failures=10, visibility_distance=1.5))
    env.reset(kitchen_task())
    act(env, "RotateLeft")
    _, _, info = act(env, "RotateLeft")
    assert info.done_reason == "max_steps"


def test_goal_progress_counts_conditions() -> None:
    goal = alfred_goal(
        "pick_heat_then_place_in_recep", TaskParams(object_target="Apple", parent_target="CounterTop")
    )
    env = HouseholdEnv()
    env.reset(kitchen_task(goal.to_pddl()))
    assert env.goal_progress() == (1, 2)  # the apple is already on a counter top, not hot
    look = alfred_goal("look_at_obj_in_light", TaskParams(object_target="Apple", toggle_target="DeskLamp"))
    env.reset(kitchen_task(look.to_pddl()))
    assert env.goal_progress() == (0, 3)  # FloorPlan1 has no desk lamp
    _, _, info = act(env, "PickupObject", APPLE)
    assert (info.goal_met, info.goal_total) == (0, 3)
