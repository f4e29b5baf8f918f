"""`egoagent parse`: a free-form task description -> task type, parameters and PDDL goal."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from egoagent.cli.common import ConfigOpt, SetOpt, make_config
from egoagent.errors import UserError


def register(app: typer.Typer) -> None:
    @app.command()
    def parse(
        text: Annotated[
            str | None, typer.Argument(help='the description, e.g. "Put a heated apple in the garbage can."')
        ] = None,
        as_json: Annotated[bool, typer.Option("--json", help="print one JSON object")] = False,
        batch: Annotated[
            Path | None,
            typer.Option("--batch", help="read one description a line; write one JSON object a line"),
        ] = None,
        config: ConfigOpt = None,
        set_: SetOpt = None,
    ) -> None:
        """Read a task description: prints the task type, its parameters and the PDDL goal."""
        from egoagent.language.parser import load_parser

        cfg = make_config(config, set_).language
        if batch is not None:
            if text is not None:
                raise UserError("give either a description or --batch FILE, not both")
            if not batch.exists():
                raise UserError(
                    f"batch file {batch} does not exist", "give a text file with one description a line"
                )
            try:
                # A line ends at a newline only: str.splitlines would also cut at vertical tabs and Unicode
                # separators, turning one long line into hundreds of descriptions with wrong line numbers.
                # (read without Python's newline translation, which would also end a line at a lone \r)
                with batch.open(newline="") as f:
                    lines = [ln.removesuffix("\r") for ln in f.read().split("\n")]
                if lines and lines[-1] == "":
                    lines.pop()
            except UnicodeDecodeError:
                raise UserError(f"batch file {batch} is not UTF-8 text") from None
            except OSError as e:
                raise UserError(f"cannot read batch file {batch}: {e.strerror or type(e).__name__}") from None
            parser = load_parser(cfg)
            for i, line in enumerate(lines, 1):
                try:
                    typer.echo(parser.parse(line).dumps())
                except UserError as e:
                    typer.echo(json.dumps({"line": i, "error": str(e)}))
            return
        if text is None:
            raise UserError(
                "no description given", 'write egoagent parse "put a mug in the sink" or use --batch FILE'
            )
        r = load_parser(cfg).parse(text)
        if as_json:
            typer.echo(r.dumps())
            return
        d = r.to_json()
        unsure = r.confidence < cfg.min_confidence
        typer.echo(f"task type:   {r.task_type}" + ("   (unsure)" if unsure else ""))
        for k, v in d["pddl_params"].items():
            typer.echo(f"  {k + ':':16s} {v}")
        typer.echo(f"goal:        {d['goal']}")
        typer.echo(f"confidence:  {r.confidence:.2f}")
        if unsure and r.alternatives:
            typer.echo(f"I am not sure (confidence below {cfg.min_confidence}); other readings:")
            for a in r.alternatives:
                p = a.params
                args = ", ".join(f"{k}={v}" for k, v in a.to_json()["pddl_params"].items() if v)
                typer.echo(f"  {a.confidence:.2f}  {a.task_type}({args})")
            del p
