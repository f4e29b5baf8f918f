"""How things sit in the renderer, and the reachability audit: what a task needs shows ALFRED's 10 pixels within
reach from some reachable pose."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.bench.render_reach import audit_task
from egoagent.sim.camera_visibility import MIN_PIXELS
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.render import WALL_CABINET_BOTTOM, Renderer, static_scene
from egoagent.sim.tasks import sample_task
from tests.sim.conftest import APPLE, COUNTER, KNIFE, PLATE, kitchen_task


def test_a_microwave_sits_on_its_counter_top() -> None:
    st = static_scene("FloorPlan11")  # the microwave is recorded 5 cm below the counter top (0.90 and 0.95 m)
    mw = st.boxes["Microwave|-01.04|+00.90|-01.72"]
    top = st.boxes["CounterTop|-00.68|+00.95|-01.65"].hi[1]
    assert mw.lo[1] == pytest.approx(top)


def test_a_sink_basin_shows_above_its_counter() -> None:
    st = static_scene("FloorPlan25")  # the basin is recorded 13 cm below the counter top
    basin = st.boxes["Sink|-01.84|+00.73|+00.34|SinkBasin"]
    assert basin.hi[1] > st.boxes["CounterTop|-01.56|+00.86|+00.28"].hi[1]


def test_a_wall_cabinet_hangs_below_the_ceiling_with_its_floor_below_the_eye() -> None:
    st = static_scene("FloorPlan16")
    cab = st.boxes["Cabinet|+01.50|+02.48|-01.71"]
    assert cab.lo[1] >= WALL_CABINET_BOTTOM - 1e-9 and cab.lo[1] < 1.576 and cab.hi[1] < 2.6


def test_things_on_one_receptacle_do_not_overlap_and_stay_where_they_are() -> None:
    env = HouseholdEnv(render=True)
    env.reset(kitchen_task())
    assert env.world is not None
    r = Renderer()
    boxes = r.model(env.world).boxes
    foot = {t: (boxes[t][0][[0, 2]], boxes[t][1][[0, 2]]) for t in (APPLE, KNIFE, PLATE)}
    for a in foot:
        for b in foot:
            if a < b:
                inter = np.minimum(foot[a][1], foot[b][1]) - np.maximum(foot[a][0], foot[b][0])
                assert (inter <= 1e-9).any(), f"{a} and {b} overlap on {COUNTER}"
    knife_before = boxes[KNIFE][0].copy()
    env.world._move(PLATE, None)  # the plate leaves (as if picked up), then is put back
    env.world.held = PLATE
    env.world.version += 1
    assert np.allclose(r.model(env.world).boxes[KNIFE][0], knife_before)
    env.world.held = None
    env.world._move(PLATE, COUNTER)
    env.world.version += 1
    after = r.model(env.world).boxes
    assert np.allclose(after[KNIFE][0], knife_before)
    inter = np.minimum(after[PLATE][1], after[KNIFE][1]) - np.maximum(after[PLATE][0], after[KNIFE][0])
    assert (inter[[0, 2]] <= 1e-9).any()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("scene", "task_type", "seed"),
    [
        ("FloorPlan222", "pick_and_place_simple", 1004),  # a key chain beside a laptop on a side table
        ("FloorPlan11", "pick_heat_then_place_in_recep", 1005),  # a potato in a microwave on a counter
    ],
)
def test_what_a_task_needs_can_be_seen_within_reach(scene: str, task_type: str, seed: int) -> None:
    roles = audit_task(sample_task(scene, task_type, seed))
    assert roles, "the audit found nothing the goal needs"
    low = {r.name: r.score() for r in roles if r.score() < MIN_PIXELS}
    assert not low, f"never shows {MIN_PIXELS} pixels within reach: {low}"
