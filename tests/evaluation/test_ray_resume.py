"""The Ray backend's driver killed with SIGKILL mid-run, then resumed: every episode appears once, the finished ones
are not run again, and the local cluster the driver started does not outlive it. Also: an address nothing answers
on is a one-line error that leaves nothing behind."""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

import pytest
from eval_fakes import HERE

from egoagent.cli import main
from egoagent.config import REPO_ROOT
from egoagent.evaluation.report import write_reports
from egoagent.evaluation.store import RunDir

SCRIPT = """
import sys
sys.path.insert(0, {here!r})
from pathlib import Path
from eval_fakes import episodes, fake_episode, fake_task
from egoagent.config import Config
from egoagent.evaluation.runner import run_batch
cfg = Config()
cfg.eval.gt_goal, cfg.eval.backend, cfg.eval.workers = True, "ray", 2
run_batch(episodes(12), cfg, Path(sys.argv[1]), resume=True, episode_fn=fake_episode, make_task=fake_task)
"""


def _processes_under(folder: str) -> list[int]:
    """Pids of the processes whose command line names ``folder`` (the cluster this test started)."""
    pids = []
    for proc in Path("/proc").iterdir():
        if proc.name.isdigit():
            try:
                if folder.encode() in (proc / "cmdline").read_bytes():
                    pids.append(int(proc.name))
            except OSError:
                continue
    return pids


def test_an_address_nothing_answers_on_is_a_user_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("ray")
    out = tmp_path / "r"
    args = [
        "eval",
        "--suite",
        "smoke",
        "--gt-goal",
        "--backend",
        "ray",
        "--address",
        "127.0.0.1:1",
        "--out",
        str(out),
    ]
    assert main(args) == 2
    assert "no Ray cluster answers at 127.0.0.1:1" in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.slow
def test_driver_killed_then_resumed_runs_every_episode_once(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    ray_tmp = tempfile.mkdtemp(
        prefix="egoray-", dir="/tmp"
    )  # short: Ray's socket paths must fit in 107 bytes
    script = tmp_path / "run.py"
    script.write_text(SCRIPT.format(here=str(HERE)))
    out = tmp_path / "run"
    env = {
        **os.environ,
        "RAY_TMPDIR": ray_tmp,
        "RAY_USAGE_STATS_ENABLED": "0",
        "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]),
        "EVAL_FAKE_DELAY": "0.3",
        "EVAL_FAKE_LOG": str(tmp_path / "log"),
    }
    try:
        proc = subprocess.Popen([sys.executable, str(script), str(out)], env=env, cwd=REPO_ROOT)
        deadline = time.time() + 180
        while time.time() < deadline and len(list((out / "records").glob("*.json"))) < 4:
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        before = {p.name for p in (out / "records").glob("*.json")}
        assert 4 <= len(before) < 12, "the kill must land in the middle of the run"
        deadline = time.time() + 30
        while _processes_under(ray_tmp) and time.time() < deadline:
            time.sleep(0.2)
        assert not _processes_under(ray_tmp), "the local cluster outlived its driver"
        subprocess.run(
            [sys.executable, str(script), str(out)], env=env, cwd=REPO_ROOT, check=True, timeout=300
        )
    finally:
        for pid in _processes_under(ray_tmp):  # only if an assertion above failed: this test's own processes
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        shutil.rmtree(ray_tmp, ignore_errors=True)
    run = RunDir(out)
    ids = [r["episode_id"] for r in run.records()]
    assert sorted(ids) == sorted(f"fake/{i}" for i in range(12))
    assert write_reports(run)["episodes"] == 12
    assert not list(out.rglob("*.tmp"))
    runs = Counter((tmp_path / "log").read_text().split())
    finished_before = {n.removesuffix(".json").replace("fake__", "fake-") for n in before}
    assert all(runs[t] == 1 for t in finished_before)  # finished episodes were not run again
    assert sum(runs.values()) <= 12 + 2  # only the (at most 2) episodes in flight ran twice
