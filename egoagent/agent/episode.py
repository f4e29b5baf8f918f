"""One episode end to end: make the environment, its domain and the planner from config, run the IER agent, and
return its trace.

This is the function the CLI (`egoagent run`) and the evaluation runner call; it never raises for a failed episode
(that is a trace with ``success: false``), only for bad input (``UserError``). Which world runs is the config's
``env.name`` (an id of ``egoagent.envs``); its domain is the one that id is registered with.
"""

from __future__ import annotations

import time
from typing import Any

from egoagent import __version__
from egoagent.agent.domain import Domain, Environment
from egoagent.agent.ier import EgocentricAgent, Listener, Outcome
from egoagent.agent.trace import SCHEMA_VERSION
from egoagent.config import Config
from egoagent.domains import make_domain
from egoagent.envs import make_env, spec
from egoagent.planning.api import PlanningCall, ProblemSpec


def make_planner(config: Config, domain: Domain):  # noqa: ANN201 - returns the agent's Planner callable
    """The planner the agent calls on ``domain``'s PDDL: the configured engine, or blind breadth-first search for
    the ablation."""
    from egoagent.planning.dispatch import plan

    pc = config.planner
    if not config.agent.symbolic_planning:
        pc = pc.model_copy(update={"name": "blind-bfs"})
    pddl = domain.pddl_path

    def call(spec: ProblemSpec, mode: str) -> PlanningCall:
        return plan(spec, pc, domain=pddl, mode=mode, prune=pc.prune)  # type: ignore[arg-type]

    return call


def episode_domain(config: Config) -> Domain:
    """The domain of the configured environment (``env.name``)."""
    return make_domain(spec(config.env.name).domain, config)


def run_episode(
    task: Any,
    config: Config,
    *,
    goal_text: str | None = None,
    env: Environment | None = None,
    listener: Listener | None = None,
) -> dict[str, Any]:
    """Run ``task`` (from ``egoagent.make_task``) with the egocentric agent under ``config`` (from
    ``egoagent.load_config``); ``goal_text`` replaces the task's goal (ALFRED: a PDDL goal). ``env`` defaults to a
    new environment of ``config.env.name`` (``egoagent.make``); ``listener(event, data)`` hears each plan, step
    and stage as it happens. Returns the trace, a dict of the shape ``egoagent.Trace`` (the schema
    ``egoagent/schemas/trace.schema.json``): ``trace["result"]["success"]``, ``["path_length"]``, ... A failed
    episode is a trace with ``success`` false; only bad input raises (``UserError``)."""
    domain = episode_domain(config)
    planner = make_planner(
        config, domain
    )  # imports unified-planning once per process: not charged to the episode
    t0 = time.perf_counter()
    if env is None:
        env = make_env(config.env.name, config)
    out = EgocentricAgent(env, domain, planner, config, listener).run(task, goal_text)
    total = time.perf_counter() - t0
    return build_trace(task, config, goal_text, out, env, total)


def build_trace(
    task: Any, config: Config, goal_text: str | None, out: Outcome, env: Environment, total: float
) -> dict[str, Any]:
    fb = out.last  # the environment's own judgement of the goal, not the agent's belief
    met, tot = fb.goal_met, fb.goal_total
    success = tot > 0 and met == tot
    failure_mode = None if success else (out.failure_mode or "other")
    reason = out.reason
    if out.success and not success:
        reason = "the agent believed the goal achieved but the simulator does not"
        failure_mode = "belief_mismatch"
    if failure_mode is not None and out.goal is not None:
        failure_mode = env.diagnose(failure_mode, out.goal)
    goal = out.goal.text if out.goal is not None else (goal_text or "")
    extra = dict(env.record())
    doc = {
        "schema_version": SCHEMA_VERSION,
        "egoagent_version": __version__,
        "task": {"task_id": task.task_id, **task.model_dump(mode="json")},
        "goal": goal,
        "config": config.model_dump(mode="json"),
        "seed": task.seed,
        "iterations": out.iterations,
        "steps": out.steps,
        "result": {
            "success": success,
            "goal_conditions": {"met": met, "total": tot},
            "path_length": fb.step,
            "expert_path_length": task.expert_path_length,
            "failures": fb.failures,
            "failure_mode": failure_mode,
            "reason": reason if not success else "goal achieved",
            "error": None,
            "reward": fb.total_reward,
            "stages": {"done": out.stages_done, "total": len(out.goal.stages) if out.goal else 0},
            **({"goal_revisions": out.revisions} if out.revisions else {}),
            **({"refusals": out.refusals} if out.refusals else {}),
            **({"checks": out.checks} if out.checks else {}),
            "times": {
                "simulator": round(out.sim_time, 4),
                "planning": round(out.planning_time, 4),
                "agent": round(max(0.0, total - out.sim_time - out.planning_time), 4),
                "total": round(total, 4),
            },
        },
    }
    doc["result"].update(extra.pop("result", {}))
    doc.update(extra)
    return doc
