"""The size tables: how large each receptacle and object class is drawn, and where a recorded position puts its box."""

from __future__ import annotations

import numpy as np

# The one table of receptacle sizes: class -> (width, height, depth) in metres and how the recorded position anchors
# the box: "base" (it is the bottom centre), "centre", "top" (the top centre), "floor" (the top centre, the box
# reaching down to the floor). Width runs along the front, depth away from it.
RECEPTACLE_BOXES: dict[str, tuple[float, float, float, str]] = {
    "ArmChair": (0.9, 0.8, 0.9, "base"),
    "BathtubBasin": (1.4, 0.5, 0.7, "base"),
    "Bed": (1.8, 0.6, 1.6, "base"),
    "Cabinet": (0.5, 0.5, 0.5, "centre"),
    "Cart": (0.6, 0.9, 0.5, "base"),
    "CoffeeMachine": (0.3, 0.4, 0.3, "base"),
    "CoffeeTable": (1.0, 0.45, 0.6, "base"),
    "CounterTop": (1.2, 0.9, 0.6, "floor"),
    "Desk": (1.2, 0.75, 0.6, "base"),
    "DiningTable": (1.2, 0.75, 0.8, "base"),
    "Drawer": (0.5, 0.16, 0.45, "centre"),
    "Dresser": (1.0, 0.8, 0.5, "base"),
    "Fridge": (0.75, 1.8, 0.7, "base"),
    "GarbageCan": (0.35, 0.4, 0.35, "base"),
    "HandTowelHolder": (0.3, 0.3, 0.1, "centre"),
    "LaundryHamper": (0.5, 0.6, 0.5, "base"),
    "Microwave": (0.5, 0.3, 0.4, "centre"),
    "Ottoman": (0.6, 0.45, 0.6, "base"),
    "Safe": (0.5, 0.5, 0.5, "base"),
    "Shelf": (0.8, 0.04, 0.35, "top"),
    "SideTable": (0.5, 0.6, 0.5, "base"),
    "SinkBasin": (0.5, 0.2, 0.4, "top"),
    "Sofa": (2.0, 0.8, 0.9, "base"),
    "StoveBurner": (0.3, 0.03, 0.3, "base"),
    "TVStand": (1.2, 0.55, 0.45, "base"),
    "Toaster": (0.3, 0.2, 0.2, "base"),
    "Toilet": (0.4, 0.45, 0.7, "base"),
    "ToiletPaperHanger": (0.15, 0.1, 0.1, "centre"),
    "TowelHolder": (0.5, 0.1, 0.1, "centre"),
}
DEFAULT_RECEPTACLE_BOX = (0.5, 0.5, 0.5, "centre")
BASIN_LIFT = 0.02  # a basin's top stands this far above its recorded point, so it shows above the counter top

# Object sizes (width, height, depth) in metres; classes not listed get DEFAULT_OBJECT_BOX.
OBJECT_BOXES: dict[str, tuple[float, float, float]] = {
    "AlarmClock": (0.15, 0.1, 0.08),
    "Apple": (0.09, 0.09, 0.09),
    "BaseballBat": (0.8, 0.07, 0.07),
    "BasketBall": (0.24, 0.24, 0.24),
    "Book": (0.2, 0.04, 0.25),
    "Bowl": (0.18, 0.07, 0.18),
    "Box": (0.35, 0.25, 0.3),
    "Bread": (0.25, 0.12, 0.12),
    "ButterKnife": (0.2, 0.02, 0.03),
    "CD": (0.12, 0.01, 0.12),
    "Candle": (0.07, 0.15, 0.07),
    "CellPhone": (0.07, 0.01, 0.14),
    "Cloth": (0.25, 0.02, 0.25),
    "CreditCard": (0.09, 0.01, 0.055),
    "Cup": (0.08, 0.1, 0.08),
    "DeskLamp": (0.2, 0.45, 0.2),
    "DishSponge": (0.1, 0.03, 0.07),
    "Egg": (0.05, 0.06, 0.05),
    "Faucet": (0.08, 0.3, 0.08),
    "FloorLamp": (0.35, 1.6, 0.35),
    "Fork": (0.2, 0.02, 0.03),
    "Glassbottle": (0.08, 0.28, 0.08),
    "HandTowel": (0.25, 0.3, 0.03),
    "Kettle": (0.2, 0.22, 0.2),
    "KeyChain": (0.06, 0.02, 0.06),
    "Knife": (0.3, 0.02, 0.04),
    "Ladle": (0.3, 0.05, 0.08),
    "Laptop": (0.35, 0.03, 0.25),
    "Lettuce": (0.18, 0.16, 0.18),
    "Mug": (0.1, 0.1, 0.1),
    "Newspaper": (0.3, 0.02, 0.25),
    "Pan": (0.3, 0.06, 0.3),
    "PaperTowelRoll": (0.12, 0.25, 0.12),
    "Pen": (0.14, 0.015, 0.015),
    "Pencil": (0.17, 0.015, 0.015),
    "PepperShaker": (0.05, 0.1, 0.05),
    "Pillow": (0.5, 0.15, 0.35),
    "Plate": (0.25, 0.03, 0.25),
    "Plunger": (0.15, 0.5, 0.15),
    "Pot": (0.28, 0.18, 0.28),
    "Potato": (0.1, 0.07, 0.07),
    "RemoteControl": (0.05, 0.02, 0.18),
    "SaltShaker": (0.05, 0.1, 0.05),
    "ScrubBrush": (0.12, 0.1, 0.12),
    "SoapBar": (0.09, 0.03, 0.06),
    "SoapBottle": (0.08, 0.2, 0.08),
    "Spatula": (0.3, 0.03, 0.08),
    "Spoon": (0.18, 0.02, 0.04),
    "SprayBottle": (0.1, 0.25, 0.08),
    "Statue": (0.12, 0.25, 0.12),
    "TeddyBear": (0.3, 0.35, 0.25),
    "TennisRacket": (0.6, 0.03, 0.28),
    "TissueBox": (0.22, 0.1, 0.12),
    "ToiletPaper": (0.11, 0.11, 0.11),
    "Tomato": (0.08, 0.07, 0.08),
    "Towel": (0.4, 0.05, 0.3),
    "Vase": (0.14, 0.28, 0.14),
    "Watch": (0.05, 0.015, 0.05),
    "WateringCan": (0.3, 0.25, 0.15),
    "WineBottle": (0.08, 0.32, 0.08),
}
DEFAULT_OBJECT_BOX = (0.12, 0.12, 0.12)
# A <Class>Sliced piece is a thin cut of its whole object's box.
SLICE_FRACTION = 0.35


def object_box(cls: str) -> tuple[float, float, float]:
    """The (width, height, depth) of an object class, sliced pieces included."""
    if cls.endswith("Sliced"):
        w, h, d = OBJECT_BOXES.get(cls[: -len("Sliced")], DEFAULT_OBJECT_BOX)
        return w * SLICE_FRACTION, h, d
    return OBJECT_BOXES.get(cls, DEFAULT_OBJECT_BOX)


def receptacle_box(
    cls: str, position: tuple[float, float, float], front_axis: int
) -> tuple[np.ndarray, np.ndarray]:
    """The low and high corners of a receptacle of ``cls`` recorded at ``position`` (see RECEPTACLE_BOXES)."""
    w, h, d, anchor = RECEPTACLE_BOXES.get(cls, DEFAULT_RECEPTACLE_BOX)
    x, y, z = position
    if anchor == "base":
        y0, y1 = y, y + h
    elif anchor == "top":
        y1 = y + (BASIN_LIFT if cls in ("SinkBasin",) else 0.0)
        y0 = y1 - h
    elif anchor == "floor":
        y0, y1 = 0.0, max(y, 0.3)
    else:
        y0, y1 = y - h / 2, y + h / 2
    hx, hz = (d / 2, w / 2) if front_axis == 0 else (w / 2, d / 2)
    return np.array([x - hx, y0, z - hz]), np.array([x + hx, y1, z + hz])
