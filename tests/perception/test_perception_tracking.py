"""Perception from ground-truth frames and association: one object from two poses is one track, two of a class
are two, an object moved out of sight loses its place; detections carry no simulator ids; bad modes are refused."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from egoagent.bench.render import poses_for
from egoagent.errors import UserError
from egoagent.perception.api import Detection
from egoagent.perception.gt_frames import GtFramesPerception
from egoagent.perception.modes import check_mode, make_perception
from egoagent.perception.tracking import Track, Tracker
from egoagent.sim.api import Action, Pose
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.render import Renderer
from tests.sim.conftest import APPLE, CABINET, COUNTER, kitchen_task

START = Pose(0.75, -1.75, 180, 30)
LEFT = Pose(0.5, -1.75, 180, 30)  # one cell to the side: the apple is still in view


def render_at(env: HouseholdEnv, pose: Pose):  # noqa: ANN201
    assert env.world is not None
    env.world.pose = pose
    return env._observe(None, True, "")  # an observation of the world as it is, from the pose


def test_detections_have_classes_places_and_no_ids() -> None:
    env = HouseholdEnv(render=True)
    obs = env.reset(kitchen_task())
    per = GtFramesPerception().perceive(obs)
    apples = [d for d in per.detections if d.cls == "Apple"]
    assert len(apples) == 1 and apples[0].object_id is None and apples[0].pixels >= 10
    assert env.world is not None
    lo, hi = Renderer().model(env.world).boxes[APPLE]  # where the renderer drew it
    centre = (lo + hi) / 2
    assert apples[0].position is not None
    assert math.dist(apples[0].position, centre) < 0.06
    assert not any(d.cls in ("Wall", "Floor", "Ceiling") for d in per.detections)


def test_free_floor_from_depth_is_the_reachable_grid() -> None:
    """Over poses of the grid, nearly every cell depth shows free is one the simulator lets the agent stand on."""
    env = HouseholdEnv(render=True)
    env.reset(kitchen_task())
    assert env.world is not None
    reach = env.world.geo.cells
    seen = inside = floor_seen = floor_inside = 0
    for p in poses_for(env, 40, random.Random(5)):
        per = GtFramesPerception().perceive(render_at(env, p))
        seen += len(per.free_cells)
        inside += len(per.free_cells & reach)
        shown = (
            per.free_cells - per.blind_cells
        )  # floor depth showed, not assumed under the view's lower edge
        floor_seen += len(shown)
        floor_inside += len(shown & reach)
    assert seen > 200 and inside >= 0.95 * seen
    assert floor_seen > 200 and floor_inside >= 0.99 * floor_seen  # floor depth showed: nearly always right


def test_a_plinth_cell_at_the_range_limit_is_not_free() -> None:
    """Cut point by point at 2.5 m, a plinth cell kept only the foot of its near face, points at floor height."""
    from egoagent.bench.episodes import bench_tasks

    env = HouseholdEnv(render=True)
    env.reset(next(t for t in bench_tasks(2) if t.floor_plan == "FloorPlan13"))
    assert env.world is not None and (-1, 9) not in env.world.geo.cells
    per = GtFramesPerception().perceive(render_at(env, Pose(-2.75, 3.0, 90, 30)))
    assert (-1, 9) not in per.free_cells


def test_one_object_from_two_poses_is_one_track() -> None:
    env = HouseholdEnv(render=True)
    env.reset(kitchen_task())
    perc, tr = GtFramesPerception(), Tracker()
    tr.update(perc.perceive(render_at(env, START)))
    tr.update(perc.perceive(render_at(env, LEFT)))
    assert [t.track_id for t in tr.of_class("Apple")] == ["Apple_1"]
    assert tr.of_class("Apple")[0].seen == 2
    assert len(tr.of_class("CounterTop")) == 1


def test_two_of_a_class_are_two_tracks() -> None:
    task = kitchen_task()
    task.world["objects"].append({"id": "Apple|+00.40|+01.00|-02.40", "class": "Apple", "parent": COUNTER})
    env = HouseholdEnv(render=True)
    env.reset(task)
    perc, tr = GtFramesPerception(), Tracker()
    for p in (START, LEFT, START):
        tr.update(perc.perceive(render_at(env, p)))
    apples = tr.of_class("Apple")
    assert len(apples) == 2
    assert {t.parent for t in apples} == {tr.of_class("CounterTop")[0].track_id}


def test_an_object_moved_out_of_sight_loses_its_place() -> None:
    env = HouseholdEnv(render=True)
    obs = env.reset(kitchen_task())
    perc, tr = GtFramesPerception(), Tracker()
    tr.update(perc.perceive(obs))
    apple = tr.of_class("Apple")[0]
    assert apple.position is not None and apple.parent == tr.of_class("CounterTop")[0].track_id
    assert env.world is not None
    env.world._move(APPLE, CABINET)  # behind the agent's back, into a closed cabinet
    env.world.version += 1
    tr.update(perc.perceive(render_at(env, START)))
    assert apple.position is None and apple.parent is None
    # the counter, still where it was, keeps its place
    assert tr.of_class("CounterTop")[0].position is not None


def test_the_held_object_stays_the_agents_belief() -> None:
    env = HouseholdEnv(render=True)
    obs = env.reset(kitchen_task())
    perc, tr = GtFramesPerception(), Tracker()
    tr.update(perc.perceive(obs))
    apple = tr.of_class("Apple")[0]
    assert apple.mask is not None
    obs, _, info = env.step(Action("PickupObject", mask=apple.mask))
    assert info.success and obs.held_object == APPLE
    tr.set_held(apple.track_id)
    tr.update(perc.perceive(obs))
    assert len(tr.of_class("Apple")) == 1 and apple.position is None and apple.mask is not None


def test_modes() -> None:
    assert make_perception("oracle").mode == "oracle"
    assert make_perception("gt-frames").mode == "gt-frames"
    with pytest.raises(UserError, match="unknown perception mode 'learnt'"):
        check_mode("learnt")


def test_a_thing_on_a_dresser_is_on_it_not_in_the_drawer_seen_under_its_top() -> None:
    tr = Tracker()
    tr.step = 1
    seen = [  # (id, class, lo, hi): a dresser's top, the front of its top drawer just under it, a book on the top
        ("Dresser_1", "Dresser", (0.0, 0.0, 0.0), (1.0, 0.8, 0.5)),
        ("Drawer_1", "Drawer", (0.1, 0.55, 0.45), (0.9, 0.75, 0.5)),
        ("Book_1", "Book", (0.4, 0.8, 0.4), (0.6, 0.86, 0.5)),
    ]
    for tid, cls, lo, hi in seen:
        centre = tuple((a + b) / 2 for a, b in zip(lo, hi, strict=True))
        tr.tracks[tid] = Track(tid, cls, centre, lo, hi, 1, 1)  # type: ignore[arg-type]
    tr._infer_containment()
    assert tr.tracks["Book_1"].parent == "Dresser_1"
    # and a thing inside the drawer's box is in the drawer
    book = tr.tracks["Book_1"]
    book.position, book.lo, book.hi = (0.5, 0.65, 0.48), (0.4, 0.6, 0.46), (0.6, 0.7, 0.5)
    tr._infer_containment()
    assert tr.tracks["Book_1"].parent == "Drawer_1"


def test_a_thing_on_a_desk_is_on_its_top_not_on_the_shelf_seen_just_under_it() -> None:
    """Of the boxes that hold a thing's centre, it rests on the highest top under its bottom: a phone on a desk is on
    the desk, though a shelf seen under the desk's top reaches above the phone's centre (its views of shelves stacked
    below widened its box)."""
    tr = Tracker()
    tr.step = 1
    desk = Track("Desk_1", "Desk", (2.24, 0.43, -1.54), (1.63, 0.06, -1.88), (2.84, 0.81, -1.2), 1, 1)
    shelf = Track("Shelf_1", "Shelf", (2.31, 0.73, -1.49), (1.77, 0.56, -1.75), (2.85, 0.89, -1.24), 1, 1)
    phone = Track(
        "CellPhone_1", "CellPhone", (2.51, 0.79, -1.36), (2.47, 0.78, -1.44), (2.55, 0.8, -1.3), 1, 1
    )
    for t in (desk, shelf, phone):
        tr.tracks[t.track_id] = t
    tr._infer_containment()
    assert phone.parent == "Desk_1"


def test_a_thing_in_a_drawer_slid_out_is_in_the_drawer_not_on_the_table() -> None:
    """An open drawer keeps the box it was seen with shut; what it showed open (slid out over the floor) is a box
    of its own, and a thing seen there is in the drawer, not on the nightstand beside it."""
    tr = Tracker()
    tr.step = 1
    table = Track("SideTable_1", "SideTable", (0.25, 0.35, 0.25), (0.0, 0.0, 0.0), (0.5, 0.7, 0.5), 1, 1)
    drawer = Track("Drawer_1", "Drawer", (0.5, 0.62, 0.25), (0.49, 0.54, 0.05), (0.51, 0.7, 0.45), 1, 1)
    card = Track("CreditCard_1", "CreditCard", (0.7, 0.58, 0.25), (0.65, 0.57, 0.2), (0.75, 0.59, 0.3), 1, 1)
    for t in (table, drawer, card):
        tr.tracks[t.track_id] = t
    tr._infer_containment()
    assert card.parent != "Drawer_1"
    tr.set_open("Drawer_1", True)
    slid = Detection(
        "Drawer", np.zeros((300, 300), bool), 1.0, (0.68, 0.6, 0.25), (0.5, 0.54, 0.05), (0.86, 0.62, 0.45)
    )
    tr._refresh(drawer, slid, Pose(1.5, 0.25, 270, 45))
    assert drawer.lo == (0.49, 0.54, 0.05)  # its own box is the one seen shut
    tr._infer_containment()
    assert card.parent == "Drawer_1"
    tr.set_open("Drawer_1", False)  # shut again, what it showed open is gone with it
    assert drawer.open_box is None


def test_a_drawer_the_agent_shuts_shuts_its_slid_out_copy_not_the_open_drawer_beside_it() -> None:
    """FloorPlan7's drawer (universal/94): seen slid out from aside, its open part became a track of its own, open. The
    agent shuts the drawer: the copy, lying in what the drawer showed open, is shut with it (left open, it lost its
    place once nothing was drawn there, and "every drawer closed" stayed unsolvable to the step limit). The open
    drawer beside it along the row, and the one under it, stay open."""
    tr = Tracker()
    tr.step = 1
    drawer = Track(
        "Drawer_4", "Drawer", (-2.05, 0.69, -1.36), (-2.31, 0.6, -1.45), (-1.78, 0.77, -1.27), 1, 1
    )
    copy = Track("Drawer_6", "Drawer", (-2.06, 0.68, -1.21), (-2.32, 0.59, -1.45), (-1.81, 0.77, -0.97), 1, 1)
    beside = Track("Drawer_7", "Drawer", (-1.45, 0.68, -1.21), (-1.7, 0.59, -1.45), (-1.2, 0.77, -0.97), 1, 1)
    under = Track("Drawer_8", "Drawer", (-2.06, 0.38, -1.21), (-2.32, 0.3, -1.45), (-1.81, 0.46, -0.97), 1, 1)
    for t in (drawer, copy, beside, under):
        tr.tracks[t.track_id] = t
        t.is_open = True
    drawer.open_box = ((-2.18, 0.6, -1.45), (-1.81, 0.77, -1.0))
    tr.set_open(
        "Drawer_4", False
    )  # told so (already_closed), not shut by the agent: its copies are left alone
    assert copy.is_open is True
    drawer.is_open, drawer.open_box = True, ((-2.18, 0.6, -1.45), (-1.81, 0.77, -1.0))
    tr.set_open("Drawer_4", False, acted=True)
    assert drawer.is_open is False and drawer.open_box is None
    assert copy.is_open is False
    assert beside.is_open is True and under.is_open is True


def test_a_closed_drawer_along_the_row_from_an_open_one_is_not_a_part_of_it() -> None:
    """A view of a drawer clear of an open drawer's box and of what it showed open (the next drawer along the row,
    20 cm on) is not a part of the open one: it is not born open (universal/89's sponge was in such a drawer, never
    opened). A view that lies on what the open one showed (its front slid out, seen again) is."""
    tr = Tracker()
    tr.step = 1
    row = Track("Drawer_1", "Drawer", (-0.37, 0.65, 1.99), (-0.65, 0.5, 1.75), (-0.09, 0.8, 2.23), 1, 1)
    tr.tracks[row.track_id] = row
    tr.set_open("Drawer_1", True)
    row.open_box = ((-0.92, 0.54, 1.73), (-0.45, 0.79, 2.23))
    mask = np.zeros((300, 300), bool)
    beside = Detection("Drawer", mask, 1.0, (-0.43, 0.67, 1.35), (-0.55, 0.54, 1.21), (-0.09, 0.7, 1.52))
    assert tr._opened_near(beside, set()) is row  # within the gate across the floor, at its height
    assert tr._opened_near(beside, set(), touching=True) is None
    front = Detection("Drawer", mask, 1.0, (-0.8, 0.6, 1.9), (-0.92, 0.55, 1.8), (-0.7, 0.66, 2.0))
    assert tr._opened_near(front, set(), touching=True) is row


def test_a_thing_seen_in_the_microwave_beside_the_fridge_is_not_the_one_put_in_the_fridge() -> None:
    """What the agent put in a container is found again at it, within a margin of its box; a view of its class in
    that margin but inside another openable's box (the microwave beside the fridge) is in that one, another thing
    (universal/86: the egg in the microwave was taken for the cleaned egg put in the fridge, and never cleaned)."""
    tr = Tracker()
    tr.step = 1
    fridge = Track("Fridge_1", "Fridge", (-2.78, 0.9, 2.22), (-3.13, 0.0, 1.85), (-2.43, 1.8, 2.6), 1, 1)
    oven = Track("Microwave_1", "Microwave", (-2.8, 0.93, 1.35), (-3.0, 0.78, 1.1), (-2.6, 1.08, 1.6), 1, 1)
    egg = Track("Egg_1", "Egg", None, None, None, 1, 1)
    for t in (fridge, oven, egg):
        tr.tracks[t.track_id] = t
    tr.set_put("Egg_1", "Fridge_1")
    mask = np.zeros((300, 300), bool)
    in_oven = Detection("Egg", mask, 1.0, (-2.64, 0.84, 1.5), (-2.68, 0.8, 1.45), (-2.6, 0.88, 1.55))
    in_fridge = Detection("Egg", mask, 1.0, (-2.6, 0.9, 2.0), (-2.64, 0.87, 1.95), (-2.56, 0.93, 2.05))
    assert not tr._at_parent(in_oven, egg)
    assert tr._at_parent(in_fridge, egg)
    # a second track of the container's class on its box is a copy of it, not another receptacle: what was put in the
    # one is found in the other (a tomato put in a microwave's copy, seen in the microwave's box: universal/39)
    copy = Track("Fridge_2", "Fridge", (-2.5, 0.9, 1.75), (-3.13, 0.0, 1.55), (-2.43, 1.8, 1.95), 1, 1)
    tr.tracks[copy.track_id] = copy
    beside = Detection("Egg", mask, 1.0, (-2.6, 0.9, 1.7), (-2.64, 0.87, 1.65), (-2.56, 0.93, 1.75))
    assert tr._at_parent(beside, egg)


def test_a_thing_lost_from_view_on_a_counter_is_not_what_the_opened_fridge_shows() -> None:
    """A thing that lost its place may be found again elsewhere, but not inside an opened receptacle it was last seen
    outside of, unless the agent put it there: what shows in a fridge once opened was shut in it (universal/36: a
    heated apple lost from view on the counter took the view of the apple in the fridge, never heated)."""
    tr = Tracker()
    tr.step = 1
    fridge = Track("Fridge_1", "Fridge", (-1.0, 0.9, 0.12), (-1.37, 0.06, -0.27), (-0.64, 1.8, 0.51), 1, 1)
    apple = Track("Apple_1", "Apple", None, (1.58, 0.97, 1.73), (1.68, 1.06, 1.77), 1, 1)
    for t in (fridge, apple):
        tr.tracks[t.track_id] = t
    mask = np.zeros((300, 300), bool)
    inside = Detection("Apple", mask, 1.0, (-0.7, 0.92, 0.12), (-0.73, 0.87, 0.07), (-0.68, 0.96, 0.17))
    assert not tr._shut_away_from(inside, apple)  # the fridge is not known to be open: it may be anything
    tr.set_open("Fridge_1", True)
    assert tr._shut_away_from(inside, apple)
    tr.set_put("Apple_1", "Fridge_1")  # put there by the agent: it is found there
    assert not tr._shut_away_from(inside, apple)
