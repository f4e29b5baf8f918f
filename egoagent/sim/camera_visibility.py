"""What the camera sees: visibility and interactability of things read from rendered frames, and how often the
rendering-free rule of ``World.visible`` agrees with them.

ALFRED's rule: a thing is visible when it covers at least ``MIN_PIXELS`` of the instance frame, and interactable when
it is also within the visibility distance (horizontal, agent to the thing's recorded position, as the rule uses).
The held object is drawn in front of the camera; it counts as interactable at 0.3 m, as in the rule.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from egoagent.sim.render import FIRST_THING, Frames

if TYPE_CHECKING:
    from egoagent.sim.world import World

MIN_PIXELS = 10  # ALFRED's minimum instance pixels for an object to count as visible


def visible_in_frames(frames: Frames, min_pixels: int = MIN_PIXELS) -> dict[str, int]:
    """Things (simulator ids) covering at least ``min_pixels`` of the instance frame, with their pixel counts."""
    return {
        frames.names[i]: c for i, c in frames.pixel_counts().items() if i >= FIRST_THING and c >= min_pixels
    }


def interactable_in_frames(
    frames: Frames, world: World, min_pixels: int = MIN_PIXELS, distance: Callable[[str], float] | None = None
) -> dict[str, float]:
    """Visible things within the world's visibility distance, with that distance (``distance``: how to measure it,
    by default to the thing's recorded place); the held object at 0.3 m."""
    out = {}
    for tid in visible_in_frames(frames, min_pixels):
        if tid == world.held:
            continue
        d = (distance or world.distance)(tid)
        if d <= world.geo.visibility:
            out[tid] = d
    if world.held is not None:
        out[world.held] = 0.3
    return out


@dataclass
class Agreement:
    """Rule against frames over a set of poses: the mean Jaccard index of the two interactable sets (over the poses
    where either is non-empty), and the rule's precision and recall taking the frames as the truth."""

    poses: int
    jaccard: float
    precision: float
    recall: float
    rule_only: int
    frames_only: int
    both: int


def agreement(pairs: list[tuple[set[str], set[str]]]) -> Agreement:
    """``pairs``: per pose, (the rule's interactable set, the frames' interactable set)."""
    jac, both, ro, fo, some = 0.0, 0, 0, 0, 0
    for rule, seen in pairs:
        union = rule | seen
        if union:
            jac += len(rule & seen) / len(union)
            some += 1
        both += len(rule & seen)
        ro += len(rule - seen)
        fo += len(seen - rule)
    return Agreement(
        poses=len(pairs),
        jaccard=jac / max(1, some),
        precision=both / max(1, both + ro),
        recall=both / max(1, both + fo),
        rule_only=ro,
        frames_only=fo,
        both=both,
    )
