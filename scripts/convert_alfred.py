"""Convert ALFRED's constants and floor-plan layouts (alfworld 0.4.2 wheel, MIT) into egoagent's data files.

Run once: ``python scripts/convert_alfred.py [ALFWORLD_DIR]`` (default ``/tmp/alfw/x/alfworld``, the unpacked wheel;
get it with ``pip download --no-deps alfworld==0.4.2``). Writes ``egoagent/data/alfred_constants.json`` and one
``egoagent/data/scenes/FloorPlanN.json`` per floor plan.
"""

from __future__ import annotations

import json
import runpy
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
DATA = REPO / "egoagent" / "data"
PROVENANCE = {
    "source": "alfworld==0.4.2 wheel (https://pypi.org/project/alfworld/0.4.2/), from ALFRED (Shridhar et al. 2020)",
    "licence": "MIT License, Copyright (c) 2020 Mohit Shridhar and others",
}
SLICERS = ["ButterKnife", "Knife"]  # what ALFRED's SliceObject accepts in hand
EXTRA_TOGGLEABLE = [
    "Faucet",
    "Microwave",
]  # AI2-THOR toggles these too; ALFRED's cleaning and heating use them


def _unsliced(names: set[str] | list[str]) -> list[str]:
    return sorted(n for n in names if not n.endswith("Sliced"))


def _sliced(names: set[str] | list[str]) -> list[str]:
    return sorted(n for n in names if n.endswith("Sliced"))


def constants(alfworld: Path) -> dict:
    """The vocabulary facts of ``alfworld/gen/constants.py``, as plain JSON."""
    c = runpy.run_path(str(alfworld / "gen" / "constants.py"))
    recep_objects = {r: _unsliced(objs) for r, objs in sorted(c["VAL_RECEPTACLE_OBJECTS"].items())}
    pickupable = sorted({o for objs in recep_objects.values() for o in objs})
    action = c["VAL_ACTION_OBJECTS"]
    scene_types = {room: [min(r), max(r)] for room, r in c["SCENE_TYPE"].items()}
    return {
        **PROVENANCE,
        "derived": {
            "pickupable": "every object class some receptacle accepts (union of VAL_RECEPTACLE_OBJECTS)",
            "toggleable": "VAL_ACTION_OBJECTS['Toggleable'] plus Faucet and Microwave",
            "slicers": "the knives ALFRED's SliceObject accepts",
            "sliced classes": "kept apart: the *_sliced keys hold ALFRED's rules for <Class>Sliced pieces, which "
            "slicing spawns; the other keys list whole objects only",
        },
        "object_classes": sorted(c["OBJECTS"]),
        "receptacle_classes": sorted(c["RECEPTACLES"]),
        "movable_receptacles": sorted(c["MOVABLE_RECEPTACLES"]),
        "openable": sorted(c["OPENABLE_CLASS_LIST"]),
        "receptacle_objects": recep_objects,
        "pickupable": pickupable,
        "toggleable": sorted(set(action["Toggleable"]) | set(EXTRA_TOGGLEABLE)),
        "sliceable": _unsliced(action["Sliceable"]),
        "heatable": _unsliced(action["Heatable"]),
        "coolable": _unsliced(action["Coolable"]),
        "cleanable": _unsliced(action["Cleanable"]),
        "receptacle_objects_sliced": {
            r: _sliced(objs) for r, objs in sorted(c["VAL_RECEPTACLE_OBJECTS"].items()) if _sliced(objs)
        },
        "heatable_sliced": _sliced(action["Heatable"]),
        "coolable_sliced": _sliced(action["Coolable"]),
        "cleanable_sliced": _sliced(action["Cleanable"]),
        "slicers": SLICERS,
        "goals_valid": {g: sorted(rooms) for g, rooms in c["GOALS_VALID"].items()},
        "scene_types": scene_types,
        "train_scenes": sorted(c["TRAIN_SCENE_NUMBERS"]),
        "test_scenes": sorted(c["TEST_SCENE_NUMBERS"]),
        "horizon_step": c["AGENT_HORIZON_ADJ"],
        "step_size": c["AGENT_STEP_SIZE"],
        "visibility_distance": c["VISIBILITY_DISTANCE"],
        "max_episode_length": c["MAX_EPISODE_LENGTH"],
        "screen_size": [c["SCREEN_WIDTH"], c["SCREEN_HEIGHT"]],
    }


def room_of(number: int, scene_types: dict) -> str:
    return next(room for room, (lo, hi) in scene_types.items() if lo <= number <= hi)


def scene(alfworld: Path, number: int, scene_types: dict) -> dict:
    """One floor plan: reachable grid positions, receptacles with their interaction poses, object classes present."""
    base = alfworld / "gen" / "layouts" / f"FloorPlan{number}"
    grid = np.load(f"{base}-layout.npy")
    recs = json.loads(Path(f"{base}-openable.json").read_text())
    objects = json.loads(Path(f"{base}-objects.json").read_text())
    receptacles = []
    for rid, pose in sorted(recs.items()):
        parts = rid.split("|")
        cls = parts[4] if len(parts) > 4 else parts[0]  # Sink|x|y|z|SinkBasin is the basin
        x, y, z = (float(v) for v in parts[1:4])
        receptacles.append(
            {
                "id": rid,
                "class": cls,
                "pos": [x, y, z],
                "pose": [float(pose[0]), float(pose[1]), int(pose[2]), int(pose[3])],
            }
        )
    return {
        "name": f"FloorPlan{number}",
        "room": room_of(number, scene_types),
        "reachable": [[float(x), float(z)] for x, z in grid.tolist()],
        "receptacles": receptacles,
        "objects": sorted(set(objects)),
    }


def main(argv: list[str]) -> None:
    alfworld = Path(argv[1]) if len(argv) > 1 else Path("/tmp/alfw/x/alfworld")
    consts = constants(alfworld)
    (DATA / "alfred_constants.json").write_text(json.dumps(consts, indent=1) + "\n")
    out = DATA / "scenes"
    out.mkdir(parents=True, exist_ok=True)
    numbers = [n for lo, hi in consts["scene_types"].values() for n in range(lo, hi + 1)]
    for n in numbers:
        doc = scene(alfworld, n, consts["scene_types"])
        (out / f"FloorPlan{n}.json").write_text(json.dumps(doc, separators=(",", ":")) + "\n")
    print(f"wrote {DATA / 'alfred_constants.json'} and {len(numbers)} scenes under {out}")


if __name__ == "__main__":
    main(sys.argv)
