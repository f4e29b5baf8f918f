"""The mask rule (ALFRED's va_interact on the instance frame): IoU ranking with only the held object and structure
dropped, no minimum overlap, a mask that names nothing fails as "Bad interact mask" and counts, and the thing the
mask names is refused afterwards when it is beyond reach (out_of_reach) or not visible, never replaced by another."""

from __future__ import annotations

import numpy as np

from egoagent.sim.api import VIEW_SIZE, Action
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.refusals import Refusal, kind_of
from egoagent.sim.render import FIRST_THING, Frames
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


def test_structure_is_never_a_candidate_and_far_things_are() -> None:
    env = started()
    everything = np.ones((VIEW_SIZE, VIEW_SIZE), dtype=bool)
    names = dict(env.mask_candidates(everything))
    assert not {"Wall", "Floor", "Ceiling", "Furniture"} & set(names)
    fr = env.frames()
    drawn = {n for i, n in fr.names.items() if i >= FIRST_THING and (fr.instance == i).any()}
    assert (
        set(names) == drawn
    )  # every thing drawn is ranked, however far (ALFRED drops none for its distance)


def _hand_made(env: HouseholdEnv, regions: dict[str, np.ndarray]) -> None:
    """Replace the current view's frames by a hand-made instance frame: each thing drawn over its region."""
    real = env.frames()
    inst = np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=np.int32)  # 0: structure
    names = {i: n for i, n in real.names.items() if i < FIRST_THING}
    classes = {i: c for i, c in real.classes.items() if i < FIRST_THING}
    assert env.world is not None
    for k, (tid, region) in enumerate(regions.items()):
        inst[region] = FIRST_THING + k
        names[FIRST_THING + k] = tid
        classes[FIRST_THING + k] = env.world.things[tid].cls
    fake = Frames(real.pose, real.rgb, real.depth, inst, names, classes)
    w = env.world
    env._frames = ((w.version, w.pose, w.held), fake)


def test_the_top_iou_thing_beyond_reach_is_refused_as_out_of_reach_not_replaced_by_a_nearer_one() -> None:
    env = started()
    assert env.world is not None
    env.frames()  # the renderer's model: where each thing is drawn
    far = max(env.world.things, key=env.drawn_distance)
    assert env.drawn_distance(far) > env.world.geo.visibility and env.drawn_distance(APPLE) <= 1.5
    big = np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=bool)
    big[0:150, :] = True  # the far thing fills the top half
    small = np.zeros_like(big)
    small[200:230, 100:130] = True  # the apple, within reach, a small patch
    _hand_made(env, {far: big, APPLE: small})
    mask = big | small
    ranked = env.mask_candidates(mask)
    assert [n for n, _ in ranked] == [far, APPLE]  # both ranked; the far one overlaps more
    failures = env.failures
    obs, _, info = env.step(Action("PickupObject", mask=mask))
    assert not info.success and kind_of(info.error) is Refusal.OUT_OF_REACH
    assert env.failures == failures + 1 and env.world.held is None and obs.held_object is None
    # the apple's own patch names the apple, within reach: taken
    _hand_made(env, {far: big, APPLE: small})
    obs, _, info = env.step(Action("PickupObject", mask=small))
    assert info.success and env.world.held == APPLE


def test_a_thing_with_too_few_pixels_drawn_is_refused_as_not_visible() -> None:
    env = started()
    tiny = np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=bool)
    tiny[100:102, 100:103] = True  # 6 pixels: under ALFRED's 10
    _hand_made(env, {APPLE: tiny})
    _, _, info = env.step(Action("PickupObject", mask=tiny))
    assert not info.success and kind_of(info.error) is Refusal.NOT_VISIBLE
