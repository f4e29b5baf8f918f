"""The world's looks: materials shared between classes, textures that stay on their surface, and no shaded pixel as
bright as a lit lamp's glow (issue 25: looks that do not name the class)."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.perception.lamps import GLOW_MIN
from egoagent.perception.learned.classes import THING_CLASSES
from egoagent.sim.api import Pose
from egoagent.sim.camera import CAMERA_HEIGHT, project
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.render import Renderer, box_faces
from egoagent.sim.render import texture as texture_module
from egoagent.sim.render.colours import LIGHT_MAX
from egoagent.sim.render.materials import ALBEDO_MAX, CLASS_MATERIALS, MATERIALS, Look, look
from egoagent.sim.render.texture import EMISSIVE, SMOOTH, WOOD
from tests.sim.conftest import kitchen_task

STRUCTURE = ("Floor", "Wall", "Ceiling", "Furniture")


def _boxes_meet(a: tuple, b: tuple) -> bool:
    """Whether two materials have the same texture and HSV boxes that overlap (hue on a circle)."""
    (ta, ha, sa, va), (tb, hb, sb, vb) = a, b
    if ta != tb or sa[1] < sb[0] or sb[1] < sa[0] or va[1] < vb[0] or vb[1] < va[0]:
        return False
    return any(ha[0] + k <= hb[1] and hb[0] <= ha[1] + k for k in (-1, 0, 1))


def test_every_class_the_network_knows_has_materials_of_its_own() -> None:
    assert not [c for c in THING_CLASSES if c not in CLASS_MATERIALS]
    assert all(m in MATERIALS for ms in CLASS_MATERIALS.values() for m in ms)


def test_no_class_has_a_look_that_no_other_class_can_have() -> None:
    alone = []
    for cls, mine in CLASS_MATERIALS.items():
        if cls in STRUCTURE:
            continue
        others = [m for o, ms in CLASS_MATERIALS.items() if o not in (cls, *STRUCTURE) for m in ms]
        if not any(_boxes_meet(MATERIALS[a], MATERIALS[b]) for a in mine for b in others):
            alone.append(cls)
    assert alone == []


def test_things_of_one_class_differ_and_fitted_ones_match() -> None:
    scene = "FloorPlan1"
    apples = {tuple(look("Apple", scene, f"Apple|{i}").albedo.round(3)) for i in range(12)}
    assert len(apples) >= 6  # red, green and yellow skins, each its own shade
    cabinets = [look("Cabinet", scene, f"Cabinet|{i}", shared=True) for i in range(6)]
    drawer = look("Drawer", scene, "Drawer|0", shared=True)
    assert len({c.texture for c in cabinets} | {drawer.texture}) == 1  # one kitchen, one finish
    hue = [np.argmax(c.albedo) for c in cabinets]
    assert len(set(hue)) == 1


def test_nothing_shaded_is_as_bright_as_a_lamps_glow() -> None:
    assert ALBEDO_MAX * LIGHT_MAX * 255 < GLOW_MIN
    env = HouseholdEnv()
    env.reset(kitchen_task())
    assert env.world is not None
    r = Renderer()
    for rot in (0, 90, 180, 270):
        for hor in (-30, 0, 30, 60):
            fr = r.render(env.world, Pose(env.world.pose.x, env.world.pose.z, rot, hor))
            assert (fr.rgb.min(2) < GLOW_MIN).all()


def test_a_texture_stays_on_its_surface_as_the_camera_moves(monkeypatch: pytest.MonkeyPatch) -> None:
    # light falls off with distance; the grain does not move
    monkeypatch.setattr(texture_module, "FALLOFF", 0.0)
    wall = box_faces(np.array([-5.0, 0.0, 3.0]), np.array([5.0, 2.5, 3.2]), Look(np.full(3, 0.8), WOOD), 7)
    a, b = Pose(0.0, 0.0, 0, 0), Pose(0.5, -0.75, 0, 0)
    ra = Renderer().rasterise(wall, a)[0]
    rb = Renderer().rasterise(wall, b)[0]
    same, moved = [], []
    for x in np.linspace(-0.6, 0.9, 60):
        for y in (CAMERA_HEIGHT - 0.3, CAMERA_HEIGHT, CAMERA_HEIGHT + 0.2):
            (ua, va, _), (ub, vb, _) = project(a, (x, y, 3.0)), project(b, (x, y, 3.0))
            (uc, vc, _) = project(b, (x + 0.04, y, 3.0))  # four centimetres along: another part of the grain
            pa = int(ra[int(va), int(ua), 0])
            same.append(abs(pa - int(rb[int(vb), int(ub), 0])))
            moved.append(abs(pa - int(rb[int(vc), int(uc), 0])))
    assert np.mean(moved) > 1.5  # there is a grain to see
    # and it is where it was (pixels off by one show a neighbour's)
    assert np.mean(same) < 0.5 * np.mean(moved)


def test_smooth_and_glowing_faces_are_not_textured() -> None:
    kinds = np.array([SMOOTH, EMISSIVE], np.uint8)
    face = np.zeros((300, 300), np.int64)
    face[:, 150:] = 1
    depth = np.full((300, 300), 2.0, np.float32)
    shine = texture_module.brightness(Renderer().cam, Pose(0.0, 0.0, 0, 0), depth, face, kinds)
    assert (shine[:, 150:] == 255).all()  # a glow is drawn as it is
    # smooth: only the fall-off with distance
    assert len(np.unique(shine[:, :150])) == 1 and shine[0, 0] < 255
