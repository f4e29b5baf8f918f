"""What learned perception does not redo: a frame seen again (the same bytes at the same horizon) reuses its
prediction, and the cheaper array steps give the outputs of the ones they replaced."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.perception.learned.classes import INDEX
from egoagent.perception.learned.perception import LearnedPerception, instances_from_labels
from egoagent.sim.api import Action, Pose
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import kitchen_task


@pytest.fixture(scope="module")
def perception() -> LearnedPerception:
    return LearnedPerception()


def test_a_frame_seen_again_is_not_run_through_the_network_again(perception) -> None:  # noqa: ANN001
    env = HouseholdEnv(render=True)
    first = env.reset(kitchen_task())
    calls = []
    model = perception.model
    perception.model = lambda x: calls.append(1) or model(x)  # type: ignore[assignment]
    try:
        hits = perception.cache_hits
        a = perception.perceive(first)
        for name in ("RotateLeft", "RotateRight"):  # back at the first pose: the same frame
            again, _, _ = env.step(Action(name))
        assert np.array_equal(again.frames.rgb, first.frames.rgb)
        n = len(calls)
        b = perception.perceive(again)
        assert len(calls) == n and perception.cache_hits == hits + 1
        assert [(d.cls, d.pixels, d.position) for d in a.detections] == [
            (d.cls, d.pixels, d.position) for d in b.detections
        ]
        assert a.free_cells == b.free_cells and np.array_equal(a.depth, b.depth)
        # the same bytes at another horizon are another input (the elevation channel): predicted anew
        looked = perception.predict(first.frames.rgb, Pose(0.0, 0.0, 0, 45))
        assert len(calls) == n + 1 and looked is not perception.predict(first.frames.rgb, first.pose)
    finally:
        perception.model = model


def test_the_class_map_upsampled_and_its_components_as_before(perception) -> None:  # noqa: ANN001
    rng = np.random.default_rng(0)
    labels = np.full((150, 150), INDEX["Floor"], dtype=np.uint8)
    labels[10:40, 20:60] = INDEX["Apple"]
    labels[80:83, 80:83] = INDEX["Apple"]  # 9 pixels: under the component floor, and the class's only pixels
    labels[100:103, 5:8] = INDEX["Mug"]
    labels[50:90, 100:140] = rng.choice([INDEX["Bowl"], INDEX["Wall"]], size=(40, 40))
    inst, classes = instances_from_labels(labels)
    assert "Mug" not in classes.values() and list(classes.values()).count("Apple") == 1
    from egoagent.perception.learned.perception import Prediction

    pred = Prediction(labels, np.ones((150, 150), dtype=np.float32))
    big_labels, big_inst, big_classes, depth = perception.full_size(pred)
    assert np.array_equal(big_labels, np.repeat(np.repeat(labels, 2, 0), 2, 1))
    assert np.array_equal(big_inst, np.repeat(np.repeat(inst, 2, 0), 2, 1)) and big_classes == classes
    assert depth.shape == (300, 300)
