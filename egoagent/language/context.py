"""Which reading of an ambiguous name fits the other things named: co-occurrence of classes in ALFRED's rooms.

"Lamp" may be a DeskLamp or a FloorLamp, "table" a DiningTable, SideTable or CoffeeTable. ALFRED's floor plans
(``egoagent/data/scenes``, the training ones) say which classes are found together: a lamp named with a CD and a desk is more likely
a desk lamp. A naive-Bayes score over the floor plans picks the reading.
"""

from __future__ import annotations

import functools
import json
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

SCENES = Path(__file__).resolve().parent.parent / "data" / "scenes"


@functools.lru_cache(maxsize=1)
def room_contents() -> tuple[frozenset[str], ...]:
    """The set of classes present in each of ALFRED's training floor plans (``egoagent.splits``; the unseen
    validation and the test floor plans are not counted), empty if the scene data is absent."""
    from egoagent.splits import training_floor_plans

    out = []
    for name in training_floor_plans():
        p = SCENES / f"{name}.json"
        if not p.exists():
            continue
        d = json.loads(p.read_text())
        classes = set(d.get("objects", ())) | {r["class"] for r in d.get("receptacles", ())}
        out.append(frozenset(classes))
    return tuple(out)


def best_reading(
    candidates: Sequence[str], others: Iterable[str], prior: bool = True
) -> list[tuple[str, float]]:
    """``candidates`` ranked by P(c) * prod P(o | c) over the other named classes, with normalised scores; without
    ``prior``, by the other classes' evidence alone (prod P(o | c))."""
    return list(_best_reading(tuple(candidates), tuple(others), prior))


@functools.lru_cache(maxsize=8192)
def _best_reading(
    candidates: tuple[str, ...], others: tuple[str, ...], prior: bool
) -> tuple[tuple[str, float], ...]:
    rooms = room_contents()
    rest = [o for o in others if o not in candidates]
    if not rooms or len(candidates) < 2:
        return tuple((c, 1.0 / len(candidates)) for c in candidates)
    logs = []
    for c in candidates:
        with_c = [r for r in rooms if c in r]
        lp = math.log((len(with_c) + 1) / (len(rooms) + 2)) if prior else 0.0
        for o in rest:
            lp += math.log((sum(1 for r in with_c if o in r) + 0.5) / (len(with_c) + 1))
        logs.append(lp)
    top = max(logs)
    ws = [math.exp(v - top) for v in logs]
    z = sum(ws)
    return tuple(sorted(zip(candidates, (w / z for w in ws), strict=True), key=lambda x: -x[1]))
