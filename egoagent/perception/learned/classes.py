"""The label set of the class map: every class a rendered frame can contain, in one fixed order.

Structure (floor, wall, ceiling, furniture mass), ALFRED's object and receptacle classes, and the ``<Class>Sliced``
pieces of its sliceable classes. The order is stored with the weights; a model trained on another order is refused.
"""

from __future__ import annotations

import numpy as np

from egoagent.sim import vocab
from egoagent.sim.render import STRUCTURE

STRUCTURE_NAMES: tuple[str, ...] = tuple(STRUCTURE[i] for i in sorted(STRUCTURE))
THING_CLASSES: tuple[str, ...] = tuple(
    sorted(
        set(vocab.OBJECT_CLASSES)
        | set(vocab.RECEPTACLE_CLASSES)
        | {f"{c}Sliced" for c in vocab.SLICEABLE}
        | set(vocab.LAMPS)
        | {"Faucet"}
    )
)
CLASSES: tuple[str, ...] = STRUCTURE_NAMES + THING_CLASSES
INDEX: dict[str, int] = {c: i for i, c in enumerate(CLASSES)}
NUM_CLASSES = len(CLASSES)
STRUCTURE_INDICES: frozenset[int] = frozenset(range(len(STRUCTURE_NAMES)))


def class_map(instance: np.ndarray, classes: dict[int, str]) -> np.ndarray:
    """The (H, W) uint8 class-index map of an instance frame and its id -> class table."""
    lut = np.zeros(int(instance.max()) + 1, dtype=np.uint8)
    for i, c in classes.items():
        if i < len(lut):
            lut[i] = INDEX[c]
    return lut[instance]
