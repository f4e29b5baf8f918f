"""Simulator settings (ALFRED's limits and perception rules)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field


class SimConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    max_steps: int = Field(1000, ge=1, description="ALFRED ends an episode after this many primitive steps")
    max_failures: int = Field(10, ge=1, description="ALFRED ends an episode after this many failed actions")
    visibility_distance: float = Field(
        1.5, gt=0, description="metres within which objects are visible/interactable"
    )
