"""`egoagent run` (solve one task, live progress, trace) and `egoagent trace show|validate`."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.table import Table
from rich.text import Text

from egoagent.cli.common import ConfigOpt, SetOpt, make_config, make_console, world_overrides
from egoagent.errors import UserError

console = make_console()


def resolve_task(text: str, scene: str | None, seed: int, config: Any) -> tuple[Any, str | None]:
    """A TaskSpec from what the user typed, and the goal parsed from language (None when the task has its own).

    Accepted: a task JSON file; a suite id (``smoke/3``); a structured goal (``type:Object:Receptacle``); a PDDL goal
    (``(exists ...)``, on ``--scene``); or an English description, parsed by the language module.
    """
    from egoagent.catalogue import REQUIRED_PARAMS, parse_structured_goal
    from egoagent.sim import tasks
    from egoagent.sim.api import TaskSpec

    text = text.strip()
    if not text:
        raise UserError(
            "--task is empty", "give a description, a structured goal, a suite id or a task JSON file"
        )
    p = Path(text)
    if text.endswith(".json"):
        if not p.exists():
            raise UserError(f"task file {p} does not exist")
        if not p.is_file():
            raise UserError(f"task file {p} is not a file")
        try:
            task = TaskSpec.model_validate_json(p.read_bytes())
        except ValueError as e:
            first = str(e).splitlines()[:3]
            raise UserError(f"task file {p} is not a valid task: {' '.join(first)}") from None
        from egoagent.sim.placement import check_world
        from egoagent.sim.scenes import load_scene as load_floor_plan

        try:  # the placement too, before the simulator builds a world on it
            check_world(
                task.world, task.floor_plan, [r.id for r in load_floor_plan(task.floor_plan).receptacles]
            )
        except UserError as e:
            raise UserError(f"task file {p}: {e.problem}", e.fix) from None
        return task, None
    m = re.fullmatch(r"([a-z_]+)/(\d+)", text)
    if m and len(m.group(2)) > 9:
        raise UserError(
            f"suite episode number {m.group(2)[:20]}... is too large", "`egoagent suites list` counts them"
        )
    if m:
        from egoagent.evaluation.suites import get_task

        return get_task(m.group(1), int(m.group(2))), None
    head = text.split(":", 1)[0]
    if ":" in text and head in REQUIRED_PARAMS:
        task_type, params = parse_structured_goal(text)
        return tasks.task_from_params(
            scene or default_floor_plan(task_type, params), task_type, params, seed
        ), None
    if text.startswith("("):
        if not scene:
            raise UserError("a PDDL goal needs --scene", "add e.g. --scene FloorPlan1")
        return tasks.task_from_goal(scene, text, seed), None
    from egoagent.language.parser import load_parser

    parsed = load_parser(config.language).parse(text)
    if parsed.confidence < config.language.min_confidence:
        alts = "; ".join(f"{a.task_type} ({a.confidence:.2f})" for a in parsed.alternatives[:3])
        console.print(
            f"[yellow]unsure how to read the task[/] (confidence {parsed.confidence:.2f}); alternatives: {alts}"
        )
    floor_plan = scene or default_floor_plan(parsed.task_type, parsed.params)
    task = tasks.task_from_params(floor_plan, parsed.task_type, parsed.params, seed)
    task = task.model_copy(update={"description": text})
    return task, None


def default_floor_plan(task_type: str, params: Any) -> str:
    """The first floor plan (in ALFRED's order) whose room allows the task type and that holds its classes."""
    from egoagent.catalogue import alfred_goal
    from egoagent.sim import vocab
    from egoagent.sim.scenes import list_scenes, load_scene

    goal = alfred_goal(task_type, params)
    rooms = vocab.ALL_GOALS_VALID.get(task_type, frozenset(vocab.ROOM_TYPES))
    for name in list_scenes():
        scene = load_scene(name)
        if scene.room in rooms and goal.types <= (scene.object_classes | scene.receptacle_classes()):
            return name
    raise UserError(
        f"no floor plan holds every class of {task_type} ({', '.join(sorted(goal.types))})",
        "name a scene with --scene",
    )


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
        from egoagent import envs

        overrides = world_overrides(set_, env, perception)
        if planner:
            overrides.append(f"planner.name={planner}")
        if save_pddl:
            overrides.append(f"planner.save_pddl_dir={save_pddl}")
        if max_steps is not None:
            overrides.append(f"sim.max_steps={max_steps}")
        cfg = make_config(config, overrides)
        from egoagent.agent.episode import run_episode
        from egoagent.agent.trace import write_trace
        from egoagent.planning.dispatch import resolve

        resolve(cfg.planner.name)  # an unknown planner is bad input: exit 2 before any work
        if cfg.env.name == "alfred":
            spec, goal_text = resolve_task(task, scene, seed, cfg)
            console.print(
                f"[bold]{spec.task_type}[/] on {spec.floor_plan} (seed {spec.seed}), planner {cfg.planner.name}\n"
                f"goal: {goal_text or spec.goal}"
            )
        else:  # another environment names its task (a level) and seed; its goal comes from the environment
            from egoagent.evaluation.episodes import EpisodeSpec

            name = task.strip()
            episode = EpisodeSpec(
                episode_id=f"{cfg.env.name}/{name}/{seed}",
                task_id=name,
                env=cfg.env.name,
                task_type=name,
                seed=seed,
            )
            spec, goal_text = envs.make_task(episode), None
            console.print(
                f"[bold]{spec.task_id}[/] ({cfg.env.name}, seed {seed}), planner {cfg.planner.name}"
            )
        doc = run_episode(spec, cfg, goal_text=goal_text, listener=_progress(verbose))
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
