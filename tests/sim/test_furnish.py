"""The receptacles egoagent.sim.furnish places where ALFRED's object list names a class its layout data lacks: one of
each, reachable, visible through the renderer from its interaction pose, clear of the reachable grid and of the other
receptacles, deterministic, and empty at the start of a generated task."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from egoagent.sim.api import Pose
from egoagent.sim.camera_visibility import MIN_PIXELS
from egoagent.sim.furnish import furnish, missing_classes
from egoagent.sim.geometry import cell, geometry
from egoagent.sim.render import Renderer, static_scene
from egoagent.sim.render.arrange import HOSTS, INNER, SURFACES, _over
from egoagent.sim.scenes import SCENE_DIR, Receptacle, list_scenes, load_scene
from egoagent.sim.tasks import task_from_params
from egoagent.sim.world import World

REACH = 1.5  # ALFRED's visibility distance


def _shows(name: str, rec: Receptacle) -> int:
    """Instance pixels of ``rec`` in the frame from its own interaction pose (an empty world of the floor plan)."""
    world = World(geometry(name), {"objects": []}, Pose(0.0, 0.0, 0, 30))
    frames = Renderer().render(world, rec.pose)
    return frames.pixel_counts().get(frames.ids_of(rec.id) or -1, 0)


def _check_placed(name: str, rec: Receptacle) -> None:
    geo = geometry(name)
    assert cell(rec.pose.x, rec.pose.z) in geo.main, f"{rec.id}: its pose is off the main reachable component"
    dist = math.hypot(rec.position[0] - rec.pose.x, rec.position[2] - rec.pose.z)
    assert dist <= REACH, f"{rec.id}: {dist:.2f} m from its pose, beyond ALFRED's reach"
    assert rec.id in {rid for rid, _, _ in geo.seen(rec.pose)}, (
        f"{rec.id}: the rule does not see it from its pose"
    )
    px = _shows(name, rec)
    assert px >= MIN_PIXELS, f"{rec.id}: {px} pixels from its pose"


def test_every_floor_plan_whose_list_names_a_coffee_machine_has_one_reachable_and_visible() -> None:
    plans = [n for n in list_scenes() if "CoffeeMachine" in load_scene(n).object_classes]
    assert len(plans) == 30  # every kitchen
    for name in plans:
        machines = [r for r in load_scene(name).receptacles if r.cls == "CoffeeMachine"]
        assert len(machines) == 1, name
        _check_placed(name, machines[0])
        st = static_scene(name)
        assert st.boxes[machines[0].id].on is not None, f"{name}: the coffee machine stands on no surface"


@pytest.mark.slow
def test_every_class_a_list_names_is_placed_reachable_visible_and_clear() -> None:
    for name in list_scenes():
        scene = load_scene(name)
        data = [r for r in scene.receptacles if r.id not in scene.placed]
        placed = [r for r in scene.receptacles if r.id in scene.placed]
        assert sorted(r.cls for r in placed) == missing_classes(scene.object_classes, data), name
        assert not missing_classes(scene.object_classes, scene.receptacles), name
        st = static_scene(name)
        reach = {cell(x, z) for x, z in scene.reachable}
        for r in placed:
            _check_placed(name, r)
            lo, hi = st.boxes[r.id].lo, st.boxes[r.id].hi
            corners = {
                cell(float(x), float(z))
                for x in (lo[0] + 0.01, hi[0] - 0.01)
                for z in (lo[2] + 0.01, hi[2] - 0.01)
            }
            assert not corners & reach, f"{r.id} stands on the reachable grid"
            for other in scene.receptacles:
                inside = (r.cls in INNER and other.cls in HOSTS) or (
                    r.cls == "SinkBasin" and other.cls in SURFACES
                )
                if other.id == r.id or (inside and _over(st.boxes[r.id], st.boxes[other.id])):
                    continue  # itself, or the furniture a drawer or basin is in (as ALFRED's are in counters)
                olo, ohi = st.boxes[other.id].lo, st.boxes[other.id].hi
                inter = np.minimum(hi, ohi) - np.maximum(lo, olo)
                assert (inter <= 1e-6).any(), f"{r.id} runs into {other.id}"


def test_the_placement_is_deterministic() -> None:
    doc = json.loads((SCENE_DIR / "FloorPlan1.json").read_text())
    scene = load_scene("FloorPlan1")
    data = tuple(r for r in scene.receptacles if r.id not in scene.placed)
    reachable = tuple((p[0], p[1]) for p in doc["reachable"])
    once = furnish("FloorPlan1", reachable, data, doc["objects"])
    assert once == furnish("FloorPlan1", reachable, data, doc["objects"])
    assert once == tuple(r for r in scene.receptacles if r.id in scene.placed)
    # seeded by floor plan and class (string seeds do not depend on PYTHONHASHSEED): the same in every process
    assert [r.id for r in once] == [
        "CoffeeMachine|+00.27|+00.95|-02.60",
        "StoveBurner|-01.99|+00.95|-01.03",
        "Toaster|+00.62|+00.95|-02.65",
        "GarbageCan|+00.00|+00.00|-00.92",
    ]


def test_a_placed_receptacle_starts_empty_and_a_task_can_name_it() -> None:
    scene = load_scene("FloorPlan1")
    machine = next(r for r in scene.receptacles if r.cls == "CoffeeMachine")
    task = task_from_params(
        "FloorPlan1",
        "pick_clean_then_place_in_recep",
        {"object_target": "Mug", "parent_target": "CoffeeMachine"},
        7,
    )
    assert task.expert_path_length is not None
    assert not {o["parent"] for o in task.world["objects"]} & scene.placed
    assert machine.id in scene.placed
