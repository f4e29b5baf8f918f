"""Perception modes by name: ``oracle``, ``gt-frames`` and ``learned``, registered in ``MODES`` (an
``egoagent.registry.Registry``) and made on demand: a mode's dependencies, torch for ``learned``, load only when it
is asked for. Which modes an environment supports is its ``EnvSpec.perception_modes`` (``egoagent.envs``).
"""

from __future__ import annotations

from dataclasses import dataclass

from egoagent.errors import UserError
from egoagent.perception.api import Perception
from egoagent.registry import Registry


@dataclass(frozen=True)
class ModeSpec:
    """A perception mode: its name, the "module:Class" that makes it, whether it takes ground-truth outputs
    (``agent.perception_gt``) and a line for listings."""

    name: str
    entry_point: str
    description: str = ""
    takes_gt: bool = False


MODES: Registry[ModeSpec] = Registry("perception mode", where="agent.perception or --perception")
MODES.register(
    ModeSpec(
        "oracle", "egoagent.perception.oracle:OraclePerception", "the simulator's ground-truth object lists"
    )
)
MODES.register(
    ModeSpec(
        "gt-frames",
        "egoagent.perception.gt_frames:GtFramesPerception",
        "detections from the rendered instance and depth frames, tracked by the agent",
    )
)
MODES.register(
    ModeSpec(
        "learned",
        "egoagent.perception.learned.perception:LearnedPerception",
        "the same detections from a trained network's class map and depth, from RGB alone",
        takes_gt=True,
    )
)


def check_mode(mode: str) -> str:
    """The mode, or a one-line UserError naming the ones there are."""
    MODES.spec(mode)
    return mode


def make_perception(mode: str, gt: tuple[str, ...] | list[str] = ()) -> Perception:
    """The implementation of a mode; ``gt``: the learned outputs taken from the rendered frames instead."""
    s = MODES.spec(mode)
    if gt and not s.takes_gt:
        raise UserError(
            f"agent.perception_gt={list(gt)} needs agent.perception=learned, not {mode}",
            "set agent.perception=learned, or leave agent.perception_gt empty",
        )
    return MODES.make(mode, gt=gt) if s.takes_gt else MODES.make(mode)
