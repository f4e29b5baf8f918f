"""`egoagent config`: show the effective configuration."""

from __future__ import annotations

import typer
import yaml

from egoagent.cli.common import ConfigOpt, SetOpt, make_config


def register(app: typer.Typer) -> None:
    @app.command("config")
    def config_show(config: ConfigOpt = None, set_: SetOpt = None) -> None:
        """Print the effective configuration (defaults, file, then --set overrides) as YAML."""
        cfg = make_config(config, set_)
        typer.echo(yaml.safe_dump(cfg.model_dump(mode="json"), sort_keys=False), nl=False)
