"""End to end: real episodes on real floor plans with both planners, fault recovery, and trace validity."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from egoagent.agent.episode import run_episode
from egoagent.agent.trace import read_trace, validation_errors, write_trace
from egoagent.cli import main
from egoagent.config import load_config
from egoagent.domains.alfred.env import AlfredEnv
from egoagent.sim.api import Action, Observation, StepInfo, TaskSpec
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.tasks import task_from_params


@pytest.fixture(scope="module")
def heat_task() -> TaskSpec:
    return task_from_params(
        "FloorPlan1",
        "pick_heat_then_place_in_recep",
        {"object_target": "Potato", "parent_target": "CounterTop"},
        1,
    )


class FlakyEnv(HouseholdEnv):
    """The simulator, except that the first ``action`` attempted fails once (nothing changes, it counts)."""

    def __init__(self, action: str) -> None:
        super().__init__()
        self.flaky, self.tripped, self.extra = action, False, 0

    def step(self, a: Action) -> tuple[Observation, float, StepInfo]:
        if a.name == self.flaky and not self.tripped:
            self.tripped = True
            self.extra += 1
            last = self._last  # the observation before this step
            failed = dataclasses.replace(
                last,
                success=False,
                error=f"{a.name} failed (injected)",
                last_action=a.name,
                failures=last.failures + 1,
            )
            met, total = self.goal_progress()
            return failed, 1.0, StepInfo(False, failed.error, met, total)
        obs, cost, info = super().step(a)
        self._last = obs
        return obs, cost, info

    def reset(self, task: TaskSpec) -> Observation:
        self._last = super().reset(task)
        return self._last


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["fast-downward", "pyperplan"])
def test_real_episode_with_each_planner(planner: str, heat_task: TaskSpec, tmp_path: Path) -> None:
    cfg = load_config(None, [f"planner.name={planner}"])
    doc = run_episode(heat_task, cfg)
    r = doc["result"]
    assert r["success"], r["reason"]
    assert r["goal_conditions"] == {"met": 2, "total": 2}
    assert {it["mode"] for it in doc["iterations"]} == {"solve", "explore"}
    assert all(it["call"]["planner"] == planner for it in doc["iterations"])
    assert r["path_length"] == len([s for s in doc["steps"] if s["action"]]) >= heat_task.expert_path_length
    assert validation_errors(doc) == []
    p = write_trace(doc, tmp_path / "t.json")
    assert read_trace(p) == doc


@pytest.mark.slow
def test_agent_recovers_from_a_failed_action_by_replanning(heat_task: TaskSpec) -> None:
    cfg = load_config(None, [])
    env = FlakyEnv("PickupObject")
    doc = run_episode(heat_task, cfg, env=AlfredEnv(env))
    assert env.tripped
    failed = [s for s in doc["steps"] if not s["success"]]
    assert failed and failed[0]["action"] == "PickupObject" and "injected" in failed[0]["error"]
    assert doc["result"]["success"], doc["result"]["reason"]
    # The failure ended a plan and a new plan was made after it.
    i = next(i for i, it in enumerate(doc["iterations"]) if it["steps_before"] >= failed[0]["index"])
    assert i > 0

    off = load_config(None, ["agent.fault_recovery=false"])
    doc_off = run_episode(heat_task, off, env=AlfredEnv(FlakyEnv("PickupObject")))
    assert not doc_off["result"]["success"]
    assert doc_off["result"]["failure_mode"] == "interaction_failed"
    assert validation_errors(doc_off) == []


@pytest.mark.slow
def test_a_failed_episode_leaves_a_valid_trace_and_exit_code_1(tmp_path: Path) -> None:
    out = tmp_path / "fail.json"
    code = main(
        [
            "run",
            "--task",
            "pick_heat_then_place_in_recep:Potato:CounterTop",
            "--scene",
            "FloorPlan1",
            "--seed",
            "1",
            "--max-steps",
            "5",
            "--trace",
            str(out),
        ]
    )
    assert code == 1
    doc = read_trace(out)
    assert doc["result"]["success"] is False
    assert doc["result"]["failure_mode"] == "step_or_failure_limit"
    assert validation_errors(doc) == []
    assert main(["trace", "validate", str(out)]) == 0


def test_trace_validation_finds_missing_keys() -> None:
    errs = validation_errors({"schema_version": 1, "task": {}, "seed": 0})
    assert any("config" in e for e in errs) and any("result" in e for e in errs)


def test_run_rejects_bad_input_with_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["run", "--task", "pick_heat_then_place_in_recep:Potato"]) == 2
    assert main(["run", "--task", "x", "--planner", "no-such-planner"]) == 2
    assert (
        "unknown planner 'no-such-planner' (known planners: fast-downward, pyperplan"
        in capsys.readouterr().err
    )
    assert main(["run", "--task", "missing.json"]) == 2


@pytest.mark.slow
def test_without_symbolic_planning_the_agent_uses_blind_search(heat_task: TaskSpec) -> None:
    doc = run_episode(heat_task, load_config(None, ["agent.symbolic_planning=false"]))
    assert {it["call"]["planner"] for it in doc["iterations"]} == {"blind-bfs"}
    assert doc["result"]["success"], doc["result"]["reason"]
