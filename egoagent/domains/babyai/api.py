"""BabyAI's types at the seam with the loop: the task (a level and a seed), primitive actions, observations."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

ACTION_NAMES = (
    "left",
    "right",
    "forward",
    "pickup",
    "drop",
    "toggle",
    "done",
)  # minigrid's Actions, in order


class BabyAITask(BaseModel):
    """One episode: a registered BabyAI level (``BabyAI-<name>-v0``) and the seed its grid and mission come from."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    level: str = Field(description="a registered level id, e.g. BabyAI-BossLevel-v0")
    seed: int = Field(0, ge=0)
    expert_path_length: int | None = None

    @property
    def task_id(self) -> str:
        return f"{self.level.removeprefix('BabyAI-').removesuffix('-v0')}/{self.seed}"


@dataclass(frozen=True)
class Action:
    """A primitive action of minigrid (``index`` is its Actions value); ``object_id`` the thing it acts on."""

    index: int
    object_id: str | None = None

    @property
    def name(self) -> str:
        return ACTION_NAMES[self.index]


@dataclass(frozen=True)
class Observation:
    """The egocentric observation (minigrid's ``image``, ``direction``, ``mission``), with the agent's own last action
    (None after reset), which dead reckoning of its pose needs, and the step count."""

    image: np.ndarray
    direction: int
    mission: str
    action: int | None = None
    step: int = 0

    @classmethod
    def of(cls, obs: dict[str, Any], action: int | None, step: int) -> Observation:
        return cls(np.asarray(obs["image"]), int(obs["direction"]), str(obs["mission"]), action, step)
