"""The mask rule (ALFRED's va_interact on the instance frame): IoU ranking, the held object and far things dropped,
no minimum overlap, and a mask that names nothing fails as "Bad interact mask" and counts."""

from __future__ import annotations

import numpy as np

from egoagent.sim.api import VIEW_SIZE, Action
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import APPLE, COUNTER, kitchen_task


def started() -> HouseholdEnv:
    env = HouseholdEnv(render=True)
    env.reset(kitchen_task())
    return env


def test_iou_ranks_what_is_under_the_mask() -> None:
    env = started()
    fr = env.frames()
    apple, counter = fr.instance == fr.ids_of(APPLE), fr.instance == fr.ids_of(COUNTER)
    assert apple.sum() >= 10 and counter.sum() > apple.sum()
    assert env.mask_candidates(apple)[0] == (APPLE, 1.0)
    # the apple plus most of the counter: the counter overlaps more, by IoU
    both = apple | counter
    ranked = env.mask_candidates(both)
    assert ranked[0][0] == COUNTER and APPLE in dict(ranked)
    assert [iou for _, iou in ranked] == sorted((iou for _, iou in ranked), reverse=True)
    # no minimum overlap: one pixel of the apple names it
    ys, xs = np.nonzero(apple)
    one = np.zeros_like(apple)
    one[ys[0], xs[0]] = True
    assert env.object_at_mask(one) == APPLE


def test_the_held_object_is_dropped_and_an_empty_mask_fails_and_counts() -> None:
    env = started()
    fr = env.frames()
    obs, _, info = env.step(Action("PickupObject", mask=fr.instance == fr.ids_of(APPLE)))
    assert info.success and obs.held_object == APPLE
    held = env.frames().instance == env.frames().ids_of(APPLE)
    assert held.sum() >= 10  # drawn in front of the camera
    assert APPLE not in dict(
        env.mask_candidates(held | (env.frames().instance == env.frames().ids_of(COUNTER)))
    )
    steps, failures = env.steps, env.failures
    obs, _, info = env.step(Action("PutObject", mask=held))
    assert not info.success and info.error == "PutObject failed: Bad interact mask"
    assert env.steps == steps + 1 and env.failures == failures + 1 and obs.held_object == APPLE
    obs, _, info = env.step(Action("PutObject", mask=np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=bool)))
    assert not info.success and "Bad interact mask" in info.error and env.failures == failures + 2


def test_things_beyond_reach_and_structure_are_not_candidates() -> None:
    env = started()
    fr = env.frames()
    everything = np.ones((VIEW_SIZE, VIEW_SIZE), dtype=bool)
    names = dict(env.mask_candidates(everything))
    assert env.world is not None
    for tid in names:
        assert env.world.distance(tid) <= env.world.geo.visibility
    assert not {"Wall", "Floor", "Ceiling", "Furniture"} & set(names)
    far = [
        n
        for i, n in fr.names.items()
        if (fr.instance == i).any() and n in env.world.things and env.world.distance(n) > 1.5
    ]
    for n in far:
        assert env.object_at_mask(fr.instance == fr.ids_of(n)) != n
