"""`egoagent run` (solve one task, live progress, trace) and `egoagent trace show|validate`."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table
from rich.text import Text

from egoagent.cli.common import ConfigOpt, SetOpt, make_config, make_console, world_overrides
from egoagent.errors import UserError

console = make_console()


def _unsure(message: str) -> None:
    """How ``egoagent run`` says a description was read with low confidence (``egoagent.tasks.make_task``)."""
    head = "unsure how to read the task"
    if message.startswith(head):
        console.print(Text.assemble((head, "yellow"), message[len(head) :]))
    else:
        console.print(Text(message, style="yellow"))


def _progress(verbose: bool):  # noqa: ANN202
    state = {"steps": 0, "failures": 0}

    def listen(event: str, data: dict[str, Any]) -> None:
        if event == "plan":
            call = data["call"]
            n = len(data["plan"])
            status = call["status"]
            colour = {"solved": "green", "unsolvable": "yellow"}.get(status, "red")
            total = call["times"].get("total", 0.0)
            console.print(
                f"[bold]iter {data['index']:>3}[/] {data['mode']:<7} [{colour}]{status:<10}[/] "
                f"{n:>3} plan steps  planner {total:5.2f} s  | steps {state['steps']:>4}  failures {state['failures']}"
            )
            if verbose and n:
                console.print("          " + "; ".join(data["plan"]), style="dim")
        elif event == "step":
            state["steps"] = data["index"]
            if not data["success"]:
                state["failures"] += 1
                console.print(
                    f"          [red]failed[/] {data['action']}({data['target'] or ''}): {data['error']}",
                    style="dim",
                )
        elif event == "stage" and data["of"] > 1:  # an ordered goal's stage ("A, then B")
            console.print(f"          [green]stage {data['index'] + 1} of {data['of']} achieved[/]")
        elif event == "skill_error":
            console.print(f"          [red]cannot execute[/] {data['step']}: {data['error']}", style="dim")

    return listen


def _file_name(task_id: str) -> str:
    """A trace file name for a task id (``BossLevel/3`` -> ``BossLevel__3``; ALFRED's ids are kept as they are)."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in task_id.replace("/", "__"))


def register(app: typer.Typer) -> None:
    trace_app = typer.Typer(help="Read episode traces.", no_args_is_help=True)
    app.add_typer(trace_app, name="trace")

    @app.command("run")
    def run(
        task: Annotated[
            str,
            typer.Option(
                "--task",
                help="ALFRED: description, type:Obj:Recep, PDDL goal, suite/N or task.json; "
                "--env babyai: a level, e.g. BabyAI-BossLevel-v0",
            ),
        ],
        scene: Annotated[str | None, typer.Option("--scene", help="floor plan, e.g. FloorPlan1")] = None,
        seed: Annotated[int, typer.Option("--seed", help="placement seed")] = 0,
        planner: Annotated[str | None, typer.Option("--planner", help="planner engine name")] = None,
        config: ConfigOpt = None,
        set_: SetOpt = None,
        trace: Annotated[Path | None, typer.Option("--trace", help="where to write the JSON trace")] = None,
        save_pddl: Annotated[
            Path | None, typer.Option("--save-pddl", help="keep every PDDL domain/problem here")
        ] = None,
        max_steps: Annotated[int | None, typer.Option("--max-steps", help="primitive step limit")] = None,
        verbose: Annotated[bool, typer.Option("--verbose", "-v", help="print every plan")] = False,
        env: Annotated[
            str | None, typer.Option("--env", help="environment (env.name): alfred (the default) or babyai")
        ] = None,
        perception: Annotated[
            str | None,
            typer.Option("--perception", help="agent.perception: oracle (the default), gt-frames or learned"),
        ] = None,
    ) -> None:
        """Solve one task by egocentric planning; exit 0 if achieved, 1 if not, 2 on bad input."""
        from egoagent.planning.planners import check_planner
        from egoagent.tasks import make_task

        overrides = world_overrides(set_, env, perception)
        if planner:
            overrides.append(f"planner.name={planner}")
        if save_pddl:
            overrides.append(f"planner.save_pddl_dir={save_pddl}")
        if max_steps is not None:
            overrides.append(f"sim.max_steps={max_steps}")
        # The cheap checks first, before any model loads: the config (environment, perception mode and every
        # key), the planner's name, then the task (its scene before a description is read).
        cfg = make_config(config, overrides)
        check_planner(cfg.planner.name)
        spec = make_task(task, scene, seed, cfg, unsure=_unsure)
        if cfg.env.name == "alfred":
            console.print(
                f"[bold]{spec.task_type}[/] on {spec.floor_plan} (seed {spec.seed}), planner {cfg.planner.name}\n"
                f"goal: {spec.goal}"
            )
        else:  # another environment names its task (a level) and seed; its goal comes from the environment
            console.print(
                f"[bold]{spec.task_id}[/] ({cfg.env.name}, seed {seed}), planner {cfg.planner.name}"
            )
        from egoagent.agent.episode import run_episode
        from egoagent.agent.trace import write_trace

        doc = run_episode(spec, cfg, listener=_progress(verbose))
        r = doc["result"]
        if cfg.env.name != "alfred":
            console.print(f"goal: {doc['goal']}")
        out = trace or Path("results") / "runs" / f"{_file_name(spec.task_id)}.json"
        try:
            write_trace(doc, out)
            unwritten = None
        except UserError as e:  # the result is still printed; the error (exit 2) comes after it
            unwritten = e
        gc = r["goal_conditions"]
        verdict = (
            "[green]SUCCESS[/]" if r["success"] else f"[red]FAILED[/] ({r['failure_mode']}: {r['reason']})"
        )
        t = r["times"]
        console.print(
            f"{verdict}  goal conditions {gc['met']}/{gc['total']}  path {r['path_length']} steps "
            f"(expert {r['expert_path_length']})  failures {r['failures']}  iterations {len(doc['iterations'])}\n"
            f"time {t['total']:.2f} s (simulator {t['simulator']:.2f}, planning {t['planning']:.2f}, "
            f"agent {t['agent']:.2f})\ntrace: {out if unwritten is None else 'not written'}"
        )
        if unwritten is not None:
            raise unwritten
        raise typer.Exit(0 if r["success"] else 1)

    @trace_app.command("show")
    def show(path: Annotated[Path, typer.Argument(help="trace JSON file")], steps: bool = False) -> None:
        """Print a trace readably: task, each iteration with its plan, and the result (exit 2 if it is no trace)."""
        from egoagent.agent.trace import read_valid_trace

        doc = read_valid_trace(path)  # what follows may rely on the schema's types
        task, r = doc["task"], doc["result"]
        where = (
            f" {task.get('task_type')} on {task['floor_plan']}"
            if "floor_plan" in task
            else f" ({(doc['config'].get('env') or {}).get('name', '?')})"
        )
        console.print(Text.assemble((str(task.get("task_id")), "bold"), where))
        console.print(Text(f"goal: {doc.get('goal', task.get('goal'))}"))
        tab = Table("iter", "mode", "status", "plan", "planner s", "at step")
        for it in doc["iterations"]:
            call = it["call"]
            plan = "; ".join(it["plan"]) or call.get("reason", "")
            cells = (
                str(it["index"]),
                it["mode"],
                call["status"],
                plan[:100],
                f"{call['times'].get('total', 0):.2f}",
                str(it.get("steps_before", "")),
            )
            tab.add_row(*(Text(c) for c in cells))
        console.print(tab)
        if steps:
            for s in doc["steps"]:
                mark = "ok " if s["success"] else "ERR"
                line = f"{mark} {s.get('index', '')!s:>4} {s['action']} {s.get('target') or ''} {s.get('error') or ''}"
                console.print(Text(line))
        try:
            console.print(Text(json.dumps(r, indent=1)))
        except (RecursionError, ValueError):
            raise UserError(f"trace {path} has a result too deeply nested to print") from None

    @trace_app.command("validate")
    def validate(path: Annotated[Path, typer.Argument(help="trace JSON file")]) -> None:
        """Check a trace against the published JSON Schema (egoagent/schemas/trace.schema.json); exit 2 if invalid.

        An invalid trace gets one error line on stderr (its first problem); every problem is listed on stdout.
        """
        from egoagent.agent.trace import read_trace, validation_errors

        doc = read_trace(path)
        errors = validation_errors(doc)
        if errors:
            for e in errors[:20]:
                typer.echo(f"invalid: {e}")
            if len(errors) > 20:
                typer.echo(f"invalid: ... and {len(errors) - 20} more")
            more = f" (and {len(errors) - 1} more, listed above)" if len(errors) > 1 else ""
            raise UserError(f"trace {path} is not a valid trace: {errors[0]}{more}")
        typer.echo(f"{path}: valid (schema version {doc.get('schema_version')})")
