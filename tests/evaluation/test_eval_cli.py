"""The `eval` and `report` commands."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from eval_fakes import episodes, fake_episode, fake_task

from egoagent.cli import main
from egoagent.config import Config
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.suites import load_suite


def test_eval_needs_exactly_one_source(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["eval"]) == 2
    assert main(["eval", "--suite", "smoke", "--tasks", "x.jsonl"]) == 2
    assert main(["eval", "--suite", "nope"]) == 2
    assert "unknown suite" in capsys.readouterr().err


def test_report_prints_tables_of_a_run_and_of_runs(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cfg = Config()
    cfg.eval.gt_goal = True
    for name in ("base", "other"):
        run_batch(episodes(4), cfg, tmp_path / name, name=name, episode_fn=fake_episode, make_task=fake_task)
    assert main(["report", str(tmp_path / "base")]) == 0
    out = capsys.readouterr().out
    assert "Per task type" in out and "pick_heat_then_place_in_recep" in out and "Object not found" in out
    assert main(["report", str(tmp_path)]) == 0
    assert "other" in capsys.readouterr().out and (tmp_path / "ablations.md").exists()
    assert main(["report", str(tmp_path / "base"), str(tmp_path / "other")]) == 0
    assert "base SR" in capsys.readouterr().out
    assert main(["report", str(tmp_path / "missing")]) == 2


@pytest.mark.slow
def test_eval_smoke_end_to_end_with_the_agent(tmp_path: Path) -> None:
    out = tmp_path / "smoke"
    args = ["eval", "--suite", "smoke", "--limit", "3", "--gt-goal", "--workers", "2", "--out", str(out)]
    assert main(args) == 0
    assert (out / "metrics.json").exists() and len(list((out / "traces").glob("*.json"))) == 3
    assert main(args) == 2  # the run exists: --resume or a new --out
    assert main([*args, "--resume"]) == 0


@pytest.mark.slow
def test_eval_every_nth_episode_before_the_limit(tmp_path: Path) -> None:
    out = tmp_path / "spread"
    args = [
        "eval",
        "--suite",
        "smoke",
        "--every",
        "2",
        "--limit",
        "2",
        "--gt-goal",
        "--workers",
        "1",
        "--out",
    ]
    assert main([*args, str(out)]) == 0
    ran = {json.loads(f.read_text())["episode_id"] for f in (out / "records").glob("*.json")}
    assert ran == {e.episode_id for e in load_suite("smoke")[::2][:2]}
    assert "one episode in 2" in (out / "run.json").read_text()
