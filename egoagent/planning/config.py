"""Planner settings: which engine, how long it may take, and what to keep."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class PlannerConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    name: str = Field(
        "fast-downward", description="unified-planning engine name (see `egoagent plan --help`)"
    )
    timeout_s: float = Field(30.0, gt=0, description="per-call wall-clock limit")
    validate_plans: bool = Field(True, description="check every plan against domain and problem before use")
    prune: bool = Field(True, description="relevance pruning before the planner (objects that cannot matter)")
    save_pddl_dir: str | None = Field(None, description="keep each call's domain and problem files here")
