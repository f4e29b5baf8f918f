"""What every command shares: the --config and --set options, how they become a Config, and the console."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console, ConsoleDimensions

from egoagent.config import Config, load_config

ConfigOpt = Annotated[
    Path | None, typer.Option("--config", help="YAML config file (default: configs/default.yaml)")
]
SetOpt = Annotated[
    list[str] | None, typer.Option("--set", help="override a config key, e.g. --set planner.name=pyperplan")
]


def make_config(config: Path | None, overrides: list[str] | None) -> Config:
    return load_config(config, overrides or [])


def world_overrides(set_: list[str] | None, env: str | None, perception: str | None) -> list[str]:
    """The --set overrides, then those of --env and --perception, each checked first (unknown: one line, exit 2)."""
    overrides = list(set_ or [])
    if env is not None:
        from egoagent import envs

        envs.spec(env)  # an unknown environment lists the known ones
        overrides.append(f"env.name={env}")
    if perception is not None:
        from egoagent.perception.modes import check_mode

        overrides.append(f"agent.perception={check_mode(perception)}")
    return overrides


# How wide a console that is not a terminal lays out what has a width (tables); printed lines are never wrapped.
PIPE_WIDTH = 240


class WholeLineConsole(Console):
    """A rich console whose lines stay whole when its output is not a terminal (a file, a pipe, a CI log).

    rich wraps at 80 columns when it finds no terminal; here a line printed to a file is never wrapped (rich's
    soft wrap), and tables are laid out ``PIPE_WIDTH`` wide, unless ``COLUMNS`` says otherwise. Whether the output
    is a terminal is asked at each print, so a console made at import time follows a redirected ``sys.stdout``.
    """

    def _piped(self) -> bool:
        return not self.is_terminal and self._width is None and "COLUMNS" not in self._environ

    def print(self, *objects: Any, **kwargs: Any) -> None:
        if self._piped():
            kwargs.setdefault("soft_wrap", True)
        super().print(*objects, **kwargs)

    @property
    def size(self) -> ConsoleDimensions:
        size = super().size
        return ConsoleDimensions(PIPE_WIDTH, size.height) if self._piped() else size

    @size.setter
    def size(self, new_size: tuple[int, int]) -> None:
        self._width, self._height = new_size


def make_console(stderr: bool = False) -> Console:
    """The console every command prints its rich output with."""
    return WholeLineConsole(highlight=False, stderr=stderr)
