"""The renderer: projection by the intrinsics, depth of planes, occlusion, and what a kitchen episode shows."""

from __future__ import annotations

import math

import numpy as np
import pytest

from egoagent.sim import vocab
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA, CAMERA_HEIGHT, backproject, project, world_coordinates
from egoagent.sim.camera_visibility import MIN_PIXELS, visible_in_frames
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.render import FLOOR, FaceSet, Renderer, box_faces, static_scene
from egoagent.sim.render.arrange import HOSTS, INNER, _over
from egoagent.sim.render.materials import Look
from egoagent.sim.render.texture import SMOOTH
from egoagent.sim.scenes import list_scenes
from tests.sim.conftest import APPLE, CABINET, MUG, kitchen_task

EYE = Pose(0.0, 0.0, 0, 0)  # at the origin, looking along +z, level


def cube(cx: float, cy: float, cz: float, half: float, inst: int) -> FaceSet:
    c = np.array([cx, cy, cz])
    return box_faces(c - half, c + half, Look(np.array([0.5, 0.5, 0.5]), SMOOTH), inst)


def test_intrinsics_are_alfreds_camera() -> None:
    assert CAMERA.width == CAMERA.height == 300
    assert CAMERA.focal == pytest.approx(150 / math.tan(math.radians(30)))


def test_a_box_lands_where_the_intrinsics_say() -> None:
    # a 0.2 m cube 0.5 m right of and 0.3 m above the optical axis, its front face 3 m ahead
    x, y, z, half = 0.5, CAMERA_HEIGHT + 0.3, 3.1, 0.1
    _, depth, inst = Renderer().rasterise(cube(x, y, z, half, 99), EYE)
    f = CAMERA.focal
    # the front face spans [x - half, x + half] at depth z - half: u = cx + f X / Z, v = cy - f (Y - h) / Z
    zf = z - half
    rows, cols = np.nonzero((inst == 99) & (np.abs(depth - zf) < 1e-3))  # the front face (the side shows too)
    u0, u1 = 150 + f * (x - half) / zf, 150 + f * (x + half) / zf
    v0, v1 = 150 - f * (0.3 + half) / zf, 150 - f * (0.3 - half) / zf
    assert cols.min() == pytest.approx(u0, abs=1.0) and cols.max() + 1 == pytest.approx(u1, abs=1.0)
    assert rows.min() == pytest.approx(v0, abs=1.0) and rows.max() + 1 == pytest.approx(v1, abs=1.0)
    u, v, d = project(EYE, (x, y, zf))
    assert inst[int(v), int(u)] == 99 and depth[int(v), int(u)] == pytest.approx(d, abs=1e-3)


def test_depth_of_a_wall_at_a_known_distance() -> None:
    wall = box_faces(
        np.array([-20.0, -1.0, 2.5]), np.array([20.0, 5.0, 2.6]), Look(np.array([0.8, 0.8, 0.8]), SMOOTH), 7
    )
    _, depth, inst = Renderer().rasterise(wall, EYE)
    assert (inst[100:300] == 7).all()  # above, the ceiling (2.6 m high) is nearer than the wall
    assert np.allclose(depth[inst == 7], 2.5, atol=1e-4)
    # turned to face it from the side (heading 90 looks along +x): a wall at x = 1.75
    side = box_faces(
        np.array([1.75, -1.0, -20.0]), np.array([1.9, 5.0, 20.0]), Look(np.array([0.8, 0.8, 0.8]), SMOOTH), 7
    )
    _, depth, inst = Renderer().rasterise(side, Pose(0.0, 0.0, 90, 0))
    assert (inst[100:300] == 7).all() and np.allclose(depth[inst == 7], 1.75, atol=1e-4)


def test_the_floor_along_the_optical_axis() -> None:
    # looking 30 degrees down, the centre ray meets the floor 1.576 / sin(30) = 3.152 m ahead
    _, depth, inst = Renderer().rasterise(FaceSet.empty(), Pose(0.0, 0.0, 0, 30))
    assert inst[150, 150] == FLOOR
    assert depth[149:151, 149:151].mean() == pytest.approx(
        CAMERA_HEIGHT / math.sin(math.radians(30)), rel=5e-3
    )
    # and the floor's pixels back-project to height 0
    pts = backproject(Pose(0.0, 0.0, 0, 30), depth, inst == FLOOR)
    assert np.abs(pts[:, 1]).max() < 1e-3
    # the per-axis form perception uses agrees with it, for any pose
    pose = Pose(1.25, -0.5, 270, 15)
    _, depth, _ = Renderer().rasterise(FaceSet.empty(), pose)
    xyz = np.stack([a.ravel() for a in world_coordinates(pose, depth)], 1)
    assert np.allclose(xyz, backproject(pose, depth), atol=1e-3)


def test_a_near_box_occludes_a_far_one() -> None:
    near = cube(0.0, CAMERA_HEIGHT, 2.0, 0.2, 10)
    far = cube(0.1, CAMERA_HEIGHT, 4.0, 0.5, 11)
    for faces in (FaceSet.concat([near, far]), FaceSet.concat([far, near])):  # drawing order does not matter
        _, depth, inst = Renderer().rasterise(faces, EYE)
        assert inst[150, 150] == 10 and depth[150, 150] == pytest.approx(1.8, abs=1e-3)
        assert (inst == 11).sum() > 0  # the far one shows around the near one
        assert depth[inst == 11].min() == pytest.approx(3.5, abs=1e-3)


def test_a_box_behind_the_camera_or_straddling_it() -> None:
    _, _, inst = Renderer().rasterise(cube(0.0, CAMERA_HEIGHT, -2.0, 0.3, 12), EYE)
    assert not (inst == 12).any()
    # a long box from behind the camera to 2 m ahead, to the right: clipped at the near plane, drawn ahead only
    long = box_faces(
        np.array([0.3, 1.0, -2.0]), np.array([0.6, 2.0, 2.0]), Look(np.array([0.5, 0.5, 0.5]), SMOOTH), 13
    )
    _, depth, inst = Renderer().rasterise(long, EYE)
    assert (inst == 13).sum() > 1000 and depth[inst == 13].min() > 0


@pytest.fixture(scope="module")
def kitchen() -> HouseholdEnv:
    env = HouseholdEnv()
    env.reset(kitchen_task())
    return env


def test_kitchen_frames_types_and_determinism(kitchen: HouseholdEnv) -> None:
    assert kitchen.world is not None
    a = Renderer().render(kitchen.world)
    b = Renderer().render(kitchen.world)
    assert a.rgb.shape == (300, 300, 3) and a.rgb.dtype == np.uint8
    assert a.depth.shape == (300, 300) and a.depth.dtype == np.float32
    assert a.instance.shape == (300, 300) and a.instance.dtype == np.int32
    assert (a.rgb == b.rgb).all() and (a.instance == b.instance).all()
    assert np.isfinite(a.depth).all() and (a.depth > 0).all()
    noisy = Renderer(noise=0.03, seed=1).render(kitchen.world)
    again = Renderer(noise=0.03, seed=1).render(kitchen.world)
    assert (noisy.rgb == again.rgb).all() and (noisy.rgb != a.rgb).any()
    assert (noisy.instance == a.instance).all()


def test_the_apple_on_the_counter_is_seen_and_a_closed_cabinet_hides_the_mug(kitchen: HouseholdEnv) -> None:
    w = kitchen.world
    assert w is not None
    fr = Renderer().render(w)
    seen = visible_in_frames(fr)
    assert seen.get(APPLE, 0) >= MIN_PIXELS
    cab = w.geo.by_id[CABINET].pose
    r = Renderer()
    closed = visible_in_frames(r.render(w, cab))
    assert CABINET in closed and MUG not in closed
    w.things[CABINET].is_open = True
    w.version += 1
    try:
        opened = visible_in_frames(r.render(w, cab))
    finally:
        w.things[CABINET].is_open = False
        w.version += 1
    assert opened.get(MUG, 0) >= MIN_PIXELS


def test_what_a_drawer_holds_slides_out_with_it_and_shows() -> None:
    """An object keeps its spot relative to its drawer: rendered once with the drawer shut, then with it open from
    the drawer's pose, it shows (it stayed behind in the furniture, out of sight, before)."""
    drawer = "Drawer|+00.95|+00.56|-02.20"
    card = "CreditCard|+00.95|+00.60|-02.20"
    task = kitchen_task()
    task.world["objects"].append({"id": card, "class": "CreditCard", "parent": drawer})
    env = HouseholdEnv()
    env.reset(task)
    w = env.world
    assert w is not None
    at = w.geo.by_id[drawer].pose
    pose = Pose(at.x, at.z, at.rotation, 45)  # slid out toward the camera, it shows under the pose's horizon
    r = Renderer()
    assert card not in visible_in_frames(r.render(w, pose))
    shut = {k: lo.copy() for k, (lo, _hi) in r.model(w).boxes.items() if k in (card, drawer)}
    w.things[drawer].is_open = True
    w.version += 1
    assert visible_in_frames(r.render(w, pose)).get(card, 0) >= MIN_PIXELS
    now = r.model(w).boxes
    slid = now[drawer][0] - shut[drawer]
    assert np.linalg.norm(slid) > 0.1
    assert np.allclose(now[card][0] - shut[card], slid)


def test_a_thing_in_a_shut_cabinet_is_drawn_inside_it_whatever_its_size() -> None:
    """A pan is wider than a narrow wall cabinet: drawn to fit, it does not poke through the shut doors (the agent
    saw it and took the cabinet for open)."""
    narrow = "Cabinet|-01.10|+02.02|-02.00"  # FloorPlan20's, 0.27 m wide
    pan = "Pan|test"
    task = kitchen_task().model_copy(
        update={"floor_plan": "FloorPlan20", "start_pose": (1.0, -0.25, 180, 30)}
    )
    task.world = {"objects": [{"id": pan, "class": "Pan", "parent": narrow}]}
    env = HouseholdEnv()
    env.reset(task)
    assert env.world is not None
    boxes = Renderer().model(env.world).boxes
    (plo, phi), (clo, chi) = boxes[pan], boxes[narrow]
    assert chi[0] - clo[0] < 0.3
    assert (plo >= clo - 1e-9).all() and (phi <= chi + 1e-9).all()


def test_no_two_openables_of_a_class_draw_their_fronts_over_each_other() -> None:
    """Stacked or side-by-side drawers and cabinets whose fronts are in one plane meet where their boxes met (else
    their fronts fight in depth, and every one's pixels spread over all of them)."""
    for name in list_scenes():
        bs = [b for b in static_scene(name).boxes.values() if b.cls in vocab.OPENABLE]
        for i, a in enumerate(bs):
            for b in bs[i + 1 :]:
                if a.cls != b.cls or (a.front_axis, a.front_sign) != (b.front_axis, b.front_sign):
                    continue
                ax, sg = a.front_axis, a.front_sign
                fa, fb = (a.hi if sg > 0 else a.lo)[ax], (b.hi if sg > 0 else b.lo)[ax]
                shared = np.minimum(a.hi, b.hi) - np.maximum(a.lo, b.lo)
                shared[ax] = 1.0
                assert abs(fa - fb) > 0.02 or (shared <= 1e-6).any(), (name, a.id, b.id)
        assert all(b.lo[1] >= 0.0 for b in bs), name


def test_no_drawer_reaches_through_the_top_of_the_furniture_it_is_in() -> None:
    """A nightstand recorded 0.6 m tall with its top drawer centred at 0.62 m is drawn as tall as the drawer: else the
    drawer's box pokes through the top and hides what stands on it."""
    for name in list_scenes():
        bs = list(static_scene(name).boxes.values())
        for b in bs:
            if b.cls not in INNER:
                continue
            c = (b.lo + b.hi) / 2
            for h in bs:
                if h is not b and h.cls in HOSTS and h.cls != b.cls and _over(b, h) and h.lo[1] <= c[1]:
                    assert not (b.lo[1] < h.hi[1] < b.hi[1] - 1e-6), (name, b.id, h.id)


def test_no_drawer_runs_through_its_furniture_to_a_far_face() -> None:
    """A desk's drawer that faced the floor beside the desk reached to the desk's far face, 1.4 m deep: it faces the
    way the desk does instead, and no drawer or cabinet is drawn deeper than a piece of furniture is."""
    for name in list_scenes():
        for b in static_scene(name).boxes.values():
            if b.cls in INNER:
                assert (b.hi - b.lo)[b.front_axis] <= 0.8, (name, b.id)


def test_every_receptacle_has_a_box_and_the_plan_has_walls() -> None:
    st = static_scene("FloorPlan1")
    assert set(st.boxes) == {r.id for r in st.scene.receptacles}
    for b in st.boxes.values():
        assert (b.hi > b.lo).all()
    assert len(st.wall_cells) > 20
    reach = {(round(x * 4), round(z * 4)) for x, z in st.scene.reachable}
    assert not (st.wall_cells | st.mass_cells) & reach


def test_nothing_a_shut_openable_holds_shows_through_it() -> None:
    """An apple and a potato in FloorPlan23's closed microwave, seen from below and aside: drawn inside it, their top
    edges showed through its front as one-pixel lines (17 pixels, read as seen inside: the microwave was believed
    open and never opened). A shut openable hides what it holds from every pose; opened, the apple shows."""
    microwave = "Microwave|-01.32|+01.52|-03.85"
    apple, potato = "Apple|test", "Potato|test"
    task = kitchen_task().model_copy(
        update={"floor_plan": "FloorPlan23", "start_pose": (-1.75, -2.0, 180, 30)}
    )
    task.world = {
        "objects": [
            {"id": apple, "class": "Apple", "parent": microwave},
            {"id": potato, "class": "Potato", "parent": microwave},
        ]
    }
    env = HouseholdEnv()
    env.reset(task)
    w = env.world
    assert w is not None
    r = Renderer()
    poses = [
        Pose(-1.75 + dx, -2.0 + dz, 180, hor) for dx in (0, 0.5) for dz in (0, -0.5) for hor in (-30, 0, 30)
    ]
    for pose in poses:
        seen = visible_in_frames(r.render(w, pose))
        assert apple not in seen and potato not in seen, pose
    w.things[microwave].is_open = True
    w.version += 1
    at = w.geo.by_id[microwave].pose
    assert visible_in_frames(r.render(w, Pose(at.x, at.z, at.rotation, 0))).get(apple, 0) > 0


def test_a_microwave_on_no_counter_stands_on_the_drawer_below_it() -> None:
    """FloorPlan25's microwave has no counter top under it, but a drawer recorded just below reaches up through its
    bottom: the microwave stands on the drawer's top, and the drawer's front no longer hides what is inside it
    (universal/86's egg)."""
    st = static_scene("FloorPlan25")
    mw, drawer = st.boxes["Microwave|-02.80|+00.81|+01.35"], st.boxes["Drawer|-02.59|+00.70|+01.51"]
    assert _over(mw, drawer)
    assert mw.lo[1] >= drawer.hi[1] - 1e-9


def test_no_sink_basin_is_drawn_under_the_floor() -> None:
    """Bathroom sinks recorded at their foot on the floor (six floor plans) stand on a pedestal: their basin is drawn
    at a vanity's height, not under the floor where no pose sees it and no faucet is found at it (universal/77)."""
    for name in list_scenes():
        for b in static_scene(name).boxes.values():
            if b.cls == "SinkBasin":
                assert b.lo[1] >= 0.0, (name, b.id)
    basin = static_scene("FloorPlan426").boxes["Sink|-00.46|-00.01|+03.05|SinkBasin"]
    assert basin.hi[1] > 0.5


def test_nothing_on_a_counter_is_drawn_inside_the_fridge_beside_it() -> None:
    """FloorPlan12's fridge box reaches over the end of a counter top: no spot there is free, so what is put on the
    counter is not drawn inside the fridge, where no pose sees it (universal/74's spoon)."""
    counter, fridge = "CounterTop|-00.97|+00.97|+00.92", "Fridge|-01.00|+00.00|+00.12"
    x, z = static_scene("FloorPlan12").scene.reachable[0]
    task = kitchen_task().model_copy(update={"floor_plan": "FloorPlan12", "start_pose": (x, z, 0, 30)})
    spoons = [f"Spoon|test{i}" for i in range(8)]
    task.world = {"objects": [{"id": s, "class": "Spoon", "parent": counter} for s in spoons]}
    env = HouseholdEnv()
    env.reset(task)
    assert env.world is not None
    boxes = Renderer().model(env.world).boxes
    flo, fhi = boxes[fridge]
    clo, chi = boxes[counter]
    assert flo[2] < chi[2] and fhi[2] > clo[2]  # the fridge's box does reach over the counter's
    for s in spoons:
        lo, hi = boxes[s]
        shared = np.minimum(hi, fhi) - np.maximum(lo, flo)
        assert (shared <= 1e-9).any(), s
