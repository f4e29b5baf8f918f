"""Perception modes by name: ``oracle``, ``gt-frames`` and ``learned``, each made on demand (a mode's
dependencies, torch for ``learned``, load only when it is asked for), like unified-planning's engines by name.
"""

from __future__ import annotations

from egoagent.errors import UserError
from egoagent.perception.api import Perception

MODES: tuple[str, ...] = ("oracle", "gt-frames", "learned")


def check_mode(mode: str) -> str:
    """The mode, or a one-line UserError naming the ones there are."""
    if mode not in MODES:
        raise UserError(
            f"unknown perception mode {mode!r}",
            f"use one of {', '.join(MODES)} (agent.perception or --perception)",
        )
    return mode


def make_perception(mode: str, gt: tuple[str, ...] | list[str] = ()) -> Perception:
    """The implementation of a mode; ``gt``: the learned outputs taken from the rendered frames instead."""
    check_mode(mode)
    if gt and mode != "learned":
        raise UserError(
            f"agent.perception_gt={list(gt)} needs agent.perception=learned, not {mode}",
            "set agent.perception=learned, or leave agent.perception_gt empty",
        )
    if mode == "oracle":
        from egoagent.perception.oracle import OraclePerception

        return OraclePerception()
    if mode == "learned":
        from egoagent.perception.learned.perception import LearnedPerception

        return LearnedPerception(gt=gt)
    from egoagent.perception.gt_frames import GtFramesPerception

    return GtFramesPerception()
