"""A refusal whose kind says the thing under a track's mask cannot do what was asked (not_pickupable) refutes
the track: it is not offered again (the learned mode's blobs of a wrong class made the same plan three times)."""

from __future__ import annotations

from egoagent.perception.perceived_env import PerceivedEnv
from egoagent.sim.api import Action
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.refusals import Refusal
from tests.sim.conftest import kitchen_task


def test_a_track_refused_as_not_pickupable_is_not_offered_again() -> None:
    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    obs = env.reset(kitchen_task())
    assert obs.visible("CounterTop_1") is not None and obs.visible("Apple_1") is not None
    failures = sim.failures
    obs, _, info = env.step(Action("PickupObject", "CounterTop_1"))  # the counter's mask names the counter
    assert not info.success and info.error == "not_pickupable" and sim.failures == failures + 1
    assert obs.visible("CounterTop_1") is None and obs.visible("Apple_1") is not None
    for name in ("RotateLeft", "RotateRight", "LookDown"):  # seen again, it joins its track and stays hidden
        obs, _, _ = env.step(Action(name))
        assert obs.visible("CounterTop_1") is None
        assert all(v.object_type != "CounterTop" or v.object_id != "CounterTop_1" for v in obs.objects)
    assert "CounterTop_1" not in {s[0] for s in obs.sighted}
    # the other tracks are offered and acted on as before
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert info.success and obs.held_object == "Apple_1"


def test_a_new_track_of_the_class_at_a_refuted_place_is_refuted_and_a_refused_put_refutes() -> None:
    from egoagent.perception.tracking import Track

    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    env.reset(kitchen_task())
    env.step(Action("PickupObject", "CounterTop_1"))
    counter = env.tracker.tracks["CounterTop_1"]
    assert counter.position is not None
    # the same blob taken for a new thing later: it is refuted at its place; elsewhere a counter is not
    env.tracker.tracks["CounterTop_9"] = Track(
        "CounterTop_9", "CounterTop", counter.position, None, None, 0, 0
    )
    far = (counter.position[0] + 5.0, counter.position[1], counter.position[2])
    env.tracker.tracks["CounterTop_8"] = Track("CounterTop_8", "CounterTop", far, None, None, 0, 0)
    env.step(Action("RotateLeft"))
    assert "CounterTop_9" in env.refuted and "CounterTop_8" not in env.refuted
    # a put refused as cannot_place_there: the receptacle track is not what it seemed
    env.tracker.tracks["Plate_4"] = Track("Plate_4", "Plate", far, None, None, 0, 0)
    env._told(Action("PutObject", "Plate_4"), Refusal.CANNOT_PLACE_THERE)
    assert "Plate_4" in env.refuted


def test_already_open_and_already_closed_set_the_track_open_or_closed() -> None:
    from egoagent.perception.tracking import Track

    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    env.reset(kitchen_task())
    for tid, cls in (("Fridge_9", "Fridge"), ("Cabinet_3", "Cabinet")):
        env.tracker.tracks[tid] = Track(tid, cls, (1.0, 0.5, 1.0), (0.8, 0.0, 0.8), (1.2, 1.0, 1.2), 0, 0)
    # the agent is told the kind alone (no class to compare with the track's): the track is open
    env._told(Action("OpenObject", "Cabinet_3"), Refusal.ALREADY_OPEN)
    assert "Cabinet_3" not in env.refuted and env.tracker.tracks["Cabinet_3"].is_open is True
    env._told(Action("CloseObject", "Fridge_9"), Refusal.ALREADY_CLOSED)
    assert "Fridge_9" not in env.refuted and env.tracker.tracks["Fridge_9"].is_open is False
