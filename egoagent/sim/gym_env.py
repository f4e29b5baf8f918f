"""A Gymnasium adapter over HouseholdEnv: discrete actions over the visible objects, dict observations.

Registered with Gymnasium as ``egoagent/Household-v0`` by ``import egoagent.gym``::

    import gymnasium, egoagent.gym
    env = gymnasium.make("egoagent/Household-v0", scene="FloorPlan1", task_type="pick_and_place_simple")

(or, with no import first, ``gymnasium.make("egoagent.gym:egoagent/Household-v0", ...)``). Each reset samples a
task of ``task_type`` (default: any the floor plan supports) on ``scene`` (a floor plan, or a list to draw from),
seeded from Gymnasium's ``np_random``; ``task_fn(rng)`` replaces that, and ``reset(options={"task": task})`` runs
one given task.

Action ``a`` in ``Discrete(5 + 7 * max_objects)``: 0-4 are the navigation actions; otherwise interaction
``(a - 5) // max_objects`` on the ``(a - 5) % max_objects``-th visible object (in observation order). The reward is
the change in the fraction of goal conditions met; ``terminated`` when the goal holds, ``truncated`` at ALFRED's
limits. ``info`` carries the full ``Observation`` and ``StepInfo`` for agents that want the rich interface.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from egoagent.sim.api import INTERACT_ACTIONS, NAV_ACTIONS, Action, Observation, TaskSpec
from egoagent.sim.config import SimConfig
from egoagent.sim.env import HouseholdEnv

OBS_FIELDS = ("object_type_hash", "distance", "x0", "y0", "x1", "y1")


def sampled_tasks(
    scene: str | list[str] | tuple[str, ...], task_type: str | None = None
) -> Callable[[np.random.Generator], TaskSpec]:
    """A ``task_fn`` drawing, from the generator, a floor plan of ``scene``, a task type it supports (or
    ``task_type``) and a placement seed; ``UserError`` now for an unknown floor plan or a type it cannot host."""
    from egoagent.sim.tasks import sample_task, supported_task_types

    scenes = [scene] if isinstance(scene, str) else list(scene)
    types = {s: [task_type] if task_type else supported_task_types(s) for s in scenes}
    for s, ts in types.items():
        if task_type and task_type not in supported_task_types(s):
            sample_task(s, task_type, 0)  # the UserError that says why
        if not ts:
            from egoagent.errors import UserError

            raise UserError(f"{s} supports no task type", "choose another scene")

    def draw(rng: np.random.Generator) -> TaskSpec:
        s = scenes[int(rng.integers(len(scenes)))]
        t = types[s][int(rng.integers(len(types[s])))]
        return sample_task(s, t, int(rng.integers(2**31 - 1)))

    return draw


class HouseholdGymEnv(gym.Env):
    """``gymnasium.Env`` view of the simulator; ``task_fn(rng)`` gives the TaskSpec of each reset (default: tasks
    sampled on ``scene``, see the module docstring)."""

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        task_fn: Callable[[np.random.Generator], TaskSpec] | None = None,
        config: SimConfig | None = None,
        max_objects: int = 32,
        *,
        scene: str | list[str] | tuple[str, ...] = "FloorPlan1",
        task_type: str | None = None,
        render_mode: str | None = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r}: this environment renders nothing (use None)")
        self.render_mode = render_mode
        self.env = HouseholdEnv(config)
        self.task_fn = task_fn or sampled_tasks(scene, task_type)
        self.max_objects = max_objects
        self.action_space = spaces.Discrete(len(NAV_ACTIONS) + len(INTERACT_ACTIONS) * max_objects)
        self.observation_space = spaces.Dict(
            {
                "pose": spaces.Box(-360.0, 360.0, shape=(4,), dtype=np.float32),
                "objects": spaces.Box(-1e9, 1e9, shape=(max_objects, len(OBS_FIELDS)), dtype=np.float32),
                "holding": spaces.Discrete(2),
            }
        )
        self._obs: Observation | None = None
        self._gc = 0.0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        super().reset(seed=seed)
        task = (options or {}).get("task") or self.task_fn(self.np_random)
        self._obs = self.env.reset(task)
        met, total = self.env.goal_progress()
        self._gc = met / total if total else 0.0
        return self._encode(self._obs), {"observation": self._obs, "task": task}

    def step(self, action: int) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        assert self._obs is not None, "call reset() first"
        act = self.decode(int(action))
        obs, _, info = self.env.step(act)
        self._obs = obs
        gc = info.goal_met / info.goal_total if info.goal_total else 0.0
        reward, self._gc = gc - self._gc, gc
        terminated = info.goal_total > 0 and info.goal_met == info.goal_total
        return self._encode(obs), reward, terminated, obs.done, {"observation": obs, "step_info": info}

    def decode(self, a: int) -> Action:
        """The simulator action of discrete action ``a`` given the current observation."""
        if a < len(NAV_ACTIONS):
            return Action(NAV_ACTIONS[a])
        kind, slot = divmod(a - len(NAV_ACTIONS), self.max_objects)
        objs = self._obs.objects if self._obs else ()
        target = objs[slot].object_id if slot < len(objs) else "<no object in this slot>"
        return Action(INTERACT_ACTIONS[kind], target)

    def _encode(self, obs: Observation) -> dict[str, Any]:
        table = np.zeros((self.max_objects, len(OBS_FIELDS)), dtype=np.float32)
        for i, o in enumerate(obs.objects[: self.max_objects]):
            table[i] = (zlib.crc32(o.object_type.encode()) % 100003, o.distance, *o.bbox)
        p = obs.pose
        return {
            "pose": np.array([p.x, p.z, p.rotation, p.horizon], dtype=np.float32),
            "objects": table,
            "holding": int(obs.held_object is not None),
        }
