"""Which ALFRED floor plans are for what: the one place that splits them.

- ``UNSEEN_FLOOR_PLANS`` (FloorPlan10, 219, 308, 424): ALFRED's unseen validation floor plans. They are used only to
  measure (the ``valid_unseen`` suite, ``make bench-perception``); nothing is trained, fitted or built from them.
- ``training_floor_plans()``: ALFRED's training floor plans (``train_scenes`` of ``egoagent/data/alfred_constants.json``) without the unseen ones and
  without ALFRED's test scenes. Everything learned or counted from floor plans comes from these: the network's
  frames, the language module's co-occurrence prior (``egoagent.language.context``).
- ``development_floor_plans()``: of the training floor plans, every ``DEVELOPMENT_EVERY``-th (from the
  ``DEVELOPMENT_EVERY // 2``-th): one of each room type, FloorPlan19, 218, 319 and 418. The network never trains on
  them (its end-of-training scores are measured there); the agent's constants (trust margins, thresholds) are
  to be fitted on them alone.
- ``network_floor_plans()``: the other training floor plans, the network's training frames.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

# the simulator's constants file (egoagent.sim.vocab reads the same one): read here so that this module sits below
# everything that needs the split (the simulator's suites, perception's training, language's prior)
_CONSTANTS = Path(__file__).resolve().parent / "data" / "alfred_constants.json"

UNSEEN_FLOOR_PLANS: tuple[str, ...] = ("FloorPlan10", "FloorPlan219", "FloorPlan308", "FloorPlan424")
DEVELOPMENT_EVERY = (
    23  # one training floor plan in 23 is a development floor plan (the network's held-out ones)
)


@functools.cache
def _scenes() -> tuple[tuple[int, ...], tuple[int, ...]]:
    c = json.loads(_CONSTANTS.read_text())
    return tuple(c["train_scenes"]), tuple(c["test_scenes"])


def training_floor_plans() -> list[str]:
    """ALFRED's training floor plans without the unseen validation and the test floor plans, in scene order."""
    train, test = _scenes()
    excluded = set(UNSEEN_FLOOR_PLANS) | {f"FloorPlan{n}" for n in test}
    return [f"FloorPlan{n}" for n in train if f"FloorPlan{n}" not in excluded]


def is_development(index: int) -> bool:
    """Whether the ``index``-th training floor plan (in ``training_floor_plans()`` order) is a development one."""
    return index % DEVELOPMENT_EVERY == DEVELOPMENT_EVERY // 2


def development_floor_plans() -> list[str]:
    """The development split of the training floor plans (see the module docstring)."""
    return [p for i, p in enumerate(training_floor_plans()) if is_development(i)]


def network_floor_plans() -> list[str]:
    """The network split of the training floor plans: all but the development ones."""
    return [p for i, p in enumerate(training_floor_plans()) if not is_development(i)]
