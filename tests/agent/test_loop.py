"""The generic IER loop on a world that is not ALFRED (tests/agent/corridor.py), with the real planners: ordered
stages achieved in order, exploration of anchors, effect checks and distrust, failure modes, and re-running."""

from __future__ import annotations

import pytest

from egoagent.agent.episode import build_trace, make_planner
from egoagent.agent.ier import EgocentricAgent
from egoagent.agent.trace import validation_errors
from egoagent.config import load_config
from tests.agent.corridor import CorridorDomain, CorridorEnv, CorridorTask


def _agent(planner: str = "fast-downward") -> tuple[EgocentricAgent, CorridorEnv]:
    cfg = load_config(None, [f"planner.name={planner}"])
    domain = CorridorDomain()
    env = CorridorEnv()
    return EgocentricAgent(env, domain, make_planner(cfg, domain), cfg), env


@pytest.mark.parametrize("planner", ["fast-downward", "pyperplan"])
def test_ordered_stages_are_achieved_in_order_after_exploring(planner: str) -> None:
    agent, env = _agent(planner)
    task = CorridorTask()  # b (far right, unseen) first, then a (left of the start)
    out = agent.run(task)
    assert out.success, out.reason
    assert env.lit_order == ["b", "a"]
    assert out.stages_done == 2 and out.last.goal_met == 2
    modes = [it["mode"] for it in out.iterations]
    assert "explore" in modes and modes[-1] == "solve"
    assert [it["stage"] for it in out.iterations if it["mode"] == "solve" and it["plan"]][-1] == 1
    cfg = agent.cfg
    doc = build_trace(task, cfg, None, out, env, 1.0)
    assert doc["result"]["success"] and doc["goal"] == "b, then a"
    assert doc["result"]["stages"] == {"done": 2, "total": 2}
    assert validation_errors(doc) == []


def test_the_agent_runs_again_from_a_fresh_state() -> None:
    agent, env = _agent()
    first = agent.run(CorridorTask())
    again = agent.run(CorridorTask(order=("a", "b")))
    assert first.success and again.success
    assert env.lit_order == ["a", "b"]
    # A new episode: its own records from step 1, not appended to the first's; its own mental state.
    assert again.steps[0]["index"] == 1 and sum(1 for s in again.steps if s["index"] == 1) == 1
    assert again.iterations[0]["index"] == 0 and again.iterations[0]["steps_before"] == 0


def test_a_missed_effect_is_distrusted_and_named() -> None:
    agent, env = _agent()
    out = agent.run(CorridorTask(order=("a",), dud="a"))
    assert not out.success
    missed = [s for s in out.steps if s["action"] is None]
    assert missed and "did not light" in missed[0]["error"]
    assert agent.distrust == {("lampAt", "a", "c3")}
    # Without the distrusted fact no plan reaches a; the corridor is explored to its ends, then the loop stops.
    assert out.failure_mode == "other" and "nothing left to explore" in out.reason


def test_a_goal_that_cannot_be_read_fails_as_language_error() -> None:
    agent, _ = _agent()
    out = agent.run(CorridorTask(), goal_text="z")
    assert not out.success and out.failure_mode == "language_error" and out.goal is None


def test_a_missing_object_is_object_not_found() -> None:
    agent, _ = _agent()
    out = agent.run(CorridorTask(lamps={"a": 3, "b": 10}, length=12), goal_text="b")
    assert out.success
    # With no anchor types configured, nothing is explored: the unseen lamp is never found.
    cfg = load_config(None, ["agent.anchor_types=[]"])
    domain = CorridorDomain()
    domain.exploration = domain.exploration.with_config(cfg.agent)
    env = CorridorEnv()
    blind = EgocentricAgent(env, _NoAnchors(domain), make_planner(cfg, domain), cfg)
    out = blind.run(CorridorTask(), goal_text="b")
    assert not out.success and out.failure_mode == "object_not_found"


class _NoAnchors:
    """The corridor domain, offering only anchors of its configured types (none)."""

    def __init__(self, inner: CorridorDomain) -> None:
        self.inner = inner

    def __getattr__(self, name: str):  # noqa: ANN204 - delegate the rest of the protocol
        return getattr(self.inner, name)

    def anchors(self, ms, stage, given_up):  # noqa: ANN001, ANN201
        return [] if not self.inner.exploration.anchor_types else self.inner.anchors(ms, stage, given_up)


def test_a_plan_that_runs_to_its_end_without_the_goal_believed_is_no_progress() -> None:
    """The same goal plan made again and again, each run to its end with nothing failing, while the domain never
    believes the stage: the ending is named (no_progress), not filed under other."""
    agent, _ = _agent()
    agent.domain.stage_holds = lambda ms, stage: False  # type: ignore[method-assign]
    out = agent.run(CorridorTask(order=("a",)))
    assert not out.success
    assert out.failure_mode == "no_progress" and "same plan was made" in out.reason
    assert not any(s["success"] is False for s in out.steps)
