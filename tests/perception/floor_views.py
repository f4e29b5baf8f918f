"""Every view of a floor plan's things of a kind, with their state set: the checks of the perception rules that
read a state from the frames (a lamp's light, an open receptacle's hollow) on the development floor plans."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

from egoagent.sim.api import Pose
from egoagent.sim.geometry import GRID, geometry
from egoagent.sim.render import Frames, Renderer
from egoagent.sim.world import Thing, World

MIN_PIXELS = 10  # ALFRED's visibility threshold


def views(
    name: str, select: Callable[[Thing], bool], set_state: Callable[[Thing], None], stride: int
) -> Iterator[tuple[Pose, Frames, list[tuple[Thing, np.ndarray]]]]:
    """The frames from every ``stride``-th reachable cell of floor plan ``name``, four headings and horizons 0, 30
    and 60, in an empty world whose things ``select`` keeps have had ``set_state`` applied; with each frame the
    kept things it shows by at least ``MIN_PIXELS`` and their masks."""
    geo = geometry(name)
    world = World(geo, {"objects": []}, Pose(0.0, 0.0, 0, 30))
    things = [t for t in world.things.values() if select(t)]
    assert things, name
    for t in things:
        set_state(t)
    world.version += 1
    renderer = Renderer()
    for cx, cz in sorted(geo.main)[::stride]:
        for rot in (0, 90, 180, 270):
            for hor in (0, 30, 60):
                pose = Pose(cx * GRID, cz * GRID, rot, hor)
                fr = renderer.render(world, pose)
                seen = [(t, fr.instance == (fr.ids_of(t.id) or -1)) for t in things]
                seen = [(t, m) for t, m in seen if m.sum() >= MIN_PIXELS]
                if seen:
                    yield pose, fr, seen
