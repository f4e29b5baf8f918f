"""Batch runs: episodes in worker processes, each saved as it finishes, resumable after a kill, errors recorded.

``run_batch`` takes the episode list, the config and a run directory. Workers (forked processes) instantiate each
episode's task, resolve its goal (ground truth, or the language module's parse of the description), run the episode
function under a wall-clock guard and save the trace and a small record atomically (see ``store``). An episode that
raises is saved as a failed episode whose trace holds the traceback; a worker that dies is replaced and, after a
second death, its episode is recorded as an error. The episode and task functions are parameters, so tests and
other agents can be plugged in. With ``eval.backend: ray`` the episodes run in Ray actors instead (``ray_backend``:
the same ``execute`` per episode, and the driver writes the run directory).
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from egoagent.config import Config
from egoagent.errors import UserError
from egoagent.evaluation.episodes import EpisodeSpec
from egoagent.evaluation.store import RunDir, config_hash, git_commit
from egoagent.evaluation.worker import (
    EpisodeFn,
    MakeTask,
    WorkerState,
    default_episode_fn,
    default_make_task,
    execute,
    failed_trace,
    make_record,
    preflight,
    stop_for_preflight,
)

ProgressFn = Callable[[dict[str, Any]], None]


_STATE: WorkerState | None = None


def _init_worker(state: WorkerState) -> None:
    global _STATE
    _STATE = state
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    with contextlib.suppress(
        OSError, AttributeError
    ):  # Linux: die with the parent, never linger as an orphan
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def run_one(spec: EpisodeSpec, state: WorkerState) -> dict[str, Any]:
    """Run one episode and save it; returns its record. Never raises for a bad episode."""
    state.run.mark_running(spec.episode_id, True)
    record, trace = execute(spec, state, 1 + state.attempts.get(spec.episode_id, 0))
    state.run.save_episode(record, trace)
    state.run.mark_running(spec.episode_id, False)
    return record


def _preflight() -> str | None:
    assert _STATE is not None, "worker not initialised"
    return preflight(_STATE)


def _work(spec: EpisodeSpec) -> dict[str, Any]:
    assert _STATE is not None, "worker not initialised"
    return run_one(spec, _STATE)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and kill this pool's own worker processes."""
    procs = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        with contextlib.suppress(Exception):
            proc.kill()


@dataclass
class RunResult:
    """What a batch run did: the run directory, the records of all finished episodes, and how many ran now."""

    run: RunDir
    records: list[dict[str, Any]]
    ran: int
    skipped: int
    errors: list[str] = field(default_factory=list)
    nodes: dict[str, int] = field(default_factory=dict)  # Ray backend: episodes run now, by node


def manifest_for(name: str, source: str, config: Config, episodes: list[EpisodeSpec]) -> dict[str, Any]:
    doc = config.model_dump(mode="json")
    doc_for_hash = {k: v for k, v in doc.items() if k != "eval"}
    doc_for_hash["gt_goal"] = config.eval.gt_goal
    return {
        "name": name,
        "source": source,
        "episodes": len(episodes),
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "git_commit": git_commit(),
        "config": doc,
        "config_hash": config_hash(doc_for_hash),
    }


def run_batch(
    episodes: list[EpisodeSpec],
    config: Config,
    out_dir: Path,
    *,
    name: str = "run",
    source: str = "",
    resume: bool = False,
    workers: int | None = None,
    episode_fn: EpisodeFn | None = None,
    make_task: MakeTask | None = None,
    on_done: ProgressFn | None = None,
    parser: Any = None,
) -> RunResult:
    """Run every episode not yet done in ``out_dir``; ``on_done`` is called in the parent with each new record.

    ``episode_fn``, ``make_task`` and ``parser`` (an object with ``parse(text)``) default to the agent, the
    simulator's task generator and the language module.
    """
    if not episodes:
        raise UserError("no episodes to run", "check --suite/--tasks and --limit")
    ids = [e.episode_id for e in episodes]
    if len(set(ids)) != len(ids):
        raise UserError("the episode list names an episode twice", "give each episode a distinct id")
    if config.eval.backend == "ray":
        from egoagent.evaluation import ray_backend

        ray_backend.require_ray()  # before anything is written: without Ray, say how to install it
    run = RunDir(out_dir)
    fresh = not run.exists()
    run.start(manifest_for(name, source, config, episodes), episodes, resume)
    if (
        episode_fn is None
    ):  # import the agent once, before forking, so workers share it instead of each importing
        import egoagent.agent.episode  # noqa: F401
        import egoagent.planning.dispatch  # noqa: F401
    run.clear_running()
    done = run.done_ids()
    todo = [e for e in episodes if e.episode_id not in done]
    skipped = len(episodes) - len(todo)
    state = WorkerState(
        config,
        run,
        episode_fn or default_episode_fn,
        make_task or default_make_task,
        parser,
        parser is not None,
    )
    if config.eval.backend == "ray" and todo:
        ran, nodes = ray_backend.run_on_ray(todo, state, fresh=fresh, workers=workers, on_done=on_done)
        return RunResult(run, run.records(), ran, skipped, nodes=nodes)
    n_workers = max(1, min(workers or config.eval.workers, len(todo) or 1))
    deaths = state.attempts  # forked workers see it: a re-run episode's record says it was retried
    ran = 0
    ctx = multiprocessing.get_context("fork")
    while todo:
        by_future: dict[Future[dict[str, Any]], EpisodeSpec] = {}
        broken = False
        pool = ProcessPoolExecutor(n_workers, mp_context=ctx, initializer=_init_worker, initargs=(state,))
        try:
            problem = pool.submit(_preflight).result()
            if problem:
                stop_for_preflight(run, fresh, problem)
            for spec in todo:
                by_future[pool.submit(_work, spec)] = spec
            pending = set(by_future)
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    try:
                        record = fut.result()
                    except BrokenProcessPool:
                        broken = True
                        continue
                    ran += 1
                    if on_done:
                        on_done(record)
        except BaseException:
            _stop(pool)  # Ctrl-C or a failing callback: stop the workers now; finished episodes are saved
            raise
        pool.shutdown(wait=True)
        done = run.done_ids()
        todo = [e for e in todo if e.episode_id not in done]
        if not broken:
            break
        # A worker died: blame the episodes that were running (not the queued ones); twice blamed is an error.
        in_flight = run.running_ids()
        run.clear_running()
        for spec in todo:
            if spec.episode_id not in in_flight:
                continue
            deaths[spec.episode_id] = deaths.get(spec.episode_id, 0) + 1
            if deaths[spec.episode_id] >= 2:
                err = {
                    "type": "WorkerDied",
                    "message": "the worker process running this episode died",
                    "traceback": "",
                }
                trace = failed_trace(spec, None, config, "other", err, 0.0)
                record = make_record(spec, trace, {}, err, 0.0, deaths[spec.episode_id])
                run.save_episode(record, trace)
                ran += 1
                if on_done:
                    on_done(record)
        todo = [e for e in todo if deaths.get(e.episode_id, 0) < 2]
    return RunResult(run, run.records(), ran, skipped)
