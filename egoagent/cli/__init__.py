"""The `egoagent` command: one sub-command module per concern, each with a ``register(app)`` function."""

from __future__ import annotations

import errno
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
    "egoagent.cli.plan_cmds",  # plan, planners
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


def one_line(text: str) -> str:
    """``text`` on one line: runs of whitespace become one space, other control characters their escapes."""
    text = " ".join(text.split())
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


_COMMAND: list[typer.core.TyperGroup] = []  # click's command tree, built from `app` once (60 ms a build)


def _command() -> typer.core.TyperGroup:
    if not _COMMAND:
        _COMMAND.append(typer.main.get_group(app))
    return _COMMAND[0]


def main(argv: list[str] | None = None) -> int:
    """Entry point: bad input is one line on stderr and exit code 2, never a traceback."""
    try:
        # without standalone mode, typer.Exit comes back as a code
        rv = _command().main(args=argv, prog_name="egoagent", standalone_mode=False)
    except UserError as e:
        typer.echo(f"error: {one_line(str(e))}", err=True)
        return 2
    except typer.Exit as e:
        return int(e.exit_code or 0)
    except typer.Abort:
        typer.echo("aborted", err=True)
        return 130
    except KeyboardInterrupt:
        typer.echo("interrupted", err=True)
        return 130
    except OSError as e:  # a path the user gave that no file system takes; any other OSError is a bug
        if e.errno != errno.ENAMETOOLONG:
            raise
        name = str(e.filename or "")
        typer.echo(
            f"error: {one_line(f'file name too long for the file system (255 bytes a name): {name[:80]}')}",
            err=True,
        )
        return 2
    except _ClickException as e:  # usage errors (unknown option, missing argument): one line, like any
        if type(e).__name__ == "NoArgsIsHelpError":  # a bare command group: its help is the answer
            e.show()
            return 2
        ctx = getattr(e, "ctx", None)
        hint = f" (see `{ctx.command_path} --help`)" if ctx is not None else ""
        typer.echo(f"error: {one_line(e.format_message())}{hint}", err=True)
        return 2
    return rv if isinstance(rv, int) else 0


if __name__ == "__main__":
    sys.exit(main())
