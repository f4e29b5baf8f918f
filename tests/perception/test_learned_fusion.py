"""What learned perception's tracking makes of the network's errors, rule by rule on synthetic detections: a view of
a tracked thing placed off by predicted depth's error joins its track (with ground-truth depth it is another
thing)."""

from __future__ import annotations

import numpy as np

from egoagent.perception.api import Detection, Percept
from egoagent.perception.tracking import Tracker
from egoagent.sim.api import Action, Pose

POSE = Pose(0.0, 0.0, 0, 30)


def det(
    cls: str, pos: tuple[float, float, float], half: float = 0.04, cols: slice = slice(100, 130)
) -> Detection:
    mask = np.zeros((300, 300), bool)
    mask[150:180, cols] = True
    lo = tuple(p - half for p in pos)
    hi = tuple(p + half for p in pos)
    return Detection(
        cls, mask, 1.0, pos, lo, hi, distance=float(np.hypot(pos[0], pos[2])), pixels=int(mask.sum())
    )  # type: ignore[arg-type]


def test_a_view_off_by_predicted_depths_error_joins_its_track_only_with_predicted_depth() -> None:
    # a mug seen at 1.4 m, then from the same pose placed 0.2 m farther by the next frame's depth: within 0.2 x 1.4
    first, again = det("Mug", (0.0, 0.9, 1.4)), det("Mug", (0.0, 0.9, 1.6))
    learned = Tracker(hand_any_class=True, depth_error=0.2)
    gt = Tracker()
    for tr in (learned, gt):
        tr.update(Percept(POSE, [first]))
        tr.update(Percept(Pose(0.0, 0.0, 90, 30), [again]))
    assert [t.track_id for t in learned.of_class("Mug")] == ["Mug_1"]
    assert [t.track_id for t in gt.of_class("Mug")] == ["Mug_1", "Mug_2"]  # true places: another mug


def test_two_things_of_a_class_seen_together_stay_two_with_predicted_depth() -> None:
    tr = Tracker(hand_any_class=True, depth_error=0.2)
    a, b = det("Mug", (0.0, 0.9, 1.4), cols=slice(50, 80)), det("Mug", (0.25, 0.9, 1.4), cols=slice(200, 230))
    tr.update(Percept(POSE, [a, b]))
    tr.update(Percept(Pose(0.0, 0.0, 90, 30), [a, b]))
    assert [t.track_id for t in tr.of_class("Mug")] == ["Mug_1", "Mug_2"]


def test_a_thing_read_as_another_class_in_one_frame_takes_the_class_of_most_frames() -> None:
    # one blob at one place: a watch in the first frame, a credit card in the next three (from other poses, so no
    # frame holds both); with class-map classes the credit card stands for it, the watch is fused into it
    at = (0.3, 0.5, 1.2)
    poses = [Pose(0.0, 0.0, r, 30) for r in (0, 90, 180, 270)]
    learned = Tracker(hand_any_class=True, depth_error=0.2)
    gt = Tracker()
    for tr in (learned, gt):
        tr.update(Percept(poses[0], [det("Watch", at)]))
        for p in poses[1:]:
            tr.update(Percept(p, [det("CreditCard", at)]))
    watch, card = learned.tracks["Watch_1"], learned.tracks["CreditCard_1"]
    assert watch.fused_into == "CreditCard_1" and card.fused_into is None
    # tied after two frames, the older track stood for it; the third frame turned it
    assert learned.fused == [(2, "CreditCard_1", "Watch_1"), (3, "Watch_1", "CreditCard_1")]
    # with ground-truth classes two classes at one place are two things
    assert all(t.fused_into is None for t in gt.tracks.values()) and not gt.fused
    # the evidence turns: the watch shown in more pixels over later frames stands for it again
    for p in poses:
        learned.update(Percept(p, [det("Watch", at, cols=slice(100, 160))]))
    assert card.fused_into == "Watch_1" and watch.fused_into is None


def test_two_classes_seen_in_one_frame_at_one_place_stay_two_things() -> None:
    tr = Tracker(hand_any_class=True, depth_error=0.2)
    apple, plate = (
        det("Apple", (0.3, 0.55, 1.2), cols=slice(100, 120)),
        det("Plate", (0.3, 0.5, 1.2), half=0.12),
    )
    tr.update(Percept(POSE, [apple, plate]))
    tr.update(Percept(Pose(0.0, 0.0, 90, 30), [plate]))
    tr.update(Percept(Pose(0.0, 0.0, 180, 30), [plate]))
    assert all(t.fused_into is None for t in tr.tracks.values())


def test_a_fused_track_is_not_offered_to_the_agent() -> None:
    from egoagent.perception.perceived_env import PerceivedEnv
    from egoagent.perception.tracking import Track
    from egoagent.sim.env import HouseholdEnv
    from tests.sim.conftest import kitchen_task

    env = PerceivedEnv(HouseholdEnv(render=True))
    obs = env.reset(kitchen_task())
    apple = obs.visible("Apple_1")
    assert apple is not None
    env.tracker.tracks["Apple_1"].fused_into = "Tomato_1"  # as if a tomato had been seen there more
    env.tracker.tracks["Tomato_1"] = Track("Tomato_1", "Tomato", None, None, None, 0, 0)
    env.tracker.hand_any_class = False  # gt classes here: keep the rule itself out of this check
    obs, _, _ = env.step(Action("RotateLeft"))
    obs, _, _ = env.step(Action("RotateRight"))
    assert obs.visible("Apple_1") is None


def test_a_thing_put_down_and_seen_beside_its_receptacles_box_by_predicted_depth_is_found_again() -> None:
    # a laptop put on a table (box x 1.0..2.0), seen again 0.6 m beside the box from 2 m away: with predicted
    # depth's error that is where it was put (the same laptop), with ground-truth depth another laptop
    table = det("DiningTable", (1.5, 0.7, 2.0), half=0.5, cols=slice(0, 300))
    seen = det("Laptop", (2.6, 0.8, 2.0), cols=slice(250, 290))
    out = []
    for tr in (Tracker(hand_any_class=True, depth_error=0.2), Tracker()):
        tr.update(Percept(POSE, [table, det("Laptop", (0.2, 0.8, 1.0), cols=slice(0, 30))]))
        tr.set_held("Laptop_1")
        tr.set_put("Laptop_1", "DiningTable_1")
        tr.update(Percept(Pose(0.0, 0.0, 90, 30), [seen]))
        out.append(sorted(t.track_id for t in tr.of_class("Laptop")))
    assert out == [["Laptop_1"], ["Laptop_1", "Laptop_2"]]


def test_a_copy_of_the_thing_picked_up_loses_its_place_only_with_predicted_depth() -> None:
    # two tracks of one laptop 0.3 m apart (seen from two distances); picking one up takes the copy's place too
    a = det("Laptop", (0.0, 0.8, 1.0), cols=slice(0, 40))
    b = det("Laptop", (0.3, 0.8, 1.0), cols=slice(200, 240))
    places = []
    for tr in (Tracker(hand_any_class=True, depth_error=0.2), Tracker()):
        tr.update(Percept(POSE, [a, b]))
        tr.set_held("Laptop_1")
        places.append(tr.tracks["Laptop_2"].position)
    assert places[0] is None and places[1] is not None  # with true places two laptops side by side stay two


def test_what_was_put_down_takes_its_view_at_its_container_before_a_copy_there() -> None:
    # a phantom laptop tracked on the table, then the agent puts its laptop there: the view there is the put one,
    # and the phantom, which would have taken it, loses its place (with ground-truth depth the phantom keeps it)
    table = det("DiningTable", (1.5, 0.7, 2.0), half=0.5, cols=slice(0, 300))
    phantom = det("Laptop", (1.6, 0.8, 2.0), cols=slice(150, 160))
    seen = det("Laptop", (1.7, 0.8, 2.0), cols=slice(150, 190))
    out = []
    for tr in (Tracker(hand_any_class=True, depth_error=0.2), Tracker()):
        tr.update(Percept(POSE, [table, phantom, det("Laptop", (-0.5, 0.8, 1.0), cols=slice(0, 30))]))
        tr.set_held("Laptop_2")
        tr.set_put("Laptop_2", "DiningTable_1")
        given = tr.update(Percept(Pose(0.0, 0.0, 90, 30), [seen]))
        out.append(([t.track_id for _, t in given], tr.tracks["Laptop_1"].position is None))
    assert out == [(["Laptop_2"], True), (["Laptop_1"], False)]
