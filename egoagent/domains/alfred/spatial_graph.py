"""The semantic spatial graph: the agent's memory of where it can stand and what it saw from where.

Nodes are poses on the 0.25 m grid (cell, heading, horizon); edges are the primitive movements between them. The
graph grows from the free floor the agent perceives (``Observation.navigable``) and the poses it visits; each node
keeps the objects seen from it. Unvisited free cells away from everything visited are the frontier that
exploration reaches. Navigation is breadth-first search over known free cells, so the skill layer can expand an
abstract ``move`` into MoveAhead/Rotate/Look primitives.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from egoagent import graphs
from egoagent.sim.api import Pose

Cell = tuple[int, int]  # grid indices: round(x / 0.25), round(z / 0.25)
NavState = tuple[int, int, int]  # cell x, cell z, heading in degrees
GRID = 0.25
# Heading -> the cell offset of one MoveAhead (AI2-THOR: 0 faces +z, 90 faces +x).
AHEAD: dict[int, Cell] = {0: (0, 1), 90: (1, 0), 180: (0, -1), 270: (-1, 0)}


def cell_of(x: float, z: float) -> Cell:
    return (round(x / GRID), round(z / GRID))


def pose_cell(p: Pose) -> Cell:
    return cell_of(p.x, p.z)


@dataclass(frozen=True)
class PoseKey:
    """A hashable pose: cell, heading, horizon (what a planning location stands for)."""

    cx: int
    cz: int
    rotation: int
    horizon: int

    @classmethod
    def of(cls, p: Pose) -> PoseKey:
        return cls(*pose_cell(p), int(p.rotation) % 360, int(p.horizon))

    @property
    def cell(self) -> Cell:
        return (self.cx, self.cz)

    def pose(self) -> Pose:
        return Pose(self.cx * GRID, self.cz * GRID, self.rotation, self.horizon)


@dataclass
class SpatialGraph:
    """Known free cells, blocked moves, visited cells and, per pose, the objects seen from it."""

    horizon_step: int = 15
    free: set[Cell] = field(default_factory=set)
    visited: set[Cell] = field(default_factory=set)
    # the step the agent last stood on each visited cell
    last_stood: dict[Cell, int] = field(default_factory=dict)
    blocked: set[tuple[Cell, Cell]] = field(default_factory=set)  # moves that failed
    seen_from: dict[PoseKey, set[str]] = field(default_factory=dict)

    def observe(
        self,
        pose: Pose,
        navigable: Iterable[tuple[float, float]],
        object_ids: Iterable[str],
        blocked: Iterable[tuple[float, float]] = (),
        step: int = 0,
    ) -> None:
        """Fold one view in: its free cells, and (perceived from frames) the cells now seen not to be free, which
        an earlier view may have taken for free (floor hidden under the view's lower edge)."""
        here = pose_cell(pose)
        self.free.add(here)
        self.visited.add(here)
        self.last_stood[here] = step
        self.free.update(cell_of(x, z) for x, z in navigable)
        self.free.difference_update({cell_of(x, z) for x, z in blocked} - self.visited)
        ids = set(object_ids)
        if ids:
            self.seen_from.setdefault(PoseKey.of(pose), set()).update(ids)

    def mark_blocked(self, pose: Pose) -> None:
        """A MoveAhead from ``pose`` failed: never plan that move again, nor (until the free floor is seen there
        again) any other move into that cell, unless the agent has stood in it."""
        c = pose_cell(pose)
        d = AHEAD[int(pose.rotation) % 360]
        nxt = (c[0] + d[0], c[1] + d[1])
        self.blocked.add((c, nxt))
        if nxt not in self.visited:
            self.free.discard(nxt)

    def neighbours(self, s: NavState) -> Iterable[tuple[str, NavState]]:
        cx, cz, rot = s
        d = AHEAD[rot]
        ahead = (cx + d[0], cz + d[1])
        if ahead in self.free and ((cx, cz), ahead) not in self.blocked:
            yield "MoveAhead", (ahead[0], ahead[1], rot)
        yield "RotateLeft", (cx, cz, (rot - 90) % 360)
        yield "RotateRight", (cx, cz, (rot + 90) % 360)

    def distances_from(self, start: Pose) -> dict[Cell, int]:
        """Primitive-step distance (moves and turns) from ``start`` to every reachable known cell."""
        s0: NavState = (*pose_cell(start), int(start.rotation) % 360)
        best: dict[Cell, int] = {}
        # found in order of distance, so a cell's first pose is its nearest
        for (cx, cz, _rot), d in graphs.distances(
            [s0], lambda s: (n for _a, n in self.neighbours(s))
        ).items():
            best.setdefault((cx, cz), d)
        return best

    def path(self, start: Pose, goal: PoseKey | Cell) -> list[str] | None:
        """Primitive actions from ``start`` to a pose (cell, heading and horizon) or to a cell (any heading)."""
        s0: NavState = (*pose_cell(start), int(start.rotation) % 360)
        if isinstance(goal, PoseKey):
            target_cell, target_rot = goal.cell, goal.rotation
        else:
            target_cell, target_rot = goal, None

        def is_goal(s: NavState) -> bool:
            return (s[0], s[1]) == target_cell and (target_rot is None or s[2] == target_rot)

        actions = graphs.path(s0, self.neighbours, is_goal)
        if actions is None:
            return None
        if isinstance(goal, PoseKey):
            actions += self.horizon_actions(int(start.horizon), goal.horizon)
        return actions

    def horizon_actions(self, have: int, want: int) -> list[str]:
        steps = (want - have) // self.horizon_step
        return ["LookDown"] * steps if steps > 0 else ["LookUp"] * (-steps)

    def frontier(self, spacing: float) -> list[Cell]:
        """Free cells not visited and at least ``spacing`` metres from every visited cell."""
        r2 = (spacing / GRID) ** 2
        visited = list(self.visited)
        out = []
        for c in self.free - self.visited:
            if all((c[0] - v[0]) ** 2 + (c[1] - v[1]) ** 2 >= r2 for v in visited):
                out.append(c)
        return sorted(out)
