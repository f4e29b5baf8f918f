"""Environments made by name (like ``gym.make``): each registered id names a factory and the domain that solves it.

``make_env("alfred", config)`` returns an object implementing ``egoagent.agent.domain.Environment``; its domain is
``spec("alfred").domain``, made with ``egoagent.domains.make_domain``. Factories are "module:function" strings
imported only when asked for, so ALFRED's simulator never loads for a BabyAI run and the reverse.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

from pydantic import BaseModel, ConfigDict, Field, field_validator

from egoagent.errors import UserError

if TYPE_CHECKING:
    from egoagent.agent.domain import Environment
    from egoagent.config import Config


@dataclass(frozen=True)
class EnvSpec:
    """A registered environment: its id, ``entry_point`` ("module:function", called with the config), the
    domain package that solves it, and a line for listings."""

    id: str
    entry_point: str
    domain: str
    description: str = ""


_REGISTRY: dict[str, EnvSpec] = {}


def register(s: EnvSpec) -> None:
    """Add (or replace) an environment id."""
    _REGISTRY[s.id] = s


def known() -> list[str]:
    return sorted(_REGISTRY)


def spec(name: str) -> EnvSpec:
    """The registration of ``name``; ``UserError`` listing the known ids for an unknown one."""
    if name not in _REGISTRY:
        raise UserError(f"unknown environment {name!r}", f"known environments: {', '.join(known())}")
    return _REGISTRY[name]


def make_env(name: str, config: Config) -> Environment:
    """A new environment of id ``name`` built from ``config``."""
    s = spec(name)
    module, _, func = s.entry_point.partition(":")
    return getattr(importlib.import_module(module), func)(config)


register(
    EnvSpec(
        "alfred",
        "egoagent.domains.alfred.env:make_env",
        "alfred",
        "egoagent's ALFRED household simulator (floor-plan tasks)",
    )
)
register(
    EnvSpec(
        "babyai",
        "egoagent.domains.babyai.env:make_env",
        "babyai",
        "BabyAI grid worlds (Farama minigrid's BabyAI-*-v0 levels)",
    )
)


class EnvConfig(BaseModel):
    """Which environment an episode runs in (and so which domain solves it)."""

    model_config = ConfigDict(extra="forbid")

    name: str = Field("alfred", description="a registered environment id (egoagent.envs): alfred, babyai")

    @field_validator("name")
    @classmethod
    def _registered(cls, v: str) -> str:
        if v not in _REGISTRY:
            raise ValueError(f"unknown environment {v!r}; known environments: {', '.join(known())}")
        return v
