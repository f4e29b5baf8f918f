"""``agent.perception_gt``: learned perception with some of its outputs taken from the rendered ground-truth frames
(the paper's w/ gt segmentation and w/ gt depth ablations), reaching the percept through the config."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.config import load_config
from egoagent.errors import UserError
from egoagent.perception.gt_frames import GtFramesPerception
from egoagent.perception.learned.perception import LearnedPerception
from egoagent.perception.modes import make_perception
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import kitchen_task


@pytest.fixture(scope="module")
def obs():
    return HouseholdEnv(render=True).reset(kitchen_task())


def _summary(percept) -> list[tuple[str, int]]:  # noqa: ANN001
    return sorted((d.cls, d.pixels) for d in percept.detections)


def test_all_outputs_from_the_frames_is_gt_frames_without_the_network(obs) -> None:  # noqa: ANN001
    p = LearnedPerception(gt=("segmentation", "depth"))
    assert p.model is None  # nothing to predict: the weights are not even read
    got, want = p.perceive(obs), GtFramesPerception().perceive(obs)
    assert _summary(got) == _summary(want) and got.detections
    assert got.free_cells == want.free_cells and got.blind_cells == want.blind_cells


def test_gt_segmentation_takes_the_instances_and_gt_depth_the_depth(obs) -> None:  # noqa: ANN001
    fr = obs.frames
    seg = LearnedPerception(gt=("segmentation",)).perceive(obs)
    # the rendered instances with the network's depth: the same things, each seen whole
    assert {d.cls for d in seg.detections} == {d.cls for d in GtFramesPerception().perceive(obs).detections}
    assert not np.array_equal(seg.depth, fr.depth)
    dep = LearnedPerception(gt=("depth",)).perceive(obs)
    assert np.array_equal(dep.depth, fr.depth)
    learned = LearnedPerception().perceive(obs)
    assert _summary(dep) != _summary(seg) and not np.array_equal(learned.depth, fr.depth)


def test_the_config_key_reaches_the_perception_and_bad_values_are_refused() -> None:
    from egoagent.domains.alfred.env import make_env

    cfg = load_config(None, ["agent.perception=learned", "agent.perception_gt=[depth]"])
    perception = make_env(cfg).sim.perception  # AlfredEnv around the PerceivedEnv
    assert isinstance(perception, LearnedPerception) and perception.gt == {"depth"}
    with pytest.raises(UserError, match="perception_gt"):
        load_config(None, ["agent.perception=learned", "agent.perception_gt=[masks]"])
    with pytest.raises(UserError, match="agent.perception=learned"):
        make_perception("gt-frames", ["depth"])
