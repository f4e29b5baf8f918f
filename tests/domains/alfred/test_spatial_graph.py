"""The spatial graph: free space from perception, BFS navigation, blocked moves, frontier."""

from __future__ import annotations

from egoagent.domains.alfred.spatial_graph import PoseKey, SpatialGraph, cell_of
from egoagent.sim.api import Pose


def corridor(n: int) -> SpatialGraph:
    g = SpatialGraph()
    g.observe(Pose(0.0, 0.0, 0, 0), [(0.0, 0.25 * i) for i in range(n)], [])
    return g


def test_path_moves_ahead_then_turns_and_tilts() -> None:
    g = corridor(5)
    path = g.path(Pose(0.0, 0.0, 0, 0), PoseKey(0, 4, 90, 30))
    assert path == ["MoveAhead"] * 4 + ["RotateRight", "LookDown", "LookDown"]


def test_path_turns_around_when_facing_away() -> None:
    g = corridor(3)
    path = g.path(Pose(0.0, 0.0, 180, 0), (0, 2))
    assert path is not None and path.count("MoveAhead") == 2 and len(path) == 4


def test_blocked_move_is_avoided_and_unknown_cells_unreachable() -> None:
    g = corridor(3)
    g.mark_blocked(Pose(0.0, 0.25, 0, 0))
    assert g.path(Pose(0.0, 0.0, 0, 0), (0, 2)) is None
    assert g.path(Pose(0.0, 0.0, 0, 0), (5, 5)) is None


def test_frontier_keeps_cells_away_from_visited_ones() -> None:
    g = corridor(9)  # cells (0,0)..(0,8); only (0,0) visited
    assert g.frontier(1.0) == [(0, 4), (0, 5), (0, 6), (0, 7), (0, 8)]
    g.observe(Pose(0.0, 1.5, 0, 0), [], [])
    assert g.frontier(1.0) == []  # (0,6) now visited, the rest within 1 m of it or of (0,0)


def test_distances_count_turns() -> None:
    g = corridor(3)
    d = g.distances_from(Pose(0.0, 0.0, 180, 0))
    assert d[cell_of(0.0, 0.0)] == 0 and d[(0, 1)] == 3  # two turns, one move


def test_cells_seen_blocked_are_taken_back_unless_stood_in() -> None:
    g = corridor(4)
    g.observe(Pose(0.0, 0.25, 0, 0), [], [], blocked=[(0.0, 0.25), (0.0, 0.5)])
    assert (0, 2) not in g.free and (0, 1) in g.free  # (0,1) the agent stands in
    assert g.path(Pose(0.0, 0.25, 0, 0), (0, 3)) is None
