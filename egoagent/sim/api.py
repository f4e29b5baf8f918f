"""The simulator's seam: poses, actions, observations, tasks, and the Environment protocol every simulator implements.

The interface is ALFRED's (AI2-THOR's) action API with egocentric, ground-truth perception; when the simulator
renders, each observation also carries its frames (RGB, depth, instances), which ``egoagent.perception`` reads.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from egoagent.task_params import TaskParams

NAV_ACTIONS: tuple[str, ...] = ("MoveAhead", "RotateLeft", "RotateRight", "LookUp", "LookDown")
INTERACT_ACTIONS: tuple[str, ...] = (
    "PickupObject",
    "PutObject",
    "OpenObject",
    "CloseObject",
    "ToggleObjectOn",
    "ToggleObjectOff",
    "SliceObject",
)
ACTIONS: tuple[str, ...] = NAV_ACTIONS + INTERACT_ACTIONS
VIEW_SIZE = 300  # ALFRED's 300x300 egocentric frame


@dataclass(frozen=True, order=True)
class Pose:
    """Agent pose on the 0.25 m grid: position (m), heading (0/90/180/270 degrees), camera horizon (degrees, + is down)."""

    x: float
    z: float
    rotation: int
    horizon: int = 0

    def key(self) -> tuple[int, int, int, int]:
        """Integer key (grid cells of 0.25 m, heading, horizon) safe to hash and compare."""
        return (round(self.x * 4), round(self.z * 4), self.rotation % 360, self.horizon)


@dataclass(frozen=True)
class Action:
    """One primitive action. Interactions name a target by ``object_id`` or by a 300x300 boolean ``mask``."""

    name: str
    object_id: str | None = None
    mask: np.ndarray | None = field(default=None, compare=False, hash=False, repr=False)

    def __str__(self) -> str:
        return self.name if self.object_id is None else f"{self.name}({self.object_id})"


@dataclass(frozen=True)
class ObjectState:
    """The per-object state ALFRED tracks."""

    is_open: bool = False
    is_toggled: bool = False
    is_hot: bool = False
    is_cool: bool = False
    is_clean: bool = False
    is_dirty: bool = False
    is_sliced: bool = False


@dataclass(frozen=True)
class ObjectView:
    """A visible object as ground-truth perception reports it."""

    object_id: str
    object_type: str
    distance: float  # metres, from the agent to the object
    bbox: tuple[int, int, int, int]  # x0, y0, x1, y1 in the 300x300 view
    state: ObjectState
    parent_id: str | None  # the receptacle (or movable receptacle) it is in/on, None if held or free
    is_receptacle: bool  # static receptacle (countertop, fridge, ...)
    properties: frozenset[
        str
    ]  # pickupable, openable, toggleable, sliceable, heatable, coolable, cleanable, receptacle
    # seen through frames: its centre (x, y, z) in metres as the agent's own depth placed it; None from the simulator
    centre: tuple[float, float, float] | None = None

    def mask(self) -> np.ndarray:
        """The object's interaction mask: its box, as a boolean 300x300 array."""
        m = np.zeros((VIEW_SIZE, VIEW_SIZE), dtype=bool)
        x0, y0, x1, y1 = self.bbox
        m[y0:y1, x0:x1] = True
        return m


@dataclass(frozen=True)
class Observation:
    """What the agent perceives after reset or a step."""

    pose: Pose
    held_object: str | None
    objects: tuple[ObjectView, ...]
    # Free floor the agent can see (depth-derived free space): reachable grid positions (x, z) in its view cone.
    # The agent's spatial graph grows from these; unvisited ones are the frontier that exploration reaches.
    navigable: tuple[tuple[float, float], ...] = ()
    last_action: str | None = None
    # Grid positions (x, z) perception saw not to be free floor (an obstacle in depth), for a spatial graph that may
    # have taken them for free from an earlier view; empty where perception is ground truth (it never errs so).
    blocked: tuple[tuple[float, float], ...] = ()
    # Things perception saw beyond reach (id, class, x, z, height): where to go to see them within reach (and how
    # high to look there). The ground-truth observation reports only what is within reach and leaves this empty.
    sighted: tuple[tuple[str, str, float, float, float], ...] = ()
    success: bool = True
    error: str = ""  # AI2-THOR-style errorMessage when success is False
    step: int = 0  # primitive steps taken so far
    failures: int = 0  # failed actions so far
    done: bool = False  # the simulator's limits are reached (1000 steps or 10 failures)
    # The rendered view (egoagent.sim.render.Frames: RGB, depth, instances) when the simulator renders, else None.
    frames: Any = field(default=None, compare=False, repr=False)

    def visible(self, object_id: str) -> ObjectView | None:
        return next((o for o in self.objects if o.object_id == object_id), None)


@dataclass(frozen=True)
class StepInfo:
    """Side information of a step: goal progress (ALFRED's success and GC) and why the episode ended, if it did."""

    success: bool
    error: str
    goal_met: int
    goal_total: int
    done_reason: str | None = None  # "max_steps" | "max_failures" | None
    # the simulator's own message when ``error`` is what the agent was told instead (a refusal's kind, in the frame
    # modes: ``egoagent.sim.refusals``); "" when ``error`` is the simulator's message. For the trace only.
    sim_error: str = ""


class TaskSpec(BaseModel):
    """A fully specified episode: where, what the world looks like, where the agent starts, and the goal.

    ``world`` is the generator's complete initial placement (object ids, types, receptacles, initial states), so an
    episode replays exactly from its JSON alone.
    """

    model_config = ConfigDict(extra="forbid")

    task_id: str
    task_type: str
    floor_plan: str
    seed: int
    params: TaskParams
    goal: str  # PDDL goal formula (see egoagent.goals.Goal.to_pddl)
    start_pose: tuple[float, float, int, int]  # x, z, rotation, horizon
    world: dict[str, Any] = Field(default_factory=dict)
    expert_path_length: int | None = None
    description: str = ""


@runtime_checkable
class Environment(Protocol):
    """What the agent needs of a simulator (Gymnasium's shape: reset, then step until done)."""

    def reset(self, task: TaskSpec) -> Observation: ...

    def step(self, action: Action) -> tuple[Observation, float, StepInfo]: ...


@dataclass(frozen=True)
class Receptacle:
    """A static receptacle instance: AI2-THOR id, class, centre (x, y, z) and the pose ALFRED reaches it from."""

    id: str
    cls: str
    position: tuple[float, float, float]
    pose: Pose
    openable: bool
