"""Data safety: a short soak with faults on leaks nothing and loses nothing; the driver killed at random moments
and resumed gives every episode once and the uninterrupted run's metrics."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
import uuid
from pathlib import Path

import pytest

from egoagent.bench import procs
from egoagent.bench.kill_resume import kill_test
from egoagent.bench.procs import check_run
from egoagent.bench.soak import soak_episodes
from egoagent.config import REPO_ROOT
from egoagent.evaluation.store import write_json_atomic


def test_processes_of_a_run_are_found_by_their_tag() -> None:
    tag = uuid.uuid4().hex
    child = subprocess.Popen(
        [sys.executable, "-c", "import time; time.sleep(30)"], env={**os.environ, procs.TAG_VAR: tag}
    )
    try:
        # Until the child has exec'd, /proc shows the parent's environment: wait up to 5 s for it to show.
        deadline = time.monotonic() + 5
        while child.pid not in procs.tagged(tag) and time.monotonic() < deadline:
            time.sleep(0.02)
        assert child.pid in procs.tagged(tag)
        assert child.pid in procs.children()
        assert procs.status_kb(child.pid, "VmHWM") > 0
    finally:
        child.kill()
        child.wait()
    assert procs.wait_gone(tag, timeout=5) == {}


def test_soak_episodes_are_distinct_and_later_passes_place_anew() -> None:
    eps = soak_episodes(1000)
    assert len({e.episode_id for e in eps}) == 1000
    first, again = eps[0], eps[821]  # valid_unseen has 821 episodes
    assert again.task_id == first.task_id and again.seed != first.seed and again.start_pose is None


def test_check_run_counts_lost_duplicated_and_stray_episodes(tmp_path: Path) -> None:
    eps = soak_episodes(4)
    run = tmp_path / "run"
    (run / "episodes.jsonl").parent.mkdir(parents=True)
    from egoagent.evaluation.episodes import safe_name, write_jsonl

    write_jsonl(run / "episodes.jsonl", eps)
    for e in eps[:3]:
        write_json_atomic(run / "records" / f"{safe_name(e.episode_id)}.json", {"episode_id": e.episode_id})
        write_json_atomic(run / "traces" / f"{safe_name(e.episode_id)}.json", {})
    # a second record naming an episode that already has one, under another file name
    write_json_atomic(run / "records" / "copy.json", {"episode_id": eps[0].episode_id})
    c = check_run(run, eps)
    assert c["lost"] == 2 and c["strays"] == 1 and c["records"] == 4 and c["traces"] == 3
    assert procs.temp_files(run) == []
    (run / "records" / ".x.json.123.tmp").write_text("{")
    assert len(procs.temp_files(run)) == 1


SOAK = """
import json, sys
from pathlib import Path
from egoagent.bench.soak import soak
print(json.dumps(soak(int(sys.argv[1]), 2, 0.1, Path(sys.argv[2]), gt_goal=True)))
"""


@pytest.mark.slow
def test_a_short_soak_with_faults_leaks_nothing_and_loses_nothing(tmp_path: Path) -> None:
    env = {**os.environ, procs.TAG_VAR: uuid.uuid4().hex}
    out = subprocess.run(
        [sys.executable, "-c", SOAK, "8", str(tmp_path)],
        env=env,
        cwd=REPO_ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
    )
    s = json.loads(out.stdout.strip().splitlines()[-1])
    assert s["check"] == {
        "episodes": 8,
        "records": 8,
        "traces": 8,
        "lost": 0,
        "duplicated": 0,
        "strays": 0,
        "running_markers": 0,
    }
    assert s["processes_left"] == 0 and s["temp_files_left"] == 0
    assert s["after"] == s["before"]  # no child process or open file more than before the run
    assert s["planner_servers_started"] >= 1 and s["planner_server_peak_rss_mb"] > 10
    assert sum(s["faults_injected"].values()) > 0


@pytest.mark.slow
def test_random_kills_of_the_driver_then_resume_give_the_uninterrupted_runs_metrics(tmp_path: Path) -> None:
    k = kill_test(tmp_path, kills=3, seed=0, suite="smoke", limit=None, workers=2, timeout=600)
    assert k["kills"] >= 1, k["log"]
    # each kill landed once its share of the run was done, while a worker of that driver ran an episode
    assert all(done >= t for done, t in zip(k["done_at_kills"], k["kill_targets"], strict=False)), k["log"]
    assert k["kills_while_running"] == k["kills"], k["log"]
    assert k["records"] == 14 and k["lost"] == 0 and k["duplicated"] == 0 and k["strays"] == 0
    assert k["temp_files_left"] == 0, k["temp_files_left_paths"]
    assert k["processes_left"] == 0, k["processes_left_commands"]
    assert k["metrics_equal"] and k["episodes_equal"], k["episodes_differing"]


def test_kill_targets_are_random_and_spread_over_the_whole_run() -> None:
    import random

    from egoagent.bench.kill_resume import kill_targets

    t = kill_targets(random.Random(0), 200, 20)
    assert len(t) == 20 and t == sorted(t) and len(set(t)) == 20
    assert all(
        1 + i * 199 // 20 <= x <= (i + 1) * 199 // 20 for i, x in enumerate(t)
    )  # one in each twentieth
    assert t != kill_targets(random.Random(1), 200, 20) and t == kill_targets(random.Random(0), 200, 20)
    assert kill_targets(random.Random(0), 14, 3)[-1] <= 13


def test_a_resume_removes_the_temporaries_of_killed_writers_only(tmp_path: Path) -> None:
    """A SIGKILL between write_json_atomic's write and its rename left `.NAME.PID.tmp` in records/ (the kill test
    found two in 20 kills); the next resume removes those of dead processes and leaves a live writer's."""
    from egoagent.evaluation.store import RunDir

    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    run = RunDir(tmp_path / "run")
    for folder in ("records", "traces"):
        (run.path / folder).mkdir(parents=True)
        (run.path / folder / f".smoke__1.json.{dead.pid}.tmp").write_text("{")
        (run.path / folder / f".smoke__2.json.{os.getpid()}.tmp").write_text("{")  # a live writer: this test
    gone = run.sweep_temporaries()
    assert sorted(p.parent.name for p in gone) == ["records", "traces"]
    assert [p.name for p in procs.temp_files(run.path)] == [f".smoke__2.json.{os.getpid()}.tmp"] * 2
