"""Evaluation settings: batch runs of episodes."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator


class EvalConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    workers: int = Field(1, ge=1, description="worker processes")
    out_dir: str = Field("results", description="where runs are written")
    gt_goal: bool = Field(
        False, description="give the agent the ground-truth goal instead of the language module's parse"
    )
    timeout_grace_s: float = Field(
        30.0, ge=0, description="an episode still running this long after agent.episode_timeout_s is stopped"
    )
    backend: Literal["pool", "ray"] = Field(
        "pool",
        description="pool: worker processes on this machine; ray: Ray actors (pip install 'egoagent[ray]')",
    )
    address: str | None = Field(
        None,
        description="ray: the cluster to join ('auto' or HOST:PORT); none starts a local one with eval.workers CPUs",
    )
    ray_actors: int = Field(
        0, ge=0, description="ray: episode actors, one episode at a time each (0: one per CPU of the cluster)"
    )

    @field_validator("address", mode="before")
    @classmethod
    def _address_text(cls, v: object) -> object:
        return None if v in (None, "") else str(v)
