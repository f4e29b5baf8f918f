"""`egoagent plan DOMAIN PROBLEM --planner NAME`: solve a PDDL problem and print the plan and the timing split;
`egoagent planners`: the planner names."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from egoagent.errors import UserError


def register(app: typer.Typer) -> None:
    @app.command("planners")
    def planners_cmd() -> None:
        """List the planner names --planner and planner.name accept: the project's, then unified-planning's."""
        from egoagent.planning.planners import PLANNERS

        for s in PLANNERS:
            typer.echo(f"{s.name:<16} {s.description}")
        for name in PLANNERS.available()[len(PLANNERS.known()) :]:
            typer.echo(f"{name:<16} unified-planning's own path")

    @app.command("plan")
    def plan_cmd(
        domain: Annotated[Path, typer.Argument(help="PDDL domain file (e.g. pddl/alfred.pddl)")],
        problem: Annotated[Path, typer.Argument(help="PDDL problem file")],
        planner: Annotated[
            str,
            typer.Option(
                "--planner", help="fast-downward, pyperplan, or up:NAME (`egoagent planners` lists them)"
            ),
        ] = "fast-downward",
        timeout: Annotated[float, typer.Option("--timeout", help="seconds for the call")] = 30.0,
        save_pddl: Annotated[
            Path | None, typer.Option("--save-pddl", help="keep the written domain and problem here")
        ] = None,
        as_json: Annotated[bool, typer.Option("--json", help="print the call record as JSON")] = False,
        goal: Annotated[
            str | None,
            typer.Option(
                "--goal",
                help="a PDDL goal formula to solve instead of the problem's :goal "
                "(and/or/not/imply/exists/forall over the domain's predicates)",
            ),
        ] = None,
    ) -> None:
        """Solve a PDDL problem with a planner chosen by name; prints the plan and build/write/translate/search times."""
        from egoagent.planning.config import PlannerConfig
        from egoagent.planning.dispatch import plan, resolve
        from egoagent.planning.ground import check_goal
        from egoagent.planning.pddl import load_domain, load_problem

        if not 0 < timeout < float("inf"):  # also refuses nan
            raise UserError(f"--timeout {timeout} must be a positive number of seconds")
        resolve(planner)
        dom = load_domain(domain)
        spec = load_problem(problem)
        if goal is not None:
            spec.goal = goal
        check_goal(dom, spec.objects, spec.goal)
        cfg = PlannerConfig(
            name=planner,
            timeout_s=timeout,
            validate_plans=True,
            save_pddl_dir=str(save_pddl) if save_pddl else None,
        )
        call = plan(spec, cfg, domain=domain)
        if as_json:
            typer.echo(json.dumps(call.to_json()))
        else:
            typer.echo(f"{call.status}" + (f": {call.reason}" if call.reason else ""))
            for step in call.plan:
                typer.echo(f"({' '.join(step)})")
            split = " ".join(f"{k} {v:.3f}s" for k, v in call.times.items())
            own = f", planner's own {call.planner_time:.3f}s" if call.planner_time else ""
            typer.echo(f"times: {split}{own}; validated: {call.validated}")
            if call.pddl_dir:
                typer.echo(f"pddl: {call.pddl_dir}")
        if call.status != "solved":
            raise typer.Exit(1)
