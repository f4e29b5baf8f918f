"""Materials: what each thing is made of, so that its looks say what it is only as much as a real one's do.

A material is a texture (``texture``: wood grain, brushed metal, weave, speckle, tiles, print, or smooth) and a range
of colours in HSV. Each class has the materials its things have in homes, shared between classes the way real ones
are: red skins for apples and tomatoes, white ceramic for mugs, bowls, plates, sinks and toilets, steel for pans,
fridges and cutlery, wood for cabinets, tables and floors. No colour belongs to one class.

An object draws its material and its colour from its own id and the floor plan; the receptacles, fixtures and
structure of one floor plan share theirs per class (a kitchen's cabinets and drawers match, as fitted ones do) and
vary a little in brightness per instance. All of it is a deterministic hash, so frames repeat exactly.
"""

from __future__ import annotations

import colorsys
import functools
from typing import NamedTuple

import numpy as np

from egoagent.sim.render.colours import hash01
from egoagent.sim.render.texture import FABRIC, METAL, PRINT, SMOOTH, SPECKLE, TILE, WOOD

ALBEDO_MAX = 0.92  # no channel of a material's colour is brighter (see colours.GLOW: nothing shaded may glow)

# name: (texture, hue range, saturation range, value range); a hue range may run past 1 (it wraps)
MATERIALS: dict[str, tuple[int, tuple[float, float], tuple[float, float], tuple[float, float]]] = {
    "wood_light": (WOOD, (0.08, 0.11), (0.28, 0.50), (0.68, 0.88)),
    "wood_mid": (WOOD, (0.06, 0.09), (0.45, 0.65), (0.45, 0.65)),
    "wood_dark": (WOOD, (0.03, 0.07), (0.50, 0.70), (0.22, 0.40)),
    "paint_white": (SMOOTH, (0.0, 1.0), (0.0, 0.06), (0.82, 0.92)),
    "paint_grey": (SMOOTH, (0.0, 1.0), (0.0, 0.08), (0.35, 0.65)),
    "paint_pale": (SMOOTH, (0.0, 1.0), (0.08, 0.25), (0.70, 0.90)),
    "paint_colour": (SMOOTH, (0.0, 1.0), (0.25, 0.55), (0.45, 0.80)),
    "steel": (METAL, (0.55, 0.62), (0.0, 0.08), (0.55, 0.80)),
    "dark_metal": (METAL, (0.0, 1.0), (0.0, 0.10), (0.15, 0.32)),
    "brass": (METAL, (0.11, 0.14), (0.45, 0.65), (0.55, 0.75)),
    "ceramic_white": (SMOOTH, (0.08, 0.15), (0.0, 0.06), (0.85, 0.92)),
    "ceramic_colour": (SMOOTH, (0.0, 1.0), (0.35, 0.70), (0.50, 0.85)),
    "glass": (SMOOTH, (0.42, 0.55), (0.08, 0.22), (0.60, 0.82)),
    "dark_glass": (SMOOTH, (0.25, 0.40), (0.40, 0.70), (0.18, 0.35)),
    "mirror": (SMOOTH, (0.55, 0.62), (0.0, 0.05), (0.65, 0.85)),
    "plastic": (SMOOTH, (0.0, 1.0), (0.50, 0.85), (0.45, 0.90)),
    "black_plastic": (SMOOTH, (0.0, 1.0), (0.0, 0.10), (0.08, 0.22)),
    "rubber": (SPECKLE, (1.0, 1.1), (0.60, 0.90), (0.55, 0.80)),
    "leather": (SMOOTH, (0.04, 0.09), (0.40, 0.70), (0.18, 0.50)),
    "fabric": (FABRIC, (0.0, 1.0), (0.15, 0.55), (0.35, 0.80)),
    "fabric_white": (FABRIC, (0.05, 0.15), (0.0, 0.08), (0.80, 0.92)),
    "wicker": (FABRIC, (0.08, 0.12), (0.35, 0.55), (0.50, 0.75)),
    "stone_light": (SPECKLE, (0.05, 0.12), (0.0, 0.15), (0.65, 0.88)),
    "stone_dark": (SPECKLE, (0.0, 1.0), (0.0, 0.12), (0.18, 0.40)),
    "tiles": (TILE, (0.0, 1.0), (0.0, 0.18), (0.55, 0.90)),
    "skin_red": (SPECKLE, (0.97, 1.02), (0.70, 0.90), (0.50, 0.80)),
    "skin_green": (SPECKLE, (0.20, 0.30), (0.55, 0.80), (0.45, 0.75)),
    "skin_yellow": (SPECKLE, (0.11, 0.16), (0.60, 0.85), (0.70, 0.90)),
    "skin_brown": (SPECKLE, (0.06, 0.10), (0.40, 0.65), (0.40, 0.70)),
    "leaf": (SPECKLE, (0.22, 0.33), (0.45, 0.75), (0.40, 0.80)),
    "eggshell": (SMOOTH, (0.07, 0.11), (0.08, 0.35), (0.78, 0.92)),
    "flesh_pale": (SPECKLE, (0.10, 0.16), (0.15, 0.40), (0.75, 0.92)),
    "flesh_red": (SPECKLE, (0.98, 1.02), (0.60, 0.85), (0.60, 0.85)),
    "crumb": (SPECKLE, (0.09, 0.12), (0.25, 0.45), (0.70, 0.88)),
    "sponge": (SPECKLE, (0.0, 1.0), (0.45, 0.80), (0.55, 0.90)),
    "wax": (SMOOTH, (0.0, 1.0), (0.05, 0.30), (0.75, 0.92)),
    "cardboard": (SMOOTH, (0.07, 0.10), (0.35, 0.50), (0.50, 0.75)),
    "paper": (SMOOTH, (0.10, 0.15), (0.0, 0.12), (0.80, 0.92)),
    "print": (PRINT, (0.0, 1.0), (0.10, 0.60), (0.40, 0.85)),
}

_WOODS = ("wood_light", "wood_mid", "wood_dark")
_FITTED = (
    *_WOODS,
    "paint_white",
    "paint_grey",
    "paint_pale",
)  # fitted furniture: cabinets, drawers, dressers
_TABLES = (*_WOODS, "paint_white", "glass", "stone_dark")
_CUTLERY = ("steel", "steel", "black_plastic")
_GADGET = ("black_plastic", "steel", "dark_metal", "plastic")

# the materials of each class's things (a repeat makes a material likelier)
CLASS_MATERIALS: dict[str, tuple[str, ...]] = {
    # structure
    "Floor": (*_WOODS, "tiles", "stone_light", "tiles"),
    "Wall": ("paint_white", "paint_pale", "paint_grey", "paint_pale"),
    "Ceiling": ("paint_white",),
    "Furniture": _FITTED,
    # food
    "Apple": ("skin_red", "skin_red", "skin_green", "skin_yellow"),
    "AppleSliced": ("flesh_pale",),
    "Tomato": ("skin_red",),
    "TomatoSliced": ("flesh_red",),
    "Potato": ("skin_brown",),
    "PotatoSliced": ("flesh_pale",),
    "Bread": ("skin_brown", "crumb"),
    "BreadSliced": ("crumb",),
    "Egg": ("eggshell",),
    "EggSliced": ("flesh_pale", "eggshell"),
    "Lettuce": ("leaf",),
    "LettuceSliced": ("leaf",),
    # kitchenware
    "Mug": ("ceramic_white", "ceramic_colour", "glass", "steel"),
    "Cup": ("ceramic_white", "ceramic_colour", "glass", "plastic"),
    "Bowl": ("ceramic_white", "ceramic_colour", "glass", "wood_mid", "plastic"),
    "Plate": ("ceramic_white", "ceramic_white", "ceramic_colour", "glass"),
    "Pot": ("steel", "dark_metal", "ceramic_colour"),
    "Pan": ("dark_metal", "steel"),
    "Kettle": ("steel", "ceramic_colour", "plastic", "ceramic_white"),
    "Knife": _CUTLERY,
    "ButterKnife": ("steel",),
    "Fork": ("steel",),
    "Spoon": ("steel", "wood_light"),
    "Ladle": ("steel", "black_plastic"),
    "Spatula": ("black_plastic", "wood_mid", "steel"),
    "PepperShaker": ("glass", "steel", "ceramic_white", "wood_dark"),
    "SaltShaker": ("glass", "steel", "ceramic_white", "wood_light"),
    "SoapBottle": ("plastic", "glass", "ceramic_white"),
    "SprayBottle": ("plastic",),
    "Glassbottle": ("glass", "dark_glass"),
    "WineBottle": ("dark_glass", "glass"),
    "DishSponge": ("sponge",),
    "PaperTowel": ("paper",),
    "PaperTowelRoll": ("paper",),
    # things about the house
    "Vase": ("ceramic_white", "ceramic_colour", "glass"),
    "Statue": ("stone_light", "stone_dark", "brass", "ceramic_white"),
    "Candle": ("wax",),
    "CellPhone": ("black_plastic", "plastic"),
    "RemoteControl": ("black_plastic", "plastic"),
    "Laptop": ("steel", "black_plastic", "dark_metal"),
    "CD": ("steel", "plastic"),
    "Watch": ("steel", "brass", "black_plastic", "leather"),
    "AlarmClock": ("plastic", "black_plastic", "wood_mid"),
    "KeyChain": ("steel", "brass"),
    "CreditCard": ("plastic", "paint_colour"),
    "Book": ("print", "fabric", "leather"),
    "Newspaper": ("print", "paper"),
    "Pen": ("plastic", "black_plastic", "steel"),
    "Pencil": ("plastic", "wood_light"),
    "Box": ("cardboard",),
    "TissueBox": ("print", "paint_colour", "paper"),
    "Pillow": ("fabric", "fabric_white"),
    "Cloth": ("fabric", "fabric_white"),
    "HandTowel": ("fabric", "fabric_white"),
    "Towel": ("fabric", "fabric_white"),
    "TeddyBear": ("fabric", "leather"),
    "Boots": ("leather", "black_plastic", "fabric"),
    "BaseballBat": ("wood_light", "steel", "wood_mid"),
    "BasketBall": ("rubber",),
    "TennisRacket": ("plastic", "black_plastic", "steel"),
    "SoapBar": ("wax", "paint_colour"),
    "ToiletPaper": ("paper",),
    "ToiletPaperRoll": ("paper", "cardboard"),
    "Plunger": ("black_plastic", "plastic"),
    "WateringCan": ("plastic", "steel", "dark_metal"),
    "ScrubBrush": ("plastic", "wood_light"),
    "Painting": ("print",),
    "Poster": ("print",),
    # receptacles and fixtures
    "Cabinet": _FITTED,
    "Drawer": _FITTED,
    "Dresser": _FITTED,
    "Shelf": _FITTED,
    "TVStand": _FITTED,
    "CounterTop": ("stone_light", "stone_dark", "wood_mid", "paint_white"),
    "DiningTable": _TABLES,
    "CoffeeTable": _TABLES,
    "SideTable": _TABLES,
    "Desk": (*_WOODS, "paint_white"),
    "Footstool": (*_WOODS, "fabric", "leather"),
    "Fridge": ("steel", "paint_white", "dark_metal"),
    "Microwave": ("steel", "paint_white", "black_plastic", "dark_metal"),
    "StoveBurner": ("dark_metal",),
    "StoveKnob": ("black_plastic", "steel"),
    "Toaster": ("steel", "paint_colour", "paint_white"),
    "CoffeeMachine": ("black_plastic", "steel", "paint_colour"),
    "Sink": ("steel", "ceramic_white", "stone_light"),
    "SinkBasin": ("steel", "ceramic_white"),
    "Bathtub": ("ceramic_white",),
    "BathtubBasin": ("ceramic_white",),
    "Toilet": ("ceramic_white",),
    "Faucet": ("steel", "brass"),
    "GarbageCan": ("plastic", "steel", "black_plastic"),
    "Chair": (*_WOODS, "fabric", "plastic", "black_plastic"),
    "ArmChair": ("fabric", "leather"),
    "Sofa": ("fabric", "leather", "fabric"),
    "Ottoman": ("fabric", "leather"),
    "Bed": ("fabric_white", "fabric", "wood_mid"),
    "LaundryHamper": ("wicker", "plastic", "fabric"),
    "LaundryHamperLid": ("wicker", "plastic", "fabric"),
    "Safe": ("dark_metal", "steel"),
    "Cart": ("steel", "plastic", "wood_mid"),
    "HousePlant": ("leaf",),
    "Mirror": ("mirror",),
    "Window": ("glass",),
    "ShowerGlass": ("glass",),
    "ShowerDoor": ("glass", "steel"),
    "Curtains": ("fabric", "fabric_white"),
    "Blinds": ("paint_white", "wood_light", "fabric_white"),
    "Television": ("black_plastic",),
    "LightSwitch": ("paint_white", "plastic"),
    "HandTowelHolder": ("steel", "brass", "wood_mid"),
    "TowelHolder": ("steel", "brass", "wood_mid"),
    "ToiletPaperHanger": ("steel", "brass"),
    "PaintingHanger": ("steel", "brass"),
    "DeskLamp": ("steel", "brass", "black_plastic", "ceramic_white"),
    "FloorLamp": ("steel", "brass", "black_plastic", "wood_mid"),
}
DEFAULT_MATERIALS = ("plastic", "ceramic_colour", "wood_mid", "steel")
# classes whose fitted things match another class's in one floor plan (a kitchen's drawers are its cabinets' wood)
SAME_LOOK_AS = {"Drawer": "Cabinet"}


class Look(NamedTuple):
    """How one thing's faces are drawn: an albedo (RGB in [0, 1]) and a texture (``texture``'s kinds)."""

    albedo: np.ndarray
    texture: int

    def darker(self, factor: float) -> Look:
        return Look(self.albedo * factor, self.texture)


@functools.lru_cache(maxsize=8192)
def _look(cls: str, scene: str, key: str, shared: bool) -> tuple[tuple[float, float, float], int]:
    options = CLASS_MATERIALS.get(cls, DEFAULT_MATERIALS)
    owner = (scene, SAME_LOOK_AS.get(cls, cls)) if shared else (scene, key)
    name = options[int(hash01(*owner, "material") * len(options)) % len(options)]
    texture, (h0, h1), (s0, s1), (v0, v1) = MATERIALS[name]
    h = (h0 + (h1 - h0) * hash01(*owner, "h")) % 1.0
    s = s0 + (s1 - s0) * hash01(*owner, "s")
    v = v0 + (v1 - v0) * hash01(*owner, "v")
    if shared:  # one floor plan's fitted things match; each one a little lighter or darker
        v *= 0.94 + 0.12 * hash01(scene, key, "v")
    rgb = colorsys.hsv_to_rgb(h, min(s, 1.0), min(v, 1.0))
    return (
        min(rgb[0], ALBEDO_MAX),
        min(rgb[1], ALBEDO_MAX),
        min(rgb[2], ALBEDO_MAX),
    ), texture


def look(cls: str, scene: str, key: str, shared: bool = False) -> Look:
    """The look of the thing ``key`` of class ``cls`` in floor plan ``scene``; ``shared``: one look per class in the
    floor plan (receptacles, fixtures, the structure), varied a little in brightness per ``key``."""
    rgb, texture = _look(cls, scene, key, shared)
    return Look(np.array(rgb), texture)
