"""One episode end to end: build the simulator and planner from config, run the IER agent, return its trace.

This is the function the CLI (`egoagent run`) and the evaluation runner call; it never raises for a failed episode
(that is a trace with ``success: false``), only for bad input (``UserError``).
"""

from __future__ import annotations

import time
from typing import Any

from egoagent import __version__
from egoagent.agent.ier import EgocentricAgent, Listener, Outcome
from egoagent.agent.trace import SCHEMA_VERSION
from egoagent.config import Config
from egoagent.goals import Goal
from egoagent.planning.api import PlanningCall, ProblemSpec
from egoagent.sim.api import Environment, TaskSpec


def make_planner(config: Config):  # noqa: ANN201 - returns the agent's Planner callable
    """The planner the agent calls: the configured engine, or blind breadth-first search for the ablation."""
    from egoagent.planning.dispatch import plan

    pc = config.planner
    if not config.agent.symbolic_planning:
        pc = pc.model_copy(update={"name": "blind-bfs"})

    def call(spec: ProblemSpec, mode: str) -> PlanningCall:
        return plan(spec, pc, mode=mode, prune=pc.prune)  # type: ignore[arg-type]

    return call


def run_episode(
    task: TaskSpec,
    config: Config,
    *,
    goal_text: str | None = None,
    env: Environment | None = None,
    listener: Listener | None = None,
) -> dict[str, Any]:
    """Run ``task`` with the egocentric agent; ``goal_text`` (a PDDL goal) replaces the task's goal, e.g. one
    parsed from language. Returns the trace (see ``egoagent/schemas/trace.schema.json``)."""
    planner = make_planner(config)  # imports unified-planning once per process: not charged to the episode
    t0 = time.perf_counter()
    goal_pddl = goal_text or task.goal
    goal = Goal.from_pddl(goal_pddl)
    if env is None:
        from egoagent.sim.env import HouseholdEnv

        env = HouseholdEnv(config.sim)
    agent = EgocentricAgent(env, config, planner, listener)
    out = agent.run(task, goal)
    total = time.perf_counter() - t0
    return build_trace(task, config, goal_pddl, out, env, total)


def build_trace(
    task: TaskSpec, config: Config, goal_pddl: str, out: Outcome, env: Environment, total: float
) -> dict[str, Any]:
    met, tot = _true_progress(env, out)
    success = tot > 0 and met == tot
    obs = out.last_obs
    failure_mode = None if success else (out.failure_mode or "other")
    if not success and failure_mode == "object_not_found" and _hidden_in_closed(env, goal_pddl):
        failure_mode = "object_in_closed_receptacle"
    reason = out.reason
    if out.success and not success:
        reason = "the agent believed the goal achieved but the simulator does not"
    return {
        "schema_version": SCHEMA_VERSION,
        "egoagent_version": __version__,
        "task": task.model_dump(mode="json"),
        "goal": goal_pddl,
        "config": config.model_dump(mode="json"),
        "seed": task.seed,
        "iterations": out.iterations,
        "steps": out.steps,
        "result": {
            "success": success,
            "goal_conditions": {"met": met, "total": tot},
            "path_length": obs.step if obs else 0,
            "expert_path_length": task.expert_path_length,
            "failures": obs.failures if obs else 0,
            "failure_mode": failure_mode,
            "reason": reason if not success else "goal achieved",
            "error": None,
            "times": {
                "simulator": round(out.sim_time, 4),
                "planning": round(out.planning_time, 4),
                "agent": round(max(0.0, total - out.sim_time - out.planning_time), 4),
                "total": round(total, 4),
            },
        },
    }


def _true_progress(env: Environment, out: Outcome) -> tuple[int, int]:
    """Goal conditions met in the simulator (ALFRED's success and GC), not in the agent's belief."""
    progress = getattr(env, "goal_progress", None)
    if callable(progress):
        met, tot = progress()
        return int(met), int(tot)
    if out.last_info is not None:
        return out.last_info.goal_met, out.last_info.goal_total
    return 0, 0


def _hidden_in_closed(env: Environment, goal_pddl: str) -> bool:
    """Diagnosis after a failure: is an object of a goal class in the world, but inside a closed receptacle?"""
    hidden = getattr(env, "hidden_classes", None)
    if not callable(hidden):
        return False
    goal = Goal.from_pddl(goal_pddl)
    return bool(set(hidden()) & goal.types)
