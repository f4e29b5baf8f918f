"""The 120 ALFRED floor plans: list them and load one (reachable grid, receptacles with interaction poses, classes).

A floor plan's receptacles are those ALFRED's layout data positions, then one of each further receptacle class its
object list names, placed by ``egoagent.sim.furnish`` (their ids are ``Scene.placed``).
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

from egoagent.errors import UserError
from egoagent.sim import vocab
from egoagent.sim.api import Pose, Receptacle
from egoagent.sim.furnish import furnish

SCENE_DIR = Path(__file__).resolve().parent.parent / "data" / "scenes"


@dataclass(frozen=True)
class Scene:
    """One floor plan as converted from ALFRED's layout data."""

    name: str
    room: str
    reachable: tuple[tuple[float, float], ...]
    receptacles: tuple[Receptacle, ...]
    object_classes: frozenset[str]
    placed: frozenset[str] = (
        frozenset()
    )  # ids of the receptacles egoagent.sim.furnish placed (not in ALFRED's data)

    def receptacle(self, rid: str) -> Receptacle:
        for r in self.receptacles:
            if r.id == rid:
                return r
        raise UserError(
            f"{self.name} has no receptacle {rid!r}", "see `egoagent scenes show " + self.name + "`"
        )

    def receptacle_classes(self) -> frozenset[str]:
        return frozenset(r.cls for r in self.receptacles)


def list_scenes() -> list[str]:
    """The names of all floor plans, in ALFRED's order (kitchens, living rooms, bedrooms, bathrooms)."""
    return [f"FloorPlan{n}" for lo, hi in vocab.SCENE_RANGES.values() for n in range(lo, hi + 1)]


@functools.cache
def load_scene(name: str) -> Scene:
    """Load a floor plan by name (``FloorPlan1``; a bare number is accepted too)."""
    key = f"FloorPlan{name}" if str(name).isdigit() else str(name)
    path = SCENE_DIR / f"{key}.json"
    if key not in _scene_names() or not path.exists():
        raise UserError(
            f"unknown scene {name!r}",
            "use FloorPlan1-30 (kitchens), FloorPlan201-230 (living rooms), FloorPlan301-330 (bedrooms) or "
            "FloorPlan401-430 (bathrooms); `egoagent scenes list` prints them",
        )
    doc = json.loads(path.read_text())
    recs = tuple(
        Receptacle(
            id=r["id"],
            cls=r["class"],
            position=(r["pos"][0], r["pos"][1], r["pos"][2]),
            pose=Pose(r["pose"][0], r["pose"][1], int(r["pose"][2]) % 360, int(r["pose"][3])),
            openable=r["class"] in vocab.OPENABLE,
        )
        for r in doc["receptacles"]
    )
    reachable = tuple((p[0], p[1]) for p in doc["reachable"])
    added = furnish(doc["name"], reachable, recs, doc["objects"])
    return Scene(
        name=doc["name"],
        room=doc["room"],
        reachable=reachable,
        receptacles=recs + added,
        object_classes=frozenset(doc["objects"]),
        placed=frozenset(r.id for r in added),
    )


@functools.lru_cache(maxsize=1)
def _scene_names() -> frozenset[str]:
    return frozenset(list_scenes())
