"""A planner that fails is named as the reason an episode failed: ``planner_error``, in the trace and in the
evaluation's failure table, not ``object_not_found`` (tests/agent/corridor.py's world, the real planner where one
is used)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from egoagent.agent.episode import build_trace, make_planner
from egoagent.agent.ier import EgocentricAgent, Planner
from egoagent.agent.trace import validation_errors
from egoagent.config import Config, load_config
from egoagent.evaluation.report import write_reports
from egoagent.evaluation.runner import run_batch
from egoagent.planning.api import PlanningCall, ProblemSpec
from tests.agent.corridor import CorridorDomain, CorridorEnv, CorridorTask
from tests.evaluation.eval_fakes import episodes, fake_task

CRASH = "planner process exited with signal 9\nTraceback (most recent call last): ..."


def _always_errors(spec: ProblemSpec, mode: str) -> PlanningCall:
    return PlanningCall(planner="fast-downward", status="error", reason=CRASH, mode=mode)  # type: ignore[arg-type]


def _run(planner: Planner | None, task: CorridorTask | None = None) -> dict[str, Any]:
    cfg = load_config(None, [])
    domain, env = CorridorDomain(), CorridorEnv()
    task = task or CorridorTask()
    out = EgocentricAgent(env, domain, planner or make_planner(cfg, domain), cfg).run(task)
    return build_trace(task, cfg, None, out, env, 1.0)


def test_a_planner_that_always_errors_ends_the_episode_as_planner_error() -> None:
    doc = _run(_always_errors)
    res = doc["result"]
    assert not res["success"] and res["failure_mode"] == "planner_error", res
    assert "planner process exited with signal 9" in res["reason"] and "\n" not in res["reason"]
    calls = [it["call"] for it in doc["iterations"]]
    assert calls and all(c["status"] == "error" for c in calls)
    assert {it["mode"] for it in doc["iterations"]} == {"solve", "explore"}  # it did try to explore
    assert validation_errors(doc) == []


def test_exploration_plans_that_error_are_planner_error_too() -> None:
    """The real planner says the unseen lamp cannot be reached; every exploration call then errors."""
    cfg = load_config(None, [])
    real = make_planner(cfg, CorridorDomain())

    def explore_errors(spec: ProblemSpec, mode: str) -> PlanningCall:
        return _always_errors(spec, mode) if mode == "explore" else real(spec, mode)

    doc = _run(explore_errors)
    res = doc["result"]
    assert res["failure_mode"] == "planner_error" and "the planner failed" in res["reason"], res
    assert [it["call"]["status"] for it in doc["iterations"]][0] == "unsolvable"
    assert validation_errors(doc) == []


def _corridor_episode(task: Any, config: Config, *, goal_text: str | None = None) -> dict[str, Any]:
    """An eval episode: the corridor world with a planner that always errors (module level: workers fork)."""
    doc = _run(_always_errors)
    doc["task"] = task.model_dump(mode="json")
    return doc


def test_the_failure_table_shows_planner_errors(tmp_path: Path) -> None:
    cfg = Config()
    cfg.eval.gt_goal = True
    res = run_batch(
        episodes(2), cfg, tmp_path / "run", workers=1, episode_fn=_corridor_episode, make_task=fake_task
    )
    assert [r["failure_mode"] for r in res.records] == ["planner_error", "planner_error"]
    metrics = write_reports(res.run)
    assert metrics["failures"]["counts"]["planner_error"] == 2
    assert metrics["failures"]["percent"]["planner_error"] == 100.0
    md = (tmp_path / "run" / "tables.md").read_text()
    assert "| Planner error | 100.00 | 2 |" in md, md
    assert "Planner error,100.00,2" in (tmp_path / "run" / "failures.csv").read_text()
