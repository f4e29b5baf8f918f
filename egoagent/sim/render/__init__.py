"""The renderer: a floor plan and an episode's world as egocentric RGB, depth and instance frames (numpy + opencv).

One concern a module, from the bottom up: ``colours`` (light, shading, a lamp's glow), ``texture`` (a brightness
per pixel from the world point it shows), ``materials`` (what each class's things are made of), ``boxes`` (the size tables), ``faces`` (the
quads drawn, and the frame and instance ids they live in), ``floor_plan`` (what of a floor plan never changes),
``scene_model`` (the world as it is now), ``raster`` (faces to frames) and ``renderer`` (an episode's world to
frames, with sensor noise). This face hands on what the rest of egoagent uses.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

from egoagent.sim.render.boxes import OBJECT_BOXES, RECEPTACLE_BOXES, object_box, receptacle_box
from egoagent.sim.render.colours import base_colour
from egoagent.sim.render.faces import CEILING, FIRST_THING, FLOOR, STRUCTURE, FaceSet, box_faces
from egoagent.sim.render.floor_plan import GRID, WALL_CABINET_BOTTOM, StaticScene, static_scene
from egoagent.sim.render.materials import look
from egoagent.sim.render.renderer import Frames, Renderer, side_by_side
from egoagent.sim.render.scene_model import SceneModel, build_model

__all__ = [
    "CEILING",
    "FIRST_THING",
    "FLOOR",
    "GRID",
    "OBJECT_BOXES",
    "RECEPTACLE_BOXES",
    "STRUCTURE",
    "WALL_CABINET_BOTTOM",
    "FaceSet",
    "Frames",
    "Renderer",
    "SceneModel",
    "StaticScene",
    "base_colour",
    "box_faces",
    "build_model",
    "look",
    "object_box",
    "receptacle_box",
    "side_by_side",
    "source_digest",
    "static_scene",
]

# Source digests that draw exactly the frames of an earlier one, mapped to it. 783b610a960c is the one-file renderer
# (egoagent/sim/render.py at 3f93f76) that the shipped perception weights were trained on; its split into this
# package rendered byte-identical frames (RGB, depth, instances, boxes) over expert episodes on seven floor plans,
# and so did the package with the reachable-floor distances through egoagent.graphs (005845bd880c). bff4d63b3341
# draws the receptacles egoagent.sim.furnish places (new frames); moving how boxes sit into arrange.py
# (d67de8071696) drew byte-identical frames at 18 poses on seven floor plans, placed receptacles in view. 33df6af1abb0
# draws a lit lamp's shade glowing (new frames wherever a lamp is on; those with every lamp off are unchanged).
# a16c08a650e0 keeps a thing's spot relative to its container (it slides out with a drawer, goes with a carried plate)
# and has openables whose fronts share a plane meet halfway (new frames wherever a drawer is open or drawers abut);
# 7a601637bcd8 draws furniture as tall as the drawers recorded through its top (27 drawers on 20 floor plans);
# 2ae4cc26356d draws a thing inside a shut openable no wider or deeper than the inside (a pan poked out of a wall
# cabinet);
# e4f0b6f64885 draws a drawer whose furniture's face on its front side is far across it facing the furniture's way (16);
# 3ddd90ebd83c also raises furniture under a drawer recorded just above its top.
# a3b4aa1ba432 stands a microwave (or another STANDS_ON receptacle) on no counter on the drawer or cabinet below it
# that reached up through its bottom (FloorPlan25's; new frames where it shows).
# 6c716f490773 draws a sink basin recorded at the floor on no counter (a pedestal sink's foot: six bathrooms) at a
# vanity's height instead of under the floor.
# 49abde4f4bdc puts nothing on a top where another receptacle's box reaches up through it (a fridge over a counter's
# end, a basin sunk in it): new spots for things on such tops.
# 85a0ad2a0947 also draws nothing a shut openable holds (new frames wherever a thing lay in a closed box and
# showed through it).
# 658cbe155d3d draws materials, textures and each floor plan's light instead of a colour per class (new RGB frames;
# depth and instances unchanged); the shipped weights of 2026-12-22 were trained on it.
SAME_FRAMES_AS: dict[str, str] = {
    "38d2abee02d2": "783b610a960c",
    "005845bd880c": "783b610a960c",
    "d67de8071696": "bff4d63b3341",
    "35b49d7cb309": "3ddd90ebd83c",  # a variable renamed in arrange.py
    "a2863e906c2b": "85a0ad2a0947",  # World.enclosed instead of its copy; 3,067 frames of 6 episodes byte-identical
    "b15a98d10620": "658cbe155d3d",  # FaceSet.albedo named, a docstring wrapped; 1,692 frames of 4 episodes byte-identical
}


def source_digest() -> str:
    """A digest of the renderer's modules (this face excluded: it draws nothing), or the earlier digest whose frames
    they draw exactly: frames from another renderer are another distribution."""
    h = hashlib.sha1()
    for path in sorted(Path(__file__).resolve().parent.glob("*.py")):
        if path.name != "__init__.py":
            h.update(path.name.encode() + b"\0" + path.read_bytes())
    digest = h.hexdigest()[:12]
    return SAME_FRAMES_AS.get(digest, digest)
