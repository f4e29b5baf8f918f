"""Options shared by every command (--config, --set) and how they become a Config."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from egoagent.config import Config, load_config

ConfigOpt = Annotated[
    Path | None, typer.Option("--config", help="YAML config file (default: configs/default.yaml)")
]
SetOpt = Annotated[
    list[str] | None, typer.Option("--set", help="override a config key, e.g. --set planner.name=pyperplan")
]


def make_config(config: Path | None, overrides: list[str] | None) -> Config:
    return load_config(config, overrides or [])
