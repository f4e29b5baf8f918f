"""Batch runs: records, raising episodes, language errors, resume after SIGKILL, reports."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest
from eval_fakes import HERE, episodes, fake_episode, fake_task

from egoagent.agent.trace import validation_errors
from egoagent.config import REPO_ROOT, Config
from egoagent.errors import UserError
from egoagent.evaluation.report import write_reports
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.store import RunDir


def gt_config() -> Config:
    cfg = Config()
    cfg.eval.gt_goal = True
    return cfg


def test_raising_episode_is_recorded_and_run_goes_on(tmp_path: Path) -> None:
    eps = episodes(8)  # seed 7 raises
    res = run_batch(
        eps, gt_config(), tmp_path / "run", workers=2, episode_fn=fake_episode, make_task=fake_task
    )
    assert res.ran == 8 and len(res.records) == 8
    bad = next(r for r in res.records if r["seed"] == 7)
    assert bad["failure_mode"] == "error" and "boom" in bad["error"]
    trace = json.loads(RunDir(tmp_path / "run").trace_path(bad["episode_id"]).read_text())
    assert "RuntimeError: boom" in trace["result"]["error"]
    assert validation_errors(trace) == []
    metrics = write_reports(res.run)
    assert metrics["episodes"] == 8 and metrics["errors"] == 1
    assert metrics["SR"] == 50.0  # seeds 2, 4, 6, 8
    for name in ("metrics.json", "overall.csv", "per_type.csv", "failures.csv", "tables.md", "per_type.png"):
        assert (tmp_path / "run" / name).exists(), name


def test_existing_run_needs_resume_and_same_config(tmp_path: Path) -> None:
    eps = episodes(2)
    run_batch(eps, gt_config(), tmp_path / "r", episode_fn=fake_episode, make_task=fake_task)
    with pytest.raises(UserError, match="--resume"):
        run_batch(eps, gt_config(), tmp_path / "r", episode_fn=fake_episode, make_task=fake_task)
    other = gt_config()
    other.agent.fault_recovery = False
    with pytest.raises(UserError, match="different configuration"):
        run_batch(eps, other, tmp_path / "r", resume=True, episode_fn=fake_episode, make_task=fake_task)
    again = run_batch(
        eps, gt_config(), tmp_path / "r", resume=True, episode_fn=fake_episode, make_task=fake_task
    )
    assert again.ran == 0 and again.skipped == 2


class _Parsed:
    def __init__(self, task_type: str, params: object) -> None:
        self.task_type, self.params, self.goal, self.confidence = task_type, params, None, 0.9


def test_wrong_parse_that_fails_is_a_language_error(tmp_path: Path) -> None:
    from egoagent.catalogue import TaskParams

    class Parser:
        def parse(self, text: str) -> _Parsed:
            return _Parsed("pick_and_place_simple", TaskParams(object_target="Apple", parent_target="Fridge"))

    def episode(task, config, *, goal_text=None):  # type: ignore[no-untyped-def]
        return fake_episode(task, config) | {"config": {"goal_text": goal_text}}

    res = run_batch(
        episodes(2), Config(), tmp_path / "l", episode_fn=episode, make_task=fake_task, parser=Parser()
    )
    first = res.records[0]  # seed 1: fails, and the parsed receptacle is wrong
    assert first["goal"]["correct"] is False and first["failure_mode"] == "language_error"
    assert res.records[1]["success"] is True and res.records[1]["failure_mode"] is None
    trace = json.loads(res.run.trace_path(first["episode_id"]).read_text())
    assert "FridgeType" in trace["config"]["goal_text"]  # the agent was given the parsed goal


SCRIPT = """
import sys
sys.path.insert(0, {here!r})
from pathlib import Path
from eval_fakes import episodes, fake_episode, fake_task
from egoagent.config import Config
from egoagent.evaluation.runner import run_batch
cfg = Config()
cfg.eval.gt_goal = True
run_batch(episodes(12), cfg, Path(sys.argv[1]), resume=True, workers=2, episode_fn=fake_episode, make_task=fake_task)
"""


@pytest.mark.slow
def test_resume_after_sigkill_counts_every_episode_once(tmp_path: Path) -> None:
    script = tmp_path / "run.py"
    script.write_text(SCRIPT.format(here=str(HERE)))
    out = tmp_path / "run"
    env = {**os.environ, "EVAL_FAKE_DELAY": "0.3", "EVAL_FAKE_LOG": str(tmp_path / "log")}
    proc = subprocess.Popen([sys.executable, str(script), str(out)], env=env, cwd=REPO_ROOT)
    deadline = time.time() + 60
    while time.time() < deadline and len(list((out / "records").glob("*.json"))) < 4:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    before = {p.name for p in (out / "records").glob("*.json")}
    assert 4 <= len(before) < 12, "the kill must land in the middle of the run"
    subprocess.run([sys.executable, str(script), str(out)], env=env, cwd=REPO_ROOT, check=True, timeout=120)
    run = RunDir(out)
    ids = [r["episode_id"] for r in run.records()]
    assert sorted(ids) == sorted(f"fake/{i}" for i in range(12))
    assert write_reports(run)["episodes"] == 12
    assert not list(out.rglob("*.tmp"))
    runs = Counter((tmp_path / "log").read_text().split())
    finished_before = {n.removesuffix(".json").replace("fake__", "fake-") for n in before}
    assert all(runs[t] == 1 for t in finished_before)  # finished episodes were not run again
    assert sum(runs.values()) <= 12 + 2  # only the (at most 2) in-flight episodes ran twice


def _sleepy(task, config, *, goal_text=None):  # type: ignore[no-untyped-def]
    if task.seed == 1:
        time.sleep(5)
    return fake_episode(task, config)


def _dies(task, config, *, goal_text=None):  # type: ignore[no-untyped-def]
    if task.seed == 2:
        os._exit(3)
    return fake_episode(task, config)


def test_episode_past_its_guard_is_stopped_and_recorded(tmp_path: Path) -> None:
    cfg = gt_config()
    cfg.agent.episode_timeout_s = 0.2
    cfg.eval.timeout_grace_s = 0.0
    res = run_batch(episodes(3), cfg, tmp_path / "t", episode_fn=_sleepy, make_task=fake_task)
    slow = res.records[0]
    assert slow["failure_mode"] == "planner_timeout" and "wall-clock" in slow["error"]
    assert [r["success"] for r in res.records[1:]] == [True, False]


def test_worker_that_dies_is_replaced_and_its_episode_recorded(tmp_path: Path) -> None:
    res = run_batch(
        episodes(4), gt_config(), tmp_path / "d", workers=1, episode_fn=_dies, make_task=fake_task
    )
    assert len(res.records) == 4
    dead = next(r for r in res.records if r["seed"] == 2)
    assert dead["failure_mode"] == "error" and "died" in dead["error"]
    assert sum(r["success"] for r in res.records) == 1  # seed 4 (seeds 1 and 3 fail)


def test_language_module_that_cannot_load_stops_the_run_before_any_record(tmp_path: Path) -> None:
    class Broken:
        def parse(self, text: str) -> None:
            raise RuntimeError("size mismatch in the checkpoint")

    with pytest.raises(UserError, match="language module cannot be loaded.*size mismatch"):
        run_batch(
            episodes(3),
            Config(),
            tmp_path / "b",
            episode_fn=fake_episode,
            make_task=fake_task,
            parser=Broken(),
        )
    assert not (
        tmp_path / "b"
    ).exists()  # nothing left behind: the same command works once the module is fixed
