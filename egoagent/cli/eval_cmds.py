"""`egoagent eval` (batch evaluation with a progress bar), `egoagent report` and `egoagent suites`."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markdown import Markdown
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from egoagent.cli.common import ConfigOpt, SetOpt, make_config, make_console, world_overrides
from egoagent.errors import UserError


def _level_episodes(env: str, levels: str | None, seeds: str | None) -> tuple[str, str, list[Any]]:
    """Every level of a non-suite environment (BabyAI) with every seed; a level the environment does not have is
    bad input (its task factory lists the ones it has)."""
    from egoagent import envs
    from egoagent.evaluation.episodes import level_episodes, parse_seeds

    if not levels or not seeds:
        raise UserError(
            f"--env {env} runs --levels with --seeds", "e.g. --levels GoToObj,BossLevel --seeds 0-99"
        )
    names = [x.strip() for x in levels.split(",") if x.strip()]
    if not names:
        raise UserError("--levels names no level", "e.g. --levels GoToObj,BossLevel")
    eps = level_episodes(env, list(dict.fromkeys(names)), parse_seeds(seeds))
    for name in dict.fromkeys(names):  # each level once, before any work
        envs.make_task(next(e for e in eps if e.task_type == name))
    return env, f"{env} levels {','.join(dict.fromkeys(names))} seeds {seeds}", eps


def _episodes(suite: str | None, tasks: Path | None, floor_plans: str | None) -> tuple[str, str, list[Any]]:
    from egoagent.evaluation import suites as S

    if (suite is None) == (tasks is None):
        raise UserError(
            "give exactly one of --suite NAME and --tasks FILE",
            f"suites: {', '.join([*S.SUITES, *S.DERIVED])}",
        )
    plans = S.parse_floor_plans(floor_plans)
    if suite is not None:
        eps = S.load_suite(suite)
        if plans:
            eps = [e for e in eps if e.floor_plan in plans]
        return suite, f"suite {suite}", eps
    assert tasks is not None
    eps, skipped = S.load_task_list(tasks, plans)
    for s in skipped:
        typer.echo(f"warning: task {s['task_id']} skipped: {s['reason']}", err=True)
    return tasks.stem, f"tasks {tasks}", eps


def _warn_if_older(run_dir: Path, resume: bool) -> None:
    from egoagent.evaluation.store import RunDir, git_commit

    run = RunDir(run_dir)
    if resume and run.exists():
        then, now = run.manifest().get("git_commit"), git_commit()
        if then and now and then != now:
            typer.echo(
                f"note: continuing the run in {run_dir} started at commit {then} (now {now}); "
                "delete the directory for a fresh run",
                err=True,
            )


def print_report(md: str) -> None:
    make_console().print(Markdown(md))  # lines stay whole when piped


def register(app: typer.Typer) -> None:
    @app.command("eval")
    def eval_cmd(
        suite: Annotated[
            str | None,
            typer.Option("--suite", help="valid_seen, valid_unseen, new_tasks, smoke, universal, ablation"),
        ] = None,
        tasks: Annotated[Path | None, typer.Option("--tasks", help="JSON-lines ALFRED task list")] = None,
        limit: Annotated[
            int | None, typer.Option("--limit", min=1, help="run only the first N episodes")
        ] = None,
        every: Annotated[
            int | None,
            typer.Option(
                "--every", min=1, help="run every Nth episode (the 1st, the N+1th, ...), before --limit"
            ),
        ] = None,
        workers: Annotated[
            int | None, typer.Option("--workers", min=1, help="worker processes (eval.workers)")
        ] = None,
        config: ConfigOpt = None,
        set_: SetOpt = None,
        out: Annotated[
            Path | None, typer.Option("--out", help="run directory (default: results/<suite>)")
        ] = None,
        resume: Annotated[
            bool, typer.Option("--resume", help="continue the run in --out, skipping finished episodes")
        ] = False,
        gt_goal: Annotated[
            bool, typer.Option("--gt-goal", help="ground-truth goals instead of the language module")
        ] = False,
        floor_plans: Annotated[
            str | None,
            typer.Option("--floor-plans", help="restrict to these floor plans, e.g. 10,219,308,424"),
        ] = None,
        backend: Annotated[
            str | None,
            typer.Option("--backend", help="pool (worker processes, the default) or ray (eval.backend)"),
        ] = None,
        address: Annotated[
            str | None,
            typer.Option(
                "--address", help="ray: join this cluster ('auto' or HOST:PORT); none starts a local one"
            ),
        ] = None,
        env: Annotated[
            str | None, typer.Option("--env", help="environment (env.name): alfred (the default) or babyai")
        ] = None,
        levels: Annotated[
            str | None, typer.Option("--levels", help="--env babyai: levels, e.g. GoToObj,BossLevel")
        ] = None,
        seeds: Annotated[str | None, typer.Option("--seeds", help="with --levels: seeds, e.g. 0-99")] = None,
        perception: Annotated[
            str | None,
            typer.Option("--perception", help="agent.perception: oracle (the default), gt-frames or learned"),
        ] = None,
    ) -> None:
        """Run a suite or task list (ALFRED), or levels with seeds (--env babyai), in worker processes or on a Ray
        cluster; write metrics, tables, a plot and every trace."""
        from egoagent.evaluation.report import markdown_report, write_reports
        from egoagent.evaluation.runner import run_batch

        overrides = world_overrides(set_, env, perception)
        if gt_goal:
            overrides.append("eval.gt_goal=true")
        if workers:
            overrides.append(f"eval.workers={workers}")
        if backend:
            overrides.append(f"eval.backend={backend}")
        if address:
            overrides.append(f"eval.address={json.dumps(address)}")
        cfg = make_config(config, overrides)
        if cfg.eval.backend == "ray":
            from egoagent.evaluation.ray_backend import require_ray

            require_ray()
        if levels is not None or seeds is not None:
            if suite is not None or tasks is not None:
                raise UserError("give --suite/--tasks or --levels/--seeds, not both")
            name, source, eps = _level_episodes(cfg.env.name, levels, seeds)
        else:
            name, source, eps = _episodes(suite, tasks, floor_plans)
            other = sorted({e.env for e in eps} - {cfg.env.name})
            if other:
                raise UserError(
                    f"{source} holds {', '.join(other)} episodes, not {cfg.env.name} ones",
                    f"run it with --env {other[0]}, or give --levels and --seeds",
                )
        if every and every > 1:
            eps, source = eps[::every], f"{source}, one episode in {every}"
        if limit:
            eps = eps[:limit]
        run_dir = out or Path(cfg.eval.out_dir) / name
        _warn_if_older(run_dir, resume)
        stats = {"done": 0, "ok": 0}
        with Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("SR {task.fields[sr]}"),
            TimeElapsedColumn(),
            TextColumn("ETA"),
            TimeRemainingColumn(),
            console=make_console(),
        ) as bar:
            job = bar.add_task(name, total=len(eps), sr="-")

            def on_done(record: dict[str, Any]) -> None:
                stats["done"] += 1
                stats["ok"] += int(bool(record["success"]))
                bar.update(job, advance=1, sr=f"{100 * stats['ok'] / stats['done']:.1f}%")

            t0 = time.perf_counter()
            res = run_batch(eps, cfg, run_dir, name=name, source=source, resume=resume, on_done=on_done)
            if res.skipped:
                bar.update(job, completed=len(eps))
        metrics = write_reports(res.run)
        print_report(markdown_report(metrics, name))
        typer.echo(
            f"{res.ran} episode(s) run in {time.perf_counter() - t0:.0f} s, {res.skipped} already done; "
            f"results in {run_dir}/"
        )
        if res.nodes:
            typer.echo(f"{len(res.nodes)} node(s) ran them:")
            for node, n in sorted(res.nodes.items(), key=lambda kv: (-kv[1], kv[0])):
                typer.echo(f"    {node}: {n} episode(s)")

    @app.command("report")
    def report_cmd(
        run_dirs: Annotated[
            list[Path],
            typer.Argument(help="a run directory, a directory of runs (ablations), or several runs"),
        ],
        html: Annotated[
            Path | None,
            typer.Option(
                "--html", help="also write the run's report as one self-contained page, e.g. report.html"
            ),
        ] = None,
        details: Annotated[
            int,
            typer.Option(
                "--details",
                min=0,
                help="--html: failed episodes shown with their strip of frames or plan and steps "
                "(a strip replays its episode: seconds to a minute each)",
            ),
        ] = 4,
        strip: Annotated[
            int,
            typer.Option("--strip", min=1, help="--html: frames in each strip (as `trace video --strip`)"),
        ] = 6,
    ) -> None:
        """Print a run's tables again (refreshing its metrics files); for a directory of runs, one row per run; for
        several runs, the per-type SR and GC of each side by side. --html also writes the run's page: metrics,
        per-type table and chart, failure modes, and every episode (sortable, filterable), the failed ones with
        their trace and their strip of frames (camera runs) or their plan and steps (oracle runs)."""
        from egoagent.evaluation.report import (
            comparison,
            markdown_report,
            per_type_side_by_side,
            write_reports,
        )
        from egoagent.evaluation.store import RunDir

        if html is not None:
            if len(run_dirs) > 1 or not RunDir(run_dirs[0]).exists():
                raise UserError(
                    "--html writes the page of one run",
                    "give one directory `egoagent eval` wrote, e.g. results/smoke",
                )
            if not html.parent.is_dir():
                raise UserError(
                    f"directory {html.parent} does not exist", "give --html a path in an existing directory"
                )
        if len(run_dirs) > 1:
            runs = [RunDir(p) for p in run_dirs]
            for r in runs:
                r.manifest()  # a UserError for a directory that holds no run
            print_report("Figures in percent.\n\n" + per_type_side_by_side(runs))
            return
        run_dir = run_dirs[0]
        run = RunDir(run_dir)
        if run.exists():
            metrics = write_reports(run)
            print_report(markdown_report(metrics, str(metrics["run"]["name"] or run_dir.name)))
            if html is not None:
                from egoagent.evaluation.html_report import write_html

                page = write_html(run, metrics, html, details=details, strip_frames=strip)
                shown = f"{page.detailed} of {page.failed} failed episodes in detail"
                shown += f", {page.strips} with a strip" if page.strips else ""
                shown += f" ({page.strip_errors} strips could not be drawn)" if page.strip_errors else ""
                typer.echo(f"wrote {html} ({page.episodes} episodes; {shown})")
            return
        md, _ = comparison(run_dir)
        print_report(f"## {run_dir.name}\n\nFigures in percent.\n\n" + md)

    suites_app = typer.Typer(
        help="Evaluation suites: list them, or regenerate their files.", no_args_is_help=True
    )
    app.add_typer(suites_app, name="suites")

    @suites_app.command("list")
    def suites_list() -> None:
        """Each suite with its episode count and task-type mix."""
        from collections import Counter

        from egoagent.evaluation.suites import DERIVED, SUITES, load_suite

        for name in (*SUITES, *DERIVED):
            eps = load_suite(name)
            mix = Counter(e.task_type for e in eps)
            plans = len({e.floor_plan for e in eps})
            typer.echo(f"{name}: {len(eps)} episodes on {plans} floor plans")
            for t, n in mix.items():
                typer.echo(f"    {t}: {n}")

    @suites_app.command("generate")
    def suites_generate(
        names: Annotated[list[str] | None, typer.Argument(help="suites to write (default: all)")] = None,
        alfred_valid_seen: Annotated[
            Path, typer.Option("--alfred-valid-seen", help="ALFRED's valid_seen task list (for valid_seen)")
        ] = Path("../shared/data/alfred_language/valid_seen.jsonl"),
    ) -> None:
        """Rebuild the suite files under egoagent/data/suites/ (deterministic; commit the result)."""
        from egoagent.evaluation.suites import SUITES, write_suites

        for name, n in write_suites(names or SUITES, alfred_valid_seen).items():
            typer.echo(f"{name}: {n} episodes")
