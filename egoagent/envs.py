"""Environments made by name (like ``gym.make``): each registered id names a factory, the domain that solves it
and the perception modes it supports (the registry is ``ENVS``, an ``egoagent.registry.Registry``).

``make_env("alfred", config)`` returns an object implementing ``egoagent.agent.domain.Environment``; its domain is
``spec("alfred").domain``, made with ``egoagent.domains.make_domain``; ``make_task(episode)`` turns an evaluation
episode (``EpisodeSpec``, whose ``env`` names the id) into that environment's task. Factories are "module:function"
strings imported only when asked for, so ALFRED's simulator never loads for a BabyAI run and the reverse.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from egoagent.errors import UserError
from egoagent.registry import Registry, load

if TYPE_CHECKING:
    from egoagent.agent.domain import Environment
    from egoagent.evaluation.episodes import EpisodeSpec


@dataclass(frozen=True)
class EnvSpec:
    """A registered environment: its ``name`` (the id), ``entry_point`` ("module:function" called with the config,
    returning an ``Environment``), the domain package that solves it (a name of ``egoagent.domains.DOMAINS``), a
    line for listings, and the perception modes it supports (names of ``egoagent.perception.modes.MODES``; the
    first is its default).

    Its tasks are made by ``task_entry`` ("module:function" called with a task name and a seed, e.g. a BabyAI
    level; ``UserError`` for a name it does not have) or, where an episode needs more than that (ALFRED's floor
    plan, parameters and start pose), by ``episode_entry`` (called with the ``EpisodeSpec``).
    ``language_goals``: episodes carry a description the language module reads the goal from (ALFRED); otherwise
    the environment gives the goal itself (BabyAI's mission)."""

    name: str
    entry_point: str
    domain: str
    description: str = ""
    task_entry: str = ""
    episode_entry: str = ""
    language_goals: bool = False
    perception_modes: tuple[str, ...] = ("oracle",)

    @property
    def id(self) -> str:
        return self.name


ENVS: Registry[EnvSpec] = Registry("environment", where="--env or env.name")


def register(s: EnvSpec) -> EnvSpec:
    """Add (or replace) an environment id."""
    return ENVS.register(s)


def known() -> list[str]:
    """The registered environment ids."""
    return ENVS.known()


def spec(name: str) -> EnvSpec:
    """The registration of ``name``; ``UserError`` listing the known ids for an unknown one."""
    return ENVS.spec(name)


def check_perception(env: str, mode: str) -> str:
    """``mode`` if environment ``env`` supports that perception mode, else a one-line ``UserError`` naming the
    modes it has (an unknown mode name included)."""
    s = spec(env)
    if mode not in s.perception_modes:
        raise UserError(
            f"environment {env!r} has no perception mode {mode!r}",
            f"its modes: {', '.join(s.perception_modes)}; set agent.perception or --perception",
        )
    return mode


def make_env(name: str, config: BaseModel) -> Environment:
    """A new environment of id ``name`` built from ``config`` (the whole ``egoagent.config.Config``, which imports
    this module for its ``env`` section: hence the plain type); ``TypeError`` if its factory returns something
    that does not implement the ``Environment`` protocol (naming the missing methods)."""
    from egoagent.agent.domain import Environment

    s = spec(name)
    env = load(s.entry_point)(config)
    if not isinstance(env, Environment):
        need = ("reset", "step", "diagnose", "record")
        missing = [m for m in need if not callable(getattr(env, m, None))]
        raise TypeError(f"{s.entry_point} made a {type(env).__name__} without {', '.join(missing)}")
    return env


def make_task(episode: EpisodeSpec) -> Any:
    """The task of an evaluation episode, made by its environment (``episode_entry`` or ``task_entry``)."""
    s = spec(episode.env)
    if s.episode_entry:
        return load(s.episode_entry)(episode)
    if s.task_entry:
        return load(s.task_entry)(episode.task_type, episode.seed)
    raise UserError(f"environment {s.name!r} registers no way to make its tasks")


register(
    EnvSpec(
        "alfred",
        "egoagent.domains.alfred.env:make_env",
        "alfred",
        "egoagent's ALFRED household simulator (floor-plan tasks)",
        episode_entry="egoagent.domains.alfred.env:make_task",
        language_goals=True,
        perception_modes=("oracle", "gt-frames", "learned"),
    )
)
register(
    EnvSpec(
        "babyai",
        "egoagent.domains.babyai.env:make_env",
        "babyai",
        "BabyAI grid worlds (Farama minigrid's BabyAI-*-v0 levels)",
        task_entry="egoagent.domains.babyai.env:make_task",
        # minigrid's own egocentric 7x7 symbolic view, read as it is: no frames to perceive from
        perception_modes=("oracle",),
    )
)


class EnvConfig(BaseModel):
    """Which environment an episode runs in (and so which domain solves it)."""

    model_config = ConfigDict(extra="forbid")

    name: str = Field("alfred", description="a registered environment id (egoagent.envs): alfred, babyai")

    @field_validator("name")
    @classmethod
    def _registered(cls, v: str) -> str:
        if v not in ENVS:
            raise ValueError(f"unknown environment {v!r}; known environments: {', '.join(known())}")
        return v
