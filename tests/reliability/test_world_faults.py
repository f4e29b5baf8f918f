"""The fault injector (egoagent.sim.faults) on the real simulator: each mode, its seeding, its trace record, limits."""

from __future__ import annotations

import random

import pytest

from egoagent.config import load_config
from egoagent.errors import UserError
from egoagent.sim.api import NAV_ACTIONS, Action
from egoagent.sim.config import FAULT_MODES, FaultConfig
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.faults import BLOCKED_ERROR, FaultyEnv, drop_missed, miss_probability, wrap
from tests.sim.conftest import APPLE, CABINET, COUNTER, MUG, kitchen_task, snapshot, walk_to


def faulty(rate: float, modes: tuple[str, ...] = FAULT_MODES, seed: int = 0) -> FaultyEnv:
    env = FaultyEnv(HouseholdEnv(), FaultConfig(enabled=True, rate=rate, modes=list(modes), seed=seed))
    env.reset(kitchen_task())
    return env


def random_actions(n: int, seed: int) -> list[Action]:
    rng = random.Random(seed)
    return [Action(rng.choice(NAV_ACTIONS)) for _ in range(n)]


def test_disabled_is_the_plain_simulator_and_rate_zero_changes_nothing() -> None:
    plain = HouseholdEnv()
    assert wrap(plain, FaultConfig()) is plain
    plain.reset(kitchen_task())
    zero = faulty(0.0)
    for a in random_actions(150, 3):
        o1, _, i1 = plain.step(a)
        o2, _, i2 = zero.step(a)
        assert (o1, i1) == (o2, i2)
    assert zero.events == [] and set(zero.counts().values()) == {0}


def test_a_failed_interaction_changes_nothing_and_counts_toward_alfreds_limit() -> None:
    env = faulty(1.0, ("interaction_failed",))
    walk_to(env.env, COUNTER)  # the wrapped simulator directly: no faults on the way
    before = snapshot(env.env)
    obs, _, info = env.step(Action("PickupObject", APPLE))
    assert not obs.success and not info.success
    assert obs.last_action == "PickupObject" and obs.error == info.error
    assert obs.error.startswith(APPLE) and "not interactable" in obs.error
    assert snapshot(env.env) == before and obs.held_object is None
    assert (
        obs.failures == 1 and env.events[-1].step == obs.step and env.events[-1].mode == "interaction_failed"
    )
    for _ in range(9):
        obs, _, info = env.step(Action("PickupObject", APPLE))
    assert obs.done and info.done_reason == "max_failures"  # the simulator's own limit of 10 failed actions
    n = len(env.events)
    obs, _, info = env.step(Action("PickupObject", APPLE))
    assert len(env.events) == n and info.error == "the episode is over"  # nothing is injected after the end


def test_a_blocked_move_keeps_the_pose() -> None:
    env = faulty(1.0, ("move_blocked",))
    pose = env.env.world.pose
    obs, _, info = env.step(Action("MoveAhead"))
    assert not obs.success and obs.error == BLOCKED_ERROR and obs.pose == pose
    assert [e.mode for e in env.events] == ["move_blocked"]
    obs, _, _ = env.step(Action("RotateLeft"))  # rotations are not blocked
    assert obs.success


def test_a_seen_object_is_moved_out_of_view_through_the_world_state() -> None:
    env = faulty(1.0, ("object_moved",))
    obs = env.reset(kitchen_task())
    w = env.env.world
    start = {v.object_id: v.parent_id for v in obs.objects}
    assert start.get(APPLE) == COUNTER  # the agent has seen the apple on the counter
    env.step(Action("RotateLeft"))  # a rotation lets the world change; at rate 1 it does
    [event] = env.events
    assert event.mode == "object_moved" and event.target in start and event.step == 1
    w.check()  # still one place per object
    tid = event.target
    assert w.things[tid].parent != start[tid] and w.things[tid].parent in event.detail
    obs, _, _ = env.env.step(
        Action("RotateRight")
    )  # back to the first view (the plain simulator: no new fault)
    now = obs.visible(tid)
    assert now is None or now.parent_id != start[tid]  # the belief of where it is went stale


def test_a_closed_receptacle_seen_open_changes_its_contents() -> None:
    env = faulty(1.0, ("contents_changed",), seed=4)
    walk_to(env.env, CABINET)
    env.step(Action("OpenObject", CABINET))
    obs, _, _ = env.step(Action("CloseObject", CABINET))
    inside = set(env.env.world.children.get(CABINET, ()))
    assert MUG in inside
    for _ in range(8):
        env.step(Action("RotateRight"))
    events = [e for e in env.events if e.mode == "contents_changed"]
    assert events and all(e.target == CABINET for e in events)
    env.env.world.check()
    assert set(env.env.world.children.get(CABINET, ())) != inside


def test_missed_detections_grow_with_distance_and_spare_the_held_object() -> None:
    assert miss_probability(0.0, 0.2, 1.5) == 0.0
    assert miss_probability(1.5, 0.2, 1.5) == pytest.approx(0.2)
    assert miss_probability(0.75, 0.2, 1.5) == pytest.approx(0.1)
    assert miss_probability(9.0, 0.5, 1.5) == 1.0

    class Det:
        def __init__(self, d: float) -> None:
            self.distance = d

    rng = random.Random(1)
    near = [Det(0.3) for _ in range(4000)]
    far = [Det(1.5) for _ in range(4000)]
    _, missed_near = drop_missed(near, 0.2, 1.5, rng)
    _, missed_far = drop_missed(far, 0.2, 1.5, rng)
    assert 0.02 < len(missed_near) / 4000 < 0.06 and 0.17 < len(missed_far) / 4000 < 0.23
    kept, missed = drop_missed(far, 1.0, 1.5, rng, keep=lambda d: d is far[0])
    assert kept == [far[0]] and len(missed) == 3999

    env = faulty(1.0, ("detection_missed",))
    walk_to(env.env, COUNTER)
    env.env.step(Action("PickupObject", APPLE))
    obs, _, _ = env.step(Action("RotateLeft"))
    assert obs.held_object == APPLE and obs.visible(APPLE) is not None
    assert env.counts()["detection_missed"] >= 1


def test_faults_replay_from_the_seed_and_a_higher_rate_keeps_the_lower_rates_action_faults() -> None:
    def run(rate: float, seed: int) -> list[tuple[int, str]]:
        env = faulty(rate, ("interaction_failed", "move_blocked"), seed=seed)
        for a in random_actions(300, 5):
            env.step(a)
        return [(e.step, e.mode) for e in env.events]

    assert run(0.1, 0) == run(0.1, 0)
    assert run(0.1, 0) != run(0.1, 1)
    low, high = run(0.05, 0), run(0.2, 0)
    assert len(high) > len(low) > 0
    assert {s for s, _ in low} <= {s for s, _ in high}


def test_trace_section_and_ground_truth_only_through_unwrapped() -> None:
    env = faulty(0.3)
    for a in random_actions(80, 2):
        env.step(a)
    doc = env.trace_section()
    assert doc["rate"] == 0.3 and set(doc["counts"]) == set(FAULT_MODES)
    assert sum(doc["counts"].values()) >= len(doc["events"]) > 0
    assert all({"step", "mode"} <= set(e) for e in doc["events"])
    # the simulator's ground-truth queries are not the wrapper's: they are reached through ``unwrapped`` only
    assert env.unwrapped is env.env and isinstance(env.unwrapped, HouseholdEnv)
    assert not hasattr(env, "goal_progress") and not hasattr(env, "hidden_classes")
    assert env.unwrapped.goal_progress() == env.env.goal_progress() and isinstance(
        env.unwrapped.hidden_classes(), set
    )
    assert env.world is env.env.world  # declared: the world its faults change


def test_a_bad_fault_config_is_a_one_line_error() -> None:
    with pytest.raises(UserError, match="unknown fault mode 'gremlins'"):
        load_config(None, ["sim.faults.modes=[gremlins]"])
    with pytest.raises(UserError, match="sim.faults.rate"):
        load_config(None, ["sim.faults.rate=1.5"])


def test_a_receptacle_left_open_out_of_view_is_shut_and_its_contents_change() -> None:
    env = faulty(1.0, ("contents_changed",), seed=2)
    walk_to(env.env, CABINET)
    env.step(Action("OpenObject", CABINET))  # seen open through the wrapper; no fault of this mode on an open
    for _ in range(4):
        env.step(Action("RotateRight"))
    shut = [e for e in env.events if e.detail.startswith("closed")]
    assert shut and shut[0].target == CABINET
    env.env.world.check()
    assert not env.env.world.things[CABINET].is_open  # the belief "it is open" went stale


def test_a_perception_with_its_own_detections_applies_the_rule_through_the_injector() -> None:
    env = FaultyEnv(
        HouseholdEnv(), FaultConfig(enabled=True, rate=1.0, modes=["detection_missed"]), drop_views=False
    )
    obs = env.reset(kitchen_task())
    assert obs.objects and env.events == []  # the observation's views are left to the perception

    class Det:
        def __init__(self, cls: str, d: float) -> None:
            self.cls, self.distance = cls, d

    kept = env.miss_detections(
        [Det("Apple", 0.0), Det("Mug", 1.5), Det("Knife", 1.5)], 7, keep=lambda d: d.cls == "Knife"
    )
    assert [d.cls for d in kept] == ["Apple", "Knife"]  # distance 0 is never missed; the kept one is exempt
    [event] = env.events
    assert (event.step, event.mode, event.target) == (7, "detection_missed", "Mug@1.50m")
    assert env.counts()["detection_missed"] == 1
