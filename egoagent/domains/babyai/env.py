"""BabyAI's registered ``BabyAI-*-v0`` levels (Farama minigrid, unpatched) as the loop's ``Environment``.

The level's own generator makes the grid and mission from the seed; its own verifier ends the episode; success is
its reward: positive at termination. Minigrid's rejection sampling prints "Sampling rejected" lines to stdout while
it generates a level; they are kept out of the command's output (stdout is redirected around ``reset``).
"""

from __future__ import annotations

import contextlib
import io
from typing import Any

from egoagent.agent.domain import Feedback, OrderedGoal
from egoagent.domains.babyai.api import Action, BabyAITask, Observation
from egoagent.errors import UserError
from egoagent.extras import require

# The BabyAI paper's 19 levels (its PutNext taken as PutNextS6N3), the set issue 15 evaluates.
LEVELS: tuple[str, ...] = (
    "GoToObj",
    "GoToRedBallGrey",
    "GoToRedBall",
    "GoToLocal",
    "PutNextLocal",
    "PickupLoc",
    "GoToObjMaze",
    "GoTo",
    "Pickup",
    "UnblockPickup",
    "Open",
    "Unlock",
    "PutNextS6N3",
    "Synth",
    "SynthLoc",
    "GoToSeq",
    "SynthSeq",
    "GoToImpUnlock",
    "BossLevel",
)


def registered_levels() -> list[str]:
    """Every BabyAI level id Gymnasium knows once minigrid is imported (``UserError`` without the babyai extra)."""
    import gymnasium as gym

    require("babyai", "--env babyai")
    import minigrid  # noqa: F401 - registers the BabyAI-* ids

    return sorted(i for i in gym.registry if i.startswith("BabyAI-"))


def level_id(name: str) -> str:
    """``BossLevel`` or ``BabyAI-BossLevel-v0`` -> the registered id; ``UserError`` listing the ids otherwise."""
    known = registered_levels()
    for cand in (name, f"BabyAI-{name}-v0", f"BabyAI-{name}"):
        if cand in known:
            return cand
    raise UserError(f"unknown BabyAI level {name!r}", "registered BabyAI ids: " + ", ".join(known))


class BabyAIEnv:
    """One minigrid level at a time, remade when a task names another level."""

    def __init__(self) -> None:
        self.env: Any = None
        self.level = ""
        self.steps = 0
        self.total_reward = 0.0
        self.done = False

    @property
    def unwrapped(self) -> Any:
        """The minigrid level under Gymnasium's wrappers (None before the first reset), as ``gymnasium.Env`` names
        it: for evaluation and debugging; the agent sees only the observations."""
        return None if self.env is None else self.env.unwrapped

    def reset(self, task: BabyAITask) -> tuple[Observation, Feedback]:
        import gymnasium as gym

        lid = level_id(task.level)  # imports minigrid, which registers the levels
        if lid != self.level:
            if self.env is not None:
                self.env.close()
            self.env, self.level = gym.make(lid), lid
        with contextlib.redirect_stdout(io.StringIO()):
            obs, _info = self.env.reset(seed=task.seed)
        self.steps, self.total_reward, self.done = 0, 0.0, False
        return Observation.of(obs, None, 0), Feedback(step=0, goal_total=1)

    def step(self, action: Action) -> tuple[Observation, Feedback]:
        if self.done:
            raise RuntimeError("step after the episode ended")
        obs, reward, terminated, truncated, _info = self.env.step(action.index)
        self.steps += 1
        self.total_reward += float(reward)
        self.done = bool(terminated or truncated)
        won = bool(terminated and reward > 0)
        reason = ("terminated" if terminated else "truncated (max_steps)") if self.done else None
        fb = Feedback(
            success=True,
            step=self.steps,
            done=self.done,
            done_reason=reason,
            goal_met=int(won),
            goal_total=1,
            reward=float(reward),
            total_reward=self.total_reward,
        )
        return Observation.of(obs, action.index, self.steps), fb

    @property
    def max_steps(self) -> int:
        return int(self.env.unwrapped.max_steps) if self.env is not None else 0

    def diagnose(self, failure_mode: str, goal: OrderedGoal) -> str:
        return failure_mode

    def record(self) -> dict[str, Any]:
        """The level's step budget and the mission as the environment stated it, for the trace's result."""
        if self.env is None:
            return {}
        u = self.env.unwrapped
        return {
            "result": {
                "babyai": {"level": self.level, "mission": str(u.mission), "max_steps": self.max_steps}
            }
        }

    def close(self) -> None:
        if self.env is not None:
            self.env.close()
            self.env = None


def make_env(config: Any = None) -> BabyAIEnv:
    return BabyAIEnv()


def make_task(level: str, seed: int = 0) -> BabyAITask:
    """The task of ``egoagent run --env babyai --task LEVEL --seed N``: ``UserError`` for an unknown level."""
    return BabyAITask(level=level_id(level), seed=seed)
