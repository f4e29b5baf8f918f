"""How often the rendering-free visibility rule (the oracle's) agrees with the frames, with floors that can fail.

The rule sees with a 90-degree cone and boxes; the frames with ALFRED's 60-degree camera and ten pixels. The rule
sees nearly everything the frames do (recall) and more besides (its wider view), measured in `make bench-render`.
"""

from __future__ import annotations

import random

from egoagent.bench.render import poses_for
from egoagent.sim.camera_visibility import agreement, interactable_in_frames
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.render import Renderer
from egoagent.sim.tasks import sample_task

PLANS = (("FloorPlan1", "pick_and_place_simple"), ("FloorPlan201", "pick_and_place_simple"))
RECALL_FLOOR = 0.9
JACCARD_FLOOR = 0.35


def test_rule_and_frames_agree_above_a_floor() -> None:
    rng = random.Random(3)
    pairs = []
    env = HouseholdEnv()
    for scene, kind in PLANS:
        env.reset(sample_task(scene, kind, 0))
        w = env.world
        assert w is not None
        r = Renderer()
        for p in poses_for(env, 60, rng):
            w.pose = p
            pairs.append((set(w.visible()), set(interactable_in_frames(r.render(w), w))))
    ag = agreement(pairs)
    assert ag.both > 50
    assert ag.recall >= RECALL_FLOOR, ag
    assert ag.jaccard >= JACCARD_FLOOR, ag
