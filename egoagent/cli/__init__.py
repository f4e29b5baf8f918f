"""The `egoagent` command: one sub-command module per concern, each with a ``register(app)`` function."""

from __future__ import annotations

import importlib
import sys

import typer

from egoagent.errors import UserError

try:  # typer >= 0.29 vendors click
    from typer._click.exceptions import ClickException as _ClickException
except ImportError:  # pragma: no cover
    from click.exceptions import ClickException as _ClickException  # type: ignore[assignment]

app = typer.Typer(
    name="egoagent",
    help="Egocentric planning for embodied agents: solve household tasks in partially observed homes.",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
)


@app.callback()
def _root() -> None:
    """Egocentric planning for embodied agents: solve household tasks in partially observed homes."""


# Each module registers its commands on `app`.
COMMAND_MODULES = (
    "egoagent.cli.run_cmds",  # run, trace
    "egoagent.cli.plan_cmds",  # plan
    "egoagent.cli.sim_cmds",  # scenes, tasks
    "egoagent.cli.language_cmds",  # parse
    "egoagent.cli.eval_cmds",  # eval, report
    "egoagent.cli.config_cmds",  # config
)

for _name in COMMAND_MODULES:
    try:
        _mod = importlib.import_module(_name)
    except ModuleNotFoundError as _e:  # a concern not built yet
        if _e.name != _name:
            raise
        continue
    _mod.register(app)


def main(argv: list[str] | None = None) -> int:
    """Entry point: bad input is one line on stderr and exit code 2, never a traceback."""
    try:
        rv = app(args=argv, standalone_mode=False)  # without standalone mode, typer.Exit comes back as a code
    except UserError as e:
        typer.echo(f"error: {e}", err=True)
        return 2
    except typer.Exit as e:
        return int(e.exit_code or 0)
    except typer.Abort:
        typer.echo("aborted", err=True)
        return 130
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        return 130
    except _ClickException as e:  # usage errors (unknown option, missing argument): one line, as any bad input
        ctx = getattr(e, "ctx", None)
        hint = f" (see `{ctx.command_path} --help`)" if ctx is not None else ""
        message = " ".join(e.format_message().split())
        typer.echo(f"error: {message}{hint}", err=True)
        return 2
    return rv if isinstance(rv, int) else 0


if __name__ == "__main__":
    sys.exit(main())
