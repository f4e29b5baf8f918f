"""What the heat routine sees through frames: the microwave's track survives being closed from close by, and an
openable is faced before it is opened, so what is put in it (and heated) is in the frame to be taken out again."""

from __future__ import annotations

import numpy as np

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import build_problem
from egoagent.domains.alfred.skills import SIDE_ON, ScanPolicy, _off_heading, expand, look_around
from egoagent.domains.alfred.spatial_graph import PoseKey
from egoagent.perception.api import Detection, Percept
from egoagent.perception.gt_frames import GtFramesPerception
from egoagent.perception.perceived_env import PerceivedEnv
from egoagent.perception.tracking import Tracker
from egoagent.sim.api import Action, Pose, TaskSpec
from egoagent.sim.env import HouseholdEnv
from egoagent.task_params import TaskParams as WorldParams

MICROWAVE_12 = "Microwave|+01.63|+01.48|+01.65"  # FloorPlan12's, above the sink
EDGE = (0.75, 1.0, 90, 30)  # a pose from which it is at the frame's left edge, 26 degrees off the heading


def _mask(x0: int, x1: int, y0: int, y1: int) -> np.ndarray:
    m = np.zeros((300, 300), bool)
    m[y0:y1, x0:x1] = True
    return m


def test_a_microwave_closed_again_and_seen_only_by_its_top_keeps_its_box_and_its_track() -> None:
    """Seen whole, opened, closed from close by where only its top edge shows: its box is the one seen whole
    grown by that view (not the top edge alone, 0 m tall), so its next view, at the height it stands, is of it and
    not a second microwave."""
    tr = Tracker()
    pose = Pose(-0.75, -0.5, 180, 30)
    whole = Detection("Microwave", _mask(100, 200, 100, 160), 1.0, (-1.05, 1.11, -1.77), (-1.3, 0.95, -2.03),
                      (-0.79, 1.27, -1.51), 1.1, 6000)  # fmt: skip
    tr.update(Percept(pose, [whole]))
    tr.update(Percept(Pose(-0.75, -0.5, 180, 45), [whole]))  # seen again, whole: its box is of it closed
    (mw,) = tr.of_class("Microwave")
    tr.set_open(mw.track_id, True, acted=True)
    tr.update(Percept(pose, [whole]))
    tr.set_open(mw.track_id, False, acted=True)
    top = Detection("Microwave", _mask(100, 200, 100, 104), 1.0, (-1.04, 1.25, -1.74), (-1.29, 1.25, -1.92),
                    (-0.79, 1.25, -1.57), 0.9, 400)  # fmt: skip
    tr.update(Percept(pose, [top]))
    assert mw.lo is not None and mw.hi is not None and mw.hi[1] - mw.lo[1] > 0.25
    side = Detection("Microwave", _mask(0, 60, 100, 200), 1.0, (-1.2, 1.11, -1.45), (-1.29, 0.95, -1.58),
                     (-1.18, 1.25, -1.32), 0.83, 9000)  # fmt: skip
    (got,) = tr.update(Percept(Pose(-0.5, -1.0, 270, 45), [side]))
    assert got[1] is mw and tr.of_class("Microwave") == [mw]


def _episode(
    floor_plan: str, start: tuple[float, float, int, int], thing: str, cls: str, parent: str
) -> tuple[PerceivedEnv, MentalState]:
    """A gt-frames episode on ``floor_plan`` with one thing placed, and the mental state of its first view."""
    task = TaskSpec(
        task_id="t",
        task_type="custom",
        floor_plan=floor_plan,
        seed=0,
        params=WorldParams(),
        goal="",
        start_pose=start,
        world={"objects": [{"id": thing, "class": cls, "parent": parent}]},
    )
    env = PerceivedEnv(HouseholdEnv(render=True), GtFramesPerception())
    ms = MentalState()
    ms.update(env.reset(task))
    return env, ms


def _microwave_episode(start: tuple[float, float, int, int]) -> tuple[PerceivedEnv, MentalState]:
    return _episode("FloorPlan12", start, "Apple|1", "Apple", MICROWAVE_12)


def _open_microwave(env: PerceivedEnv, ms: MentalState, scan: ScanPolicy) -> None:
    bp = build_problem(
        ms, alfred_goal("pick_heat_then_place_in_recep", TaskParams("Apple", "CounterTop")), "t"
    )
    name = next(n for n, b in bp.objects.items() if b.cls == "Microwave")
    for a in expand(("openObject", next(iter(bp.poses)), name), bp, ms, scan):
        obs, _, info = env.step(a)
        assert info.success, (a, info.error)
        ms.update(obs)


def _apples_in_frame(ms: MentalState) -> list[str]:
    return [i for i in ms.in_frame if ms.objects[i].cls == "Apple"]


def test_a_microwave_at_the_frames_edge_is_faced_before_it_is_opened_and_what_is_in_it_is_seen() -> None:
    # opened from where it shows at the frame's edge, its door hides the apple in it
    env, ms = _microwave_episode(EDGE)
    (mw,) = [b for b in ms.objects.values() if b.cls == "Microwave"]
    assert mw.seen_at is not None and _off_heading(mw.seen_at, *EDGE[:3]) > SIDE_ON
    _open_microwave(env, ms, ScanPolicy())
    assert ms.objects[mw.object_id].state.is_open and not _apples_in_frame(ms)
    # the floor around known (a look around), back at that pose, the skill faces it first: the apple is seen in it
    env, ms = _microwave_episode(EDGE)
    scan = ScanPolicy(find_target=True)
    for a in look_around(ms, scan):
        ms.update(env.step(a)[0])
    path = ms.graph.path(ms.pose, PoseKey.of(Pose(*EDGE)))
    assert path is not None
    for name in path:
        ms.update(env.step(Action(name))[0])
    _open_microwave(env, ms, scan)
    (mw,) = [b for b in ms.objects.values() if b.cls == "Microwave"]
    assert (ms.pose.x, ms.pose.z) != EDGE[:2] and mw.seen_at is not None
    assert _off_heading(mw.seen_at, ms.pose.x, ms.pose.z, int(ms.pose.rotation)) <= SIDE_ON
    (apple,) = _apples_in_frame(ms)
    assert ms.objects[apple].parent == mw.object_id


def test_a_sliver_of_a_loaf_leaves_it_where_its_full_view_put_it_and_the_next_full_view_is_of_it() -> None:
    """A loaf seen whole, then by its end only (a sliver at the frame's edge: a box 3 cm wide, its median 16 cm
    off), then whole again from elsewhere: one track, where the whole views put it."""
    tr = Tracker()
    whole = Detection("Bread", _mask(100, 160, 150, 190), 1.0, (-2.62, 0.96, 0.86), (-2.8, 0.86, 0.79),
                      (-2.54, 0.99, 0.91), 0.95, 2357)  # fmt: skip
    (got,) = tr.update(Percept(Pose(-1.75, 1.25, 270, 45), [whole]))
    loaf = got[1]
    sliver = Detection("Bread", _mask(0, 4, 150, 180), 1.0, (-2.78, 0.99, 0.85), (-2.8, 0.97, 0.79),
                       (-2.77, 0.99, 0.91), 1.1, 128)  # fmt: skip
    (got,) = tr.update(Percept(Pose(-1.75, 0.5, 270, 0), [sliver]))
    assert got[1] is loaf and loaf.position == whole.position and loaf.lo == whole.lo
    again = Detection("Bread", _mask(140, 150, 150, 160), 1.0, (-2.56, 0.94, 0.85), (-2.67, 0.87, 0.79),
                      (-2.53, 0.99, 0.92), 2.22, 441)  # fmt: skip
    (got,) = tr.update(Percept(Pose(-0.5, 0.0, 270, 45), [again]))
    assert got[1] is loaf and tr.of_class("Bread") == [loaf]


CABINET_29 = "Cabinet|+01.34|+00.59|-01.11"  # FloorPlan29's, under the counter


def test_a_low_cabinet_opened_from_close_by_is_looked_down_into() -> None:
    """Standing right before it at horizon 15, the camera sees the cabinet's top edge only (its box cut by the
    frame's bottom): opened as it is, the mug inside is under the view; the skill looks down once and sees it."""
    for scan, seen in ((ScanPolicy(), False), (ScanPolicy(find_target=True), True)):
        env, ms = _episode("FloorPlan29", (1.25, -0.25, 180, 15), "Mug|1", "Mug", CABINET_29)
        bp = build_problem(ms, alfred_goal("pick_and_place_simple", TaskParams("Mug", "Cabinet")), "t")
        # the cabinet straight ahead (its box nearest the frame's centre column), cut by the frame's bottom
        boxes = {
            n: ms.frame_boxes[b.object_id] for n, b in bp.objects.items() if b.object_id in ms.frame_boxes
        }
        cabinets = [n for n in boxes if bp.objects[n].cls == "Cabinet"]
        ahead = min(cabinets, key=lambda n: abs((boxes[n][0] + boxes[n][2]) / 2 - 150))
        assert boxes[ahead][3] >= 299 and boxes[ahead][1] > 0
        for a in expand(("openObject", next(iter(bp.poses)), ahead), bp, ms, scan):
            obs, _, info = env.step(a)
            assert info.success, (a, info.error)
            ms.update(obs)
        assert env.unwrapped.world is not None and env.unwrapped.world.things[CABINET_29].is_open
        assert bool([i for i in ms.in_frame if ms.objects[i].cls == "Mug"]) is seen
