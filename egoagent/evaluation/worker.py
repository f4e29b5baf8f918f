"""One episode's work, whichever backend runs it: make its task, resolve its goal, run it under a wall-clock guard,
and turn the outcome into its record and trace. Nothing here writes the run directory: the process pool's workers
(``runner``) and the Ray actors (``ray_backend``) hand the record and trace to whoever saves them.
"""

from __future__ import annotations

import contextlib
import os
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from typing import Any

from egoagent import envs
from egoagent.catalogue import alfred_goal
from egoagent.config import Config
from egoagent.errors import UserError
from egoagent.evaluation.episodes import EpisodeSpec
from egoagent.evaluation.store import RunDir
from egoagent.goals import Goal
from egoagent.processes import alarm
from egoagent.sim.api import TaskSpec
from egoagent.task_params import TaskParams

EpisodeFn = Callable[..., dict[str, Any]]  # (task, config, *, goal_text=None) -> trace
MakeTask = Callable[[EpisodeSpec], TaskSpec]


class EpisodeTimeout(BaseException):
    """Raised in a worker when an episode outlives its wall-clock guard (a BaseException so nothing swallows it)."""


def default_episode_fn(task: TaskSpec, config: Config, *, goal_text: str | None = None) -> dict[str, Any]:
    """The egocentric agent (``egoagent.agent.episode.run_episode``)."""
    from egoagent.agent.episode import run_episode

    return run_episode(task, config, goal_text=goal_text)


def default_make_task(spec: EpisodeSpec) -> TaskSpec:
    """Instantiate the episode with its environment's task factory (ALFRED: the simulator's task generator)."""
    return envs.make_task(spec)


@dataclass
class WorkerState:
    config: Config
    run: RunDir
    episode_fn: EpisodeFn
    make_task: MakeTask
    parser: Any = None
    parser_loaded: bool = False
    attempts: dict[str, int] = field(default_factory=dict)  # episode id -> deaths of a worker running it


def _deadline(seconds: float) -> contextlib.AbstractContextManager[None]:
    return alarm(seconds, lambda: EpisodeTimeout(f"episode exceeded its wall-clock guard of {seconds:.0f} s"))


def resolve_goal(spec: EpisodeSpec, state: WorkerState) -> tuple[str | None, dict[str, Any]]:
    """The goal handed to the agent (None: the task's own ground-truth goal) and what the language module said."""
    if state.config.eval.gt_goal:
        return None, {"source": "ground_truth"}
    if not envs.spec(spec.env).language_goals:  # the environment gives the goal itself (BabyAI's mission)
        return None, {"source": "environment"}
    if not state.parser_loaded:
        from egoagent.language.parser import load_parser

        try:
            state.parser = load_parser(state.config.language)
        except Exception as e:  # noqa: BLE001 - keep the failure: every episode reports it without reloading
            state.parser = e
        state.parser_loaded = True
    if isinstance(state.parser, Exception):
        raise state.parser
    info: dict[str, Any] = {"source": "language", "description": spec.description}
    try:
        parsed = state.parser.parse(spec.description)
        goal = alfred_goal(parsed.task_type, parsed.params) if parsed.goal is None else parsed.goal
        goal_text = goal if isinstance(goal, str) else goal.to_pddl()
    except UserError as e:
        info.update(correct=False, error=str(e))
        return "", info
    try:  # compare in one normal form: the goal ALFRED's definition gives the parsed type and parameters
        canonical = alfred_goal(parsed.task_type, parsed.params).to_pddl()
    except (UserError, TypeError, AttributeError):
        canonical = goal_text
    info.update(
        task_type=parsed.task_type,
        params=vars(parsed.params) if parsed.params is not None else None,
        confidence=getattr(parsed, "confidence", None),
        goal=goal_text,
        correct=parsed.task_type == spec.task_type and canonical == spec.goal_pddl(),
    )
    return goal_text, info


def _trace_version() -> int | None:
    with contextlib.suppress(Exception):
        from egoagent.agent.trace import SCHEMA_VERSION

        return int(SCHEMA_VERSION)
    return None


def failed_trace(
    spec: EpisodeSpec,
    task: TaskSpec | None,
    config: Config,
    mode: str,
    error: dict[str, str] | None,
    elapsed: float,
) -> dict[str, Any]:
    """A trace (in the agent's trace schema) for an episode that did not run to its end: it raised, outlived its
    wall-clock guard, or the language module gave no goal. ``result.error`` holds the traceback."""
    try:
        goal = alfred_goal(spec.task_type, spec.task_params())
        # a goal over every object of a class counts its conditions in the world, which did not run: one
        total = len(goal.conditions) if isinstance(goal, Goal) else 1
    except UserError:
        total = 0
    task_doc = (
        {"task_id": spec.task_id} | task.model_dump(mode="json")
        if task is not None
        else spec.model_dump(mode="json") | {"goal": ""}
    )
    return {
        "schema_version": _trace_version(),
        "task": task_doc,
        "config": config.model_dump(mode="json"),
        "seed": spec.seed,
        "iterations": [],
        "steps": [],
        "result": {
            "success": False,
            "goal_conditions": {"met": 0, "total": total},
            "path_length": 0,
            "expert_path_length": task.expert_path_length if task is not None else None,
            "failures": 0,
            "failure_mode": mode,
            "reason": error["message"] if error else "the language module gave no goal",
            "error": error["traceback"] if error else None,
            "times": {"simulator": 0.0, "planning": 0.0, "agent": 0.0, "total": round(elapsed, 3)},
        },
    }


def make_record(
    spec: EpisodeSpec,
    trace: dict[str, Any],
    language: dict[str, Any],
    error: dict[str, str] | None,
    wall: float,
    attempt: int = 1,
) -> dict[str, Any]:
    """The small per-episode record the metrics are computed from. ``attempt`` is 1 unless a worker (or node)
    died while running the episode before."""
    res = trace.get("result") or {}
    gc = res.get("goal_conditions") or {}
    success = bool(res.get("success"))
    mode = None if success else (res.get("failure_mode") or "other")
    if not success and language.get("correct") is False:
        mode = res["failure_mode"] = "language_error"  # the paper gives language errors priority
    if error is not None and mode != "planner_timeout":
        mode = "error"
    return {
        "episode_id": spec.episode_id,
        "task_id": spec.task_id,
        "env": spec.env,
        "task_type": spec.task_type,
        "floor_plan": spec.floor_plan,
        "seed": spec.seed,
        "success": success,
        "gc_met": int(gc.get("met") or 0),
        "gc_total": int(gc.get("total") or 0),
        "path_length": int(res.get("path_length") or 0),
        "expert_path_length": res.get("expert_path_length"),
        "failures": int(res.get("failures") or 0),
        "reward": res.get("reward"),
        "failure_mode": mode,
        **({"faults": dict(res["faults"])} if res.get("faults") is not None else {}),  # sim.faults: by mode
        "times": res.get("times") or {},
        "wall_s": round(wall, 3),
        "goal": language,
        "error": None if error is None else error["message"],
        "worker": os.getpid(),
        "attempt": attempt,
        "retried": attempt > 1,
        "finished": datetime.now(UTC).isoformat(timespec="seconds"),
    }


def execute(spec: EpisodeSpec, state: WorkerState, attempt: int = 1) -> tuple[dict[str, Any], dict[str, Any]]:
    """Run one episode; its record and trace, nothing written (the caller saves them). Never raises for a bad
    episode."""
    t0 = time.perf_counter()
    task: TaskSpec | None = None
    language: dict[str, Any] = {}
    error: dict[str, str] | None = None
    config = state.config
    if spec.env != config.env.name:  # the episode's environment (and so its domain) decides
        config = config.model_copy(update={"env": config.env.model_copy(update={"name": spec.env})})
    guard = config.agent.episode_timeout_s + config.eval.timeout_grace_s
    try:
        task = state.make_task(spec)
        goal_text, language = resolve_goal(spec, state)
        if goal_text == "":
            trace = failed_trace(spec, task, config, "language_error", None, time.perf_counter() - t0)
        else:
            with _deadline(guard):
                trace = state.episode_fn(task, config, goal_text=goal_text)
    except EpisodeTimeout as e:
        error = {"type": "EpisodeTimeout", "message": str(e), "traceback": traceback.format_exc()}
        trace = failed_trace(spec, task, config, "planner_timeout", error, time.perf_counter() - t0)
    except Exception as e:  # noqa: BLE001 - an episode that raises is recorded, the run goes on
        error = {
            "type": type(e).__name__,
            "message": f"{type(e).__name__}: {e}",
            "traceback": traceback.format_exc(),
        }
        trace = failed_trace(spec, task, config, "other", error, time.perf_counter() - t0)
    return make_record(spec, trace, language, error, time.perf_counter() - t0, attempt), trace


def preflight(state: WorkerState) -> str | None:
    """Load the language module in a worker (it stays loaded there); the error text if it cannot be loaded."""
    if state.config.eval.gt_goal or not envs.spec(state.config.env.name).language_goals:
        return None
    probe = EpisodeSpec(
        episode_id="preflight", task_id="preflight", task_type="pick_and_place_simple", floor_plan="FloorPlan1",
        seed=0, params=TaskParams(object_target="Apple", parent_target="CounterTop"), description="put an apple on the counter",
    )  # fmt: skip
    try:
        resolve_goal(probe, state)
    except Exception as e:  # noqa: BLE001 - reported to the parent, which stops the run
        return f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"
    return None


def stop_for_preflight(run: RunDir, fresh: bool, problem: str) -> None:
    """Every episode would fail the same way: stop before recording any of them (a fresh run leaves nothing)."""
    if fresh:
        run.discard()
    raise UserError(
        f"the language module cannot be loaded ({problem})",
        "fix it, or give the agent ground-truth goals with --gt-goal",
    )
