"""A thing believed visible but not found again in the current frame (put down, then missed by perception) has no
mask to act on it by: the skill looks for it first (and fails over to replanning) instead of sending an empty mask,
which the simulator refuses (the agent is told bad_interact_mask), a failed action that counts."""

from __future__ import annotations

import dataclasses

import pytest

from egoagent.agent.domain import SkillError
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.skills import _find
from egoagent.perception.api import Percept
from egoagent.perception.gt_frames import GtFramesPerception
from egoagent.perception.perceived_env import PerceivedEnv
from egoagent.sim.api import Action, Observation
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import kitchen_task


class MissingApples(GtFramesPerception):
    """gt-frames perception that misses every apple once ``missing`` is set."""

    missing = False

    def perceive(self, obs: Observation) -> Percept:
        p = super().perceive(obs)
        if self.missing:
            p = dataclasses.replace(p, detections=[d for d in p.detections if d.cls != "Apple"])
        return p


def test_a_thing_put_down_and_not_found_again_is_looked_for_not_sent_an_empty_mask() -> None:
    perception = MissingApples()
    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim, perception)
    ms = MentalState()
    ms.update(env.reset(kitchen_task()))
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert info.success
    ms.update(obs)
    perception.missing = True
    obs, _, info = env.step(Action("PutObject", "CounterTop_1"))
    assert info.success
    ms.update(obs)
    # believed where it was put (its container is known), but not in the frame
    assert "Apple_1" in ms.visible_now and "Apple_1" not in ms.in_frame
    assert ms.objects["Apple_1"].parent == "CounterTop_1"
    steps = _find("Apple_1", ms)
    first = next(steps)
    assert first.name in ("LookUp", "LookDown") and first.object_id is None
    # never found at any horizon: the skill fails (the loop replans) and the thing is not planned with from here
    with pytest.raises(SkillError, match="not in view"):
        list(steps)
    assert ms.objects["Apple_1"].pose is None
    # what the look-around avoids: the pick-up sent as it was, with no mask, is a failure that counts
    failures = sim.failures
    _, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert not info.success and info.error == "bad_interact_mask" and sim.failures == failures + 1


def test_a_thing_in_the_frame_is_acted_on_at_once() -> None:
    env = PerceivedEnv(HouseholdEnv(render=True))
    ms = MentalState()
    ms.update(env.reset(kitchen_task()))
    assert "Apple_1" in ms.in_frame
    assert list(_find("Apple_1", ms)) == []
