"""Evaluation settings: batch runs of episodes."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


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
