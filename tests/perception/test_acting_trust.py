"""How far perception's outputs are trusted to act on: the learned mode's predicted depth widens the reach margin
by its relative error, and a blob that never showed enough pixels is a sighting, not a thing to act on; with
ground-truth outputs neither applies. And what shows in the hand after a pick-up checks the held thing's class."""

from __future__ import annotations

import math

from egoagent.perception.learned.perception import ACT_PIXELS, DEPTH_ERROR, LearnedPerception
from egoagent.perception.perceived_env import PerceivedEnv
from egoagent.perception.tracking import Track
from egoagent.sim.api import Action
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.refusals import Refusal
from tests.sim.conftest import kitchen_task


class Trusting(LearnedPerception):
    """The learned mode's trust with the ground-truth frames' percept (no network needed to test the rules)."""

    def __init__(self) -> None:
        super().__init__(gt=("segmentation", "depth"))
        self.depth_error, self.act_pixels = DEPTH_ERROR, ACT_PIXELS


def test_learned_depth_widens_reach_and_small_blobs_are_sightings_not_things_to_act_on() -> None:
    env = PerceivedEnv(HouseholdEnv(render=True), Trusting())
    obs = env.reset(kitchen_task())
    pose = obs.pose

    def at(d: float) -> tuple[float, float, float]:  # d metres ahead of the start pose
        th = math.radians(pose.rotation)
        return (pose.x + d * math.sin(th), 0.9, pose.z + d * math.cos(th))

    near, far = (
        Track("Mug_9", "Mug", at(0.9), None, None, 0, 0),
        Track("Mug_8", "Mug", at(1.15), None, None, 0, 0),
    )
    assert env._within_reach(near, obs) and not env._within_reach(far, obs)  # 1.15 m x 1.2 > 1.25 m
    plain = PerceivedEnv(HouseholdEnv(render=True))  # gt-frames: depth is exact
    plain.reset(kitchen_task())
    assert plain._within_reach(far, obs)
    drawer = Track("Drawer_9", "Drawer", at(0.8), None, None, 0, 0, peak_pixels=ACT_PIXELS[0] - 1)
    mug = Track("Mug_7", "Mug", at(0.8), None, None, 0, 0, peak_pixels=ACT_PIXELS[1])
    assert not env._trusted(drawer) and env._trusted(mug) and plain._trusted(drawer)
    drawer.peak_pixels = ACT_PIXELS[0]
    assert env._trusted(drawer)
    # the rendered apple and counter are big enough: offered as before
    assert obs.visible("Apple_1") is not None and obs.visible("CounterTop_1") is not None


def test_ground_truth_outputs_are_trusted_fully() -> None:
    p = LearnedPerception(gt=("segmentation", "depth"))
    assert p.depth_error == 0.0 and p.act_pixels == (0, 0) and p.reads_hand
    assert DEPTH_ERROR > 0 and min(ACT_PIXELS) > 0


def test_a_held_thing_whose_hand_shows_another_class_is_refuted_and_relabelled() -> None:
    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    env.reset(kitchen_task())
    env.tracker.hand_any_class = True  # as with the class map's classes (ground-truth ones say another thing)
    # the class map took the apple for a potato: the pick-up goes through the blob's mask and lifts the apple
    env.tracker.tracks["Apple_1"].cls = "Potato"
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert info.success and sim.world is not None and sim.world.things[sim.world.held].cls == "Apple"
    held = obs.held_object
    assert held != "Apple_1" and "Apple_1" in env.refuted and env.relabelled == [("Apple_1", held)]
    assert env.tracker.tracks[held].cls == "Apple" and obs.visible(held) is not None
    for name in ("RotateLeft", "LookDown"):  # judged once: the held thing stays what the hand showed
        obs, _, _ = env.step(Action(name))
        assert obs.held_object == held


def test_a_right_pick_up_is_not_refuted() -> None:
    env = PerceivedEnv(HouseholdEnv(render=True))
    env.reset(kitchen_task())
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    for name in ("RotateLeft", "RotateRight"):
        obs, _, _ = env.step(Action(name))
    assert info.success and obs.held_object == "Apple_1" and not env.refuted and not env.relabelled


def test_a_refused_put_names_no_class_the_receptacle_track_is_refuted_and_the_held_track_kept() -> None:
    env = PerceivedEnv(HouseholdEnv(render=True))
    env.reads_hand = False  # as for the learned class map: the hand is not read
    env.reset(kitchen_task())
    env.tracker.tracks["Apple_1"].cls = "Cup"  # taken for a cup
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert info.success and obs.held_object == "Apple_1"
    env.relabelled.clear()
    # the agent is told the kind alone: nothing says what it holds, so the held track stays what it was
    env._told(Action("PutObject", "CounterTop_1"), Refusal.CANNOT_PLACE_THERE)
    assert env.tracker.held == "Apple_1" and not env.relabelled
    assert "CounterTop_1" in env.refuted and "Apple_1" not in env.refuted


def test_what_shows_in_the_hand_is_the_held_thing_whatever_its_class() -> None:
    import numpy as np

    from egoagent.perception.api import Detection, Percept
    from egoagent.perception.tracking import HAND_BOX, Tracker
    from egoagent.sim.api import Pose

    tr = Tracker(hand_any_class=True)  # classes from a class map
    tr.tracks["Laptop_1"] = Track("Laptop_1", "Laptop", None, None, None, 0, 0)
    tr.set_held("Laptop_1")

    def det(cls: str, box: tuple[int, int, int, int], distance: float) -> Detection:
        m = np.zeros((300, 300), dtype=bool)
        m[box[1] : box[3], box[0] : box[2]] = True
        p = (0.0, 1.2, distance)
        return Detection(cls, m, 1.0, p, p, p, distance=distance, pixels=int(m.sum()))

    x0, y0, x1, y1 = HAND_BOX
    in_hand = det("Shelf", (x0 + 10, y0 + 10, x1 - 10, y1), 0.3)  # the held laptop read as a shelf
    below = det("Shelf", (0, 150, 300, 300), 0.6)  # mostly outside the hand box: a shelf below
    given = tr.update(Percept(Pose(0.0, 0.0, 0, 30), [in_hand, below]))
    assert [t.track_id for _, t in given] == ["Laptop_1", "Shelf_1"] and set(tr.tracks) == {
        "Laptop_1",
        "Shelf_1",
    }
    # with ground-truth classes, a thing of another class in the hand box is another thing (a second soap bar in
    # the basin below the held one)
    gt = Tracker()
    gt.tracks["Laptop_1"] = Track("Laptop_1", "Laptop", None, None, None, 0, 0)
    gt.set_held("Laptop_1")
    given = gt.update(Percept(Pose(0.0, 0.0, 0, 30), [in_hand]))
    assert [t.track_id for _, t in given] == ["Shelf_1"]
    assert not LearnedPerception(gt=("segmentation", "depth")).learned_classes
