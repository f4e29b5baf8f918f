"""Simulator settings (ALFRED's limits and perception rules, and the faults injected into its world)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, field_validator

FAULT_MODES: tuple[str, ...] = (
    "interaction_failed",
    "move_blocked",
    "object_moved",
    "contents_changed",
    "detection_missed",
)


class FaultConfig(BaseModel):
    """Faults injected into the world by chance (``egoagent.sim.faults``), seeded from the episode seed."""

    model_config = ConfigDict(extra="forbid")

    enabled: bool = Field(False, description="wrap the simulator in the fault injector")
    rate: float = Field(
        0.05,
        ge=0,
        le=1,
        description="probability per primitive action of its fault: an interaction fails, a MoveAhead is "
        "blocked, a rotation or look lets the world change behind the agent (an object it has seen moves, or "
        "a closed receptacle's contents change); a detection is missed with probability rate x distance / "
        "visibility_distance",
    )
    modes: list[str] = Field(
        default_factory=lambda: list(FAULT_MODES), description=f"which may fire, of {', '.join(FAULT_MODES)}"
    )
    seed: int = Field(0, description="mixed with the episode seed: another value, other faults")

    @field_validator("modes")
    @classmethod
    def _known_modes(cls, v: list[str]) -> list[str]:
        bad = [m for m in v if m not in FAULT_MODES]
        if bad:
            raise ValueError(f"unknown fault mode {bad[0]!r}; the modes are {', '.join(FAULT_MODES)}")
        return v


class SimConfig(BaseModel):
    model_config = ConfigDict(extra="forbid")

    max_steps: int = Field(1000, ge=1, description="ALFRED ends an episode after this many primitive steps")
    max_failures: int = Field(10, ge=1, description="ALFRED ends an episode after this many failed actions")
    visibility_distance: float = Field(
        1.5, gt=0, description="metres within which objects are visible/interactable"
    )
    faults: FaultConfig = FaultConfig()  # pydantic copies model defaults per instance
    render: bool = Field(
        False,
        description="render RGB, depth and instance frames on every observation (on by itself for gt-frames "
        "perception; interactions by mask always read the instance frame)",
    )
    render_noise: float = Field(
        0.0,
        ge=0,
        le=1,
        description="Gaussian RGB sensor noise, standard deviation as a fraction of 255, seeded",
    )
