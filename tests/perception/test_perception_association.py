"""Association of receptacles seen a part at a time, of an openable whose look the agent just changed, and of a
faucet to its basin: synthetic detections with known boxes, so each rule is checked on its own."""

from __future__ import annotations

import numpy as np

from egoagent.perception.api import Detection, Percept
from egoagent.perception.tracking import Tracker
from egoagent.sim.api import Pose

POSE = Pose(0.0, 0.0, 0, 30)


def det(cls: str, lo: tuple[float, float, float], hi: tuple[float, float, float], cols: slice) -> Detection:
    mask = np.zeros((300, 300), bool)
    mask[100:200, cols] = True
    pos = tuple((a + b) / 2 for a, b in zip(lo, hi, strict=True))
    return Detection(
        cls, mask, 1.0, pos, lo, hi, distance=float(np.hypot(pos[0], pos[2])), pixels=int(mask.sum())
    )  # type: ignore[arg-type]


def frame(tr: Tracker, *dets: Detection) -> None:
    tr.update(Percept(POSE, list(dets)))


def test_a_sliver_of_a_receptacle_inside_what_was_seen_of_it_is_the_same_track() -> None:
    tr = Tracker()
    frame(tr, det("Cabinet", (0.1, 0.13, 2.1), (0.6, 0.65, 2.61), slice(0, 100)))
    # its top edge alone, under a counter: flat, at the box's top, far from its centre
    frame(tr, det("Cabinet", (0.18, 0.64, 2.54), (0.34, 0.64, 2.61), slice(100, 120)))
    assert [t.track_id for t in tr.of_class("Cabinet")] == ["Cabinet_1"]


def test_stacked_drawers_stay_two() -> None:
    tr = Tracker()
    frame(tr, det("Drawer", (0.0, 0.1, 1.0), (0.5, 0.4, 1.5), slice(0, 50)))
    frame(tr, det("Drawer", (0.0, 0.42, 1.0), (0.5, 0.72, 1.5), slice(50, 100)))
    assert len(tr.of_class("Drawer")) == 2


def test_the_openable_just_opened_is_the_view_at_its_place_in_the_next_frame() -> None:
    tr = Tracker()
    frame(tr, det("Fridge", (-3.15, 0.0, 4.06), (-2.45, 1.8, 4.8), slice(0, 100)))
    fridge = tr.of_class("Fridge")[0]
    tr.set_open(fridge.track_id, True, acted=True)
    # open, its segment is the door swung out: a box far from the closed one, but where it was in the frame
    frame(tr, det("Fridge", (-2.45, 0.0, 3.3), (-1.7, 1.8, 4.06), slice(60, 160)))
    assert [t.track_id for t in tr.of_class("Fridge")] == [fridge.track_id] and fridge.is_open
    assert fridge.lo == (-3.15, 0.0, 4.06)  # it keeps the box it was seen with closed


def test_a_faucet_belongs_to_the_basin_beside_it_and_parts_to_the_older_track() -> None:
    tr = Tracker()
    frame(
        tr,
        det("CounterTop", (-3.0, 0.0, 0.3), (-1.5, 0.95, 0.9), slice(0, 100)),
        det("SinkBasin", (-2.93, 0.75, 0.48), (-2.43, 0.95, 0.88), slice(100, 150)),
    )
    # a part of the basin seen alone, a faucet at its back, above its rim (over the counter, not in the basin's box)
    frame(
        tr,
        det("SinkBasin", (-2.69, 0.93, 0.48), (-2.43, 0.95, 0.88), slice(150, 170)),
        det("Faucet", (-2.72, 0.95, 0.9), (-2.64, 1.25, 0.95), slice(170, 180)),
    )
    faucet = tr.of_class("Faucet")[0]
    assert faucet.parent == "SinkBasin_1"
    assert tr.container("SinkBasin_1") == "SinkBasin_1"


def test_from_the_same_pose_a_receptacle_is_the_segment_over_its_last_mask() -> None:
    tr = Tracker()
    frame(tr, det("Fridge", (-3.15, 0.0, 4.06), (-2.45, 1.8, 4.8), slice(0, 100)))
    fridge = tr.of_class("Fridge")[0]
    fridge.is_open = True
    # after a put into it, from where the agent stands: the same pixels, a box that reads differently
    frame(tr, det("Fridge", (-2.45, 0.0, 3.2), (-1.6, 1.8, 4.06), slice(10, 110)))
    assert [t.track_id for t in tr.of_class("Fridge")] == [fridge.track_id] and fridge.mask is not None


def test_a_receptacle_known_closed_is_not_taken_for_open_by_what_shows_inside_its_box() -> None:
    tr = Tracker()
    frame(tr, det("Microwave", (0.0, 0.9, 0.0), (0.5, 1.2, 0.4), slice(0, 100)))
    mw = tr.of_class("Microwave")[0]
    tr.set_open(mw.track_id, False)  # "... is closed: open it before putting an object in it"
    frame(
        tr,
        det("Microwave", (0.0, 0.9, 0.0), (0.5, 1.2, 0.4), slice(0, 100)),
        det("Apple", (0.2, 0.95, 0.15), (0.28, 1.03, 0.23), slice(120, 130)),  # sunk into the counter with it
    )
    assert mw.is_open is False


def _at(cls: str, pos: tuple[float, float, float], rows: slice, cols: slice) -> Detection:
    mask = np.zeros((300, 300), bool)
    mask[rows, cols] = True
    lo = tuple(p - 0.04 for p in pos)
    hi = tuple(p + 0.04 for p in pos)
    return Detection(
        cls, mask, 1.0, pos, lo, hi, distance=float(np.hypot(pos[0], pos[2])), pixels=int(mask.sum())
    )  # type: ignore[arg-type]


def test_the_held_thing_is_the_view_in_the_hand_not_another_of_its_class_within_reach() -> None:
    """Holding a tomato before an open fridge with a tomato in it 0.75 m away: the tomato in the hand (low in the
    frame, near) is the held track, listed after the fridge's; the fridge's keeps its own track and place (the
    first of the class within ``HELD_RANGE`` was taken for the held one, the fridge's tomato lost its place and
    the one in the hand started a fourth track, a phantom the agent then tried to pick up)."""
    tr = Tracker()
    in_fridge = (0.3, 0.9, 0.7)
    frame(tr, _at("Tomato", in_fridge, slice(120, 140), slice(200, 220)))
    frame(tr, _at("Tomato", (0.0, 1.0, 0.5), slice(140, 160), slice(100, 120)))  # the one to pick up
    tomato, other = tr.tracks["Tomato_2"], tr.tracks["Tomato_1"]
    tr.set_held(tomato.track_id)
    frame(
        tr,
        _at("Tomato", in_fridge, slice(120, 140), slice(200, 220)),
        _at("Tomato", (0.0, 1.1, 0.17), slice(250, 300), slice(126, 174)),  # in the hand
    )
    assert sorted(tr.tracks) == ["Tomato_1", "Tomato_2"]
    assert tomato.mask is not None and tomato.mask[260, 150]  # the hand's view is the held track's
    assert other.position == in_fridge and other.mask is not None and other.mask[130, 210]


def test_a_thing_on_a_night_table_is_on_it_not_in_the_drawer_under_its_top() -> None:
    """A pen on a night table, above the table's drawer (whose box, slid out, has the smaller footprint): it is on
    the table, not in the drawer it only stands above (universal/132: "no pen on the night table" was believed with
    the pen still there, believed in the drawer). A pen inside the drawer (within both boxes) is in the drawer, the
    smaller; a potato on a counter top, beside an open fridge whose box (its door swung out) holds it at its height,
    is on the counter, the smaller footprint."""
    tr = Tracker()
    frame(tr, det("SideTable", (-2.75, 0.43, -0.82), (-1.42, 1.24, -0.18), slice(0, 100)))
    frame(tr, det("Drawer", (-2.68, 0.07, -0.77), (-1.39, 0.8, -0.25), slice(100, 200)))
    frame(tr, _at("Pen", (-2.49, 1.07, -0.62), slice(50, 60), slice(50, 60)))
    assert tr.tracks["Pen_1"].parent == "SideTable_1"
    frame(tr, _at("Pen", (-2.0, 0.5, -0.5), slice(150, 160), slice(150, 160)))
    assert tr.tracks["Pen_2"].parent == "Drawer_1"
    tr = Tracker()
    frame(tr, det("CounterTop", (-3.06, 0.06, -0.5), (-2.36, 0.96, 0.72), slice(0, 100)))
    frame(tr, det("Fridge", (-3.21, 0.0, 0.47), (-1.76, 1.3, 1.23), slice(100, 200)))
    frame(tr, _at("Potato", (-2.6, 1.0, 0.68), slice(50, 60), slice(50, 60)))
    assert tr.tracks["Potato_1"].parent == "CounterTop_1"
