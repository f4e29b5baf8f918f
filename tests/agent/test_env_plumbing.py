"""A third environment added without touching the loop: the corridor world registered by name runs through
`egoagent run --env` and `egoagent eval --env --levels --seeds` (per-level metrics, resume, bad input exit 2)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path

import pytest

from egoagent import domains, envs
from egoagent.cli import main
from egoagent.evaluation.store import RunDir


@pytest.fixture
def corridor() -> Iterator[None]:
    domains.DOMAINS.register(domains.DomainSpec("corridor", "tests.agent.corridor:make_domain"))
    envs.register(
        envs.EnvSpec(
            "corridor",
            "tests.agent.corridor:make_env",
            "corridor",
            task_entry="tests.agent.corridor:make_task",
        )
    )
    yield
    envs.ENVS.unregister("corridor")
    domains.DOMAINS.unregister("corridor")


def test_run_by_environment_name(corridor: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "t.json"
    assert main(["run", "--env", "corridor", "--task", "ba", "--seed", "1", "--trace", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["task"]["task_id"] == "ba/1" and doc["config"]["env"]["name"] == "corridor"
    assert doc["goal"] == "b, then a" and doc["result"]["lit"] == ["b", "a"]
    assert main(["trace", "validate", str(out)]) == 0
    assert "stage 2 of 2 achieved" in capsys.readouterr().out
    assert main(["run", "--env", "corridor", "--task", "xyz"]) == 2
    assert main(["run", "--env", "atari", "--task", "ba"]) == 2
    assert "known environments: alfred, babyai, corridor" in capsys.readouterr().err


def test_eval_levels_and_seeds_with_metrics_per_level_and_resume(corridor: None, tmp_path: Path) -> None:
    run = tmp_path / "run"
    args = [
        "eval",
        "--env",
        "corridor",
        "--levels",
        "ba,a",
        "--seeds",
        "0-2",
        "--workers",
        "2",
        "--out",
        str(run),
    ]
    assert main(args) == 0
    records = RunDir(run).records()
    assert sorted(r["episode_id"] for r in records) == sorted(
        f"corridor/{lv}/{s}" for lv in ("ba", "a") for s in range(3)
    )
    assert all(r["env"] == "corridor" and r["success"] for r in records)
    m = json.loads((run / "metrics.json").read_text())
    assert set(m["per_type"]) == {"a", "ba"}
    ba = m["per_type"]["ba"]
    assert ba["SR"] == 100.0 and ba["episodes"] == 3 and ba["mean_steps"] > 0 and ba["mean_reward"] is None
    assert sum(ba["failures"].values()) == 0
    assert main([*args, "--resume"]) == 0  # nothing left to run
    assert len(RunDir(run).records()) == 6


def test_eval_bad_input_exits_2(corridor: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = ["eval", "--env", "corridor", "--out", str(tmp_path / "x")]
    assert main([*base, "--levels", "q", "--seeds", "0-1"]) == 2
    assert "unknown corridor task 'q'" in capsys.readouterr().err
    assert main([*base, "--levels", "a", "--seeds", "3-1"]) == 2
    assert main([*base, "--levels", "a"]) == 2
    assert main([*base, "--suite", "smoke"]) == 2
    assert "holds alfred episodes" in capsys.readouterr().err
    assert main(["eval", "--env", "atari", "--levels", "a", "--seeds", "0"]) == 2
    assert not (tmp_path / "x").exists()
