"""Free floor from a class map and the floor plane (``egoagent.perception.learned.floor_plane``): on a synthetic
frame whose cells are known, and on rendered frames against the floor plan's reachable grid."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.perception.gt_frames import floor_cells
from egoagent.perception.learned.classes import INDEX, class_map
from egoagent.perception.learned.floor_plane import GRID, _plane_hits, plane_floor_cells
from egoagent.sim.api import Pose
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.render import Renderer
from tests.sim.conftest import kitchen_task

SIZE = 150


def _synthetic(pose: Pose, blocked: set[tuple[int, int]], far: float = 2.2) -> tuple[np.ndarray, np.ndarray]:
    """A class map and depth of a room whose floor ends ``far`` metres ahead (a wall), with a low box filling each
    ``blocked`` cell: every ray meeting the floor in a blocked cell is stopped there by the box."""
    t, dx, dz = _plane_hits(SIZE, int(pose.rotation), int(pose.horizon))
    cell = np.stack([np.round((pose.x + dx) / GRID), np.round((pose.z + dz) / GRID)], -1).astype(int)
    labels = np.full((SIZE, SIZE), INDEX["Wall"], dtype=np.uint8)
    depth = np.full((SIZE, SIZE), 4.0, dtype=np.float32)
    room = np.isfinite(t) & (np.abs(pose.z + dz - pose.z) < far)
    labels[room] = INDEX["Floor"]
    depth[room] = t[room]
    for c in blocked:
        hit = room & (cell[..., 0] == c[0]) & (cell[..., 1] == c[1])
        labels[hit] = INDEX["Furniture"]
        depth[hit] = t[hit] * 0.97  # the box's top, a little in front of the floor point behind it
    return labels, depth


def test_floor_cells_follow_the_class_map_not_the_depth() -> None:
    pose = Pose(0.0, 0.0, 0, 30)
    labels, depth = _synthetic(pose, {(0, 5)})
    free, blind, obstacles = plane_floor_cells(pose, labels, depth)
    assert {(0, 4), (0, 6), (1, 5), (-1, 5)} <= free  # seen floor around the box
    assert (0, 5) not in free and (0, 5) in obstacles  # the box's cell: its floor is hidden by the box
    assert (0, 1) in blind and (0, 1) in free  # under the view's lower edge, on the line to seen floor
    assert all(c[1] * GRID < 2.2 + GRID for c in free)  # nothing beyond the wall
    # depth that is wrong everywhere changes neither the free floor nor the box's cell
    noisy = depth * np.random.default_rng(0).uniform(0.5, 1.5, depth.shape).astype(np.float32)
    free2, _, obstacles2 = plane_floor_cells(pose, labels, noisy)
    assert free2 == free and (0, 5) in obstacles2


def test_a_cell_hidden_behind_something_nearer_is_neither_free_nor_an_obstacle() -> None:
    pose = Pose(0.0, 0.0, 0, 30)
    labels, depth = _synthetic(pose, {(0, 5)})
    t, dx, dz = _plane_hits(SIZE, 0, 30)
    # a tall thing in cell (0, 5) hides what is behind it: the pixels aimed at (0, 6) see it, at half their depth
    behind = np.isfinite(t) & (np.round(dz / GRID) == 6) & (np.abs(np.round(dx / GRID)) == 0)
    labels[behind] = INDEX["Fridge"]
    depth[behind] = t[behind] * 0.5
    free, _, obstacles = plane_floor_cells(pose, labels, depth)
    assert (0, 6) not in free and (0, 6) not in obstacles


@pytest.fixture(scope="module")
def rendered() -> list[tuple[Pose, np.ndarray, np.ndarray, np.ndarray, frozenset]]:
    env = HouseholdEnv()
    env.reset(kitchen_task())
    w = env.world
    reach = frozenset(w.geo.cells)
    renderer = Renderer()
    out = []
    for c in sorted(reach)[::9][:12]:
        for rot, hor in ((0, 30), (90, 30), (180, 45), (270, 0)):
            pose = Pose(c[0] * GRID, c[1] * GRID, rot, hor)
            fr = renderer.render(w, pose)
            out.append(
                (pose, class_map(fr.instance, fr.classes)[::2, ::2], fr.depth[::2, ::2], fr.depth, reach)
            )
    return out


def test_on_rendered_frames_the_seen_free_floor_is_reachable_and_as_much_as_from_depth(rendered) -> None:  # noqa: ANN001
    seen_plane = seen_depth = 0
    for pose, labels, depth, full_depth, reach in rendered:
        free, blind, _ = plane_floor_cells(pose, labels, depth)
        assert free - blind <= reach, pose
        f, b, _ = floor_cells(pose, full_depth)
        seen_plane += len(free - blind)
        seen_depth += len(f - b)
    assert seen_plane >= 0.9 * seen_depth > 0
