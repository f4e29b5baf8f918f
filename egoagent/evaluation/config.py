"""Evaluation settings: batch runs of episodes."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class EvalConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    workers: int = Field(1, ge=1, description="worker processes")
    out_dir: str = Field("results", description="where runs are written")
