"""Faults of the machinery, injected: each becomes a status or a one-line error, and the next call runs normally.

The planner process killed (SIGKILL) in the middle of a call, or hanging (SIGSTOP) past the call's timeout; a
search process that died while it waited for its task; a plan that fails validation; a trace that cannot be
written (a read-only directory, a full disk). The episode-level tests run ``egoagent run`` with the fault on its
first planner call: the episode replans and ends normally, and the next episode is untouched.
"""

from __future__ import annotations

import errno
import json
import os
import signal
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

import pytest

from egoagent.agent import trace as trace_mod
from egoagent.cli import main
from egoagent.errors import UserError
from egoagent.planning import client, dispatch, engines
from egoagent.planning.config import PlannerConfig
from egoagent.planning.dispatch import plan

from .conftest import skill_problem


@pytest.fixture(autouse=True)
def _server_on(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("EGOAGENT_NO_PLANNER_SERVER", raising=False)


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    if not path.exists():
        pytest.skip("needs Linux /proc children lists")
    return [int(x) for x in path.read_text().split()]


def _gone(pid: int) -> bool:
    """Whether a process has exited (a zombie not yet reaped by init counts as gone)."""
    for _ in range(100):
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def _during_calls(monkeypatch: pytest.MonkeyPatch, fault: Any, calls: int = 1) -> list[int]:
    """Run ``fault(server_pid)`` once the request of each of the next ``calls`` calls is out; their server pids."""
    prepare = dispatch._Ahead.prepare
    hit: list[int] = []

    def faulty(self: Any) -> None:
        if len(hit) < calls:
            pid = client.SERVER.pid
            assert pid is not None
            hit.append(pid)
            fault(pid)
        prepare(self)

    monkeypatch.setattr(dispatch._Ahead, "prepare", faulty)
    return hit


def _stopped_before_call(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """SIGSTOP the planner server of the next call before its request is written: stopped once the request is
    out, a fast server can answer first on a loaded machine, and the test then sees no hang at all."""
    start = client.PlannerServer._start
    stopped: list[int] = []

    def start_stopped(self: Any) -> Any:
        proc = start(self)
        if not stopped:
            stopped.append(proc.pid)
            os.kill(proc.pid, signal.SIGSTOP)
        return proc

    monkeypatch.setattr(client.PlannerServer, "_start", start_stopped)
    return stopped


def _warm() -> int:
    assert plan(skill_problem("move")[0], PlannerConfig(name="fast-downward")).status == "solved"
    pid = client.SERVER.pid
    assert pid is not None
    return pid


@pytest.mark.parametrize("planner", ("fast-downward", "pyperplan"))
def test_planner_process_killed_mid_call(planner: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """SIGKILL while the server works: this call is run again in a fresh process, the next one in a new server."""
    first = _warm()
    searches = _children(first)
    hit = _during_calls(monkeypatch, lambda pid: os.kill(pid, signal.SIGKILL))
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name=planner))
    assert hit == [first]
    assert call.status == "solved" and call.plan == expected and call.validated, call.reason
    assert client.SERVER.pid is None  # the dead one was let go; none was started for the fresh process
    assert _gone(first) and all(_gone(p) for p in searches)
    call = plan(spec, PlannerConfig(name=planner))
    assert call.status == "solved" and call.plan == expected
    assert client.SERVER.pid not in (None, first)


def test_fresh_process_killed_mid_call_is_an_error_naming_the_signal(monkeypatch: pytest.MonkeyPatch) -> None:
    """Without the server, a killed planner process is an error status whose reason says what killed it."""
    monkeypatch.setenv("EGOAGENT_NO_PLANNER_SERVER", "1")
    popen = client.subprocess.Popen
    started: list[Any] = []

    def spy(*args: Any, **kw: Any) -> Any:
        proc = popen(*args, **kw)
        started.append(proc)
        threading.Timer(
            0.03, lambda: os.kill(proc.pid, signal.SIGKILL)
        ).start()  # before its imports are done
        return proc

    monkeypatch.setattr(client.subprocess, "Popen", spy)
    call = plan(skill_problem("putObject")[0], PlannerConfig(name="fast-downward"))
    assert len(started) == 1 and started[0].returncode == -signal.SIGKILL
    assert call.status == "error" and "killed by SIGKILL" in call.reason, call.reason
    monkeypatch.setattr(client.subprocess, "Popen", popen)
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name="fast-downward"))
    assert call.status == "solved" and call.plan == expected


def test_planner_hanging_past_its_timeout(monkeypatch: pytest.MonkeyPatch) -> None:
    """A server that stops answering (SIGSTOP) is a timeout at the deadline; it and its search are killed."""
    first = _warm()
    searches = _children(first)
    plans = client.SERVER._plan_dir
    assert plans is not None and Path(plans).is_dir()
    _stopped_before_call(monkeypatch)
    t0 = time.perf_counter()
    call = plan(skill_problem("putObject")[0], PlannerConfig(name="fast-downward", timeout_s=1.0))
    took = time.perf_counter() - t0
    assert call.status == "timeout" and "time limit" in call.reason
    assert 0.9 < took < 5.0, took
    assert _gone(first) and all(_gone(p) for p in searches)
    assert not Path(plans).exists()  # the killed server's directory goes with it
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name="fast-downward"))
    assert call.status == "solved" and call.plan == expected
    assert client.SERVER.pid not in (None, first)


def test_fresh_process_hanging_is_killed_at_the_deadline() -> None:
    """The fallback's bound: a child that never ends is killed with its process group at the deadline."""
    cmd = [sys.executable, "-c", "import subprocess, time; subprocess.Popen(['sleep', '60']); time.sleep(60)"]
    t0 = time.perf_counter()
    code, _ = client.run_until(cmd, t0 + 1.0)
    assert code is None and time.perf_counter() - t0 < 5.0


def test_search_that_died_while_waiting_is_replaced() -> None:
    """The search started ahead for the next call is killed (as by the OOM killer): the call starts another."""
    first = _warm()
    for _ in range(100):  # the last call's search is reaped just after its answer
        ahead = _children(first)
        if len(ahead) <= 1:
            break
        time.sleep(0.05)
    assert len(ahead) == 1
    os.kill(ahead[0], signal.SIGKILL)
    assert _gone(ahead[0])
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name="fast-downward"))
    assert call.status == "solved" and call.plan == expected, call.reason
    assert client.SERVER.pid == first  # the same server went on


@pytest.mark.parametrize("planner", ("fast-downward", "pyperplan"))
def test_plan_that_fails_validation_is_an_error(planner: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """A planner that answers a wrong plan (its first step lost): the validator refuses it, the call says why."""
    up_plan = engines.PddlText.up_plan
    monkeypatch.setattr(engines.PddlText, "up_plan", lambda self, steps: up_plan(self, steps[1:]))
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name=planner))
    assert call.status == "error" and not call.validated
    assert call.reason.startswith("plan failed validation: ") and "putObject" in call.reason, call.reason
    assert "\n" not in call.reason
    monkeypatch.setattr(engines.PddlText, "up_plan", up_plan)
    call = plan(spec, PlannerConfig(name=planner))
    assert call.status == "solved" and call.plan == expected and call.validated


def test_plan_of_an_action_the_domain_lacks_fails_validation(monkeypatch: pytest.MonkeyPatch) -> None:
    up_plan = engines.PddlText.up_plan
    monkeypatch.setattr(
        engines.PddlText, "up_plan", lambda self, steps: up_plan(self, [("teleport", "loc_1")])
    )
    call = plan(skill_problem("move")[0], PlannerConfig(name="fast-downward"))
    assert call.status == "error" and "plan failed validation" in call.reason and "teleport" in call.reason


# -- traces that cannot be written -----------------------------------------------------------------------------


def _doc() -> dict[str, Any]:
    return {"schema_version": 1, "steps": [], "result": {"success": True}}


def _no_leftovers(d: Path) -> list[str]:
    return [p.name for p in d.iterdir()]


@pytest.mark.parametrize("err", (errno.ENOSPC, errno.EDQUOT, errno.EIO))
def test_trace_on_a_full_disk(err: int, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The disk fills at the write: one-line error, no temporary file, the old trace (if any) untouched."""
    out = tmp_path / "t.json"
    out.write_text('{"old": true}\n')
    fsync = os.fsync

    def full(fd: int) -> None:
        raise OSError(err, os.strerror(err))

    monkeypatch.setattr(trace_mod.os, "fsync", full)
    with pytest.raises(trace_mod.TraceWriteError) as e:
        trace_mod.write_trace(_doc(), out)
    msg = str(e.value)
    assert "\n" not in msg and str(out) in msg and os.strerror(err) in msg and "--trace" in msg
    assert _no_leftovers(tmp_path) == ["t.json"] and json.loads(out.read_text()) == {"old": True}
    monkeypatch.setattr(trace_mod.os, "fsync", fsync)
    assert json.loads(trace_mod.write_trace(_doc(), out).read_text()) == _doc()


def test_trace_in_a_read_only_directory(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    ro = tmp_path / "ro"
    ro.mkdir()
    if os.geteuid() == 0:  # root writes anywhere: the file system's refusal is injected where it would come
        mkstemp = tempfile.mkstemp

        def refuse(*a: Any, **kw: Any) -> Any:
            if Path(str(kw.get("dir", ""))) == ro:
                raise OSError(errno.EROFS, os.strerror(errno.EROFS))
            return mkstemp(*a, **kw)

        monkeypatch.setattr(trace_mod.tempfile, "mkstemp", refuse)
    else:
        ro.chmod(0o555)
    try:
        with pytest.raises(UserError, match="cannot write the trace to .*ro/t.json"):
            trace_mod.write_trace(_doc(), ro / "t.json")
        assert _no_leftovers(ro) == []
    finally:
        ro.chmod(0o755)


def test_trace_under_a_file_is_a_one_line_error(tmp_path: Path) -> None:
    (tmp_path / "f").write_text("")
    with pytest.raises(UserError, match="cannot write the trace") as e:
        trace_mod.write_trace(_doc(), tmp_path / "f" / "t.json")
    assert "\n" not in str(e.value)


# -- whole episodes --------------------------------------------------------------------------------------------

TASK = ["--task", "pick_heat_then_place_in_recep:Potato:CounterTop", "--scene", "FloorPlan1", "--seed", "1"]


def _run(tmp_path: Path, name: str, *extra: str) -> tuple[int, dict[str, Any] | None]:
    out = tmp_path / f"{name}.json"
    code = main(["run", *TASK, "--trace", str(out), *extra])
    return code, json.loads(out.read_text()) if out.exists() else None


def _episode_is_normal(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, doc = _run(tmp_path, "after")
    assert code == 0 and doc is not None and doc["result"]["success"]
    assert all(it["call"]["status"] in ("solved", "unsolvable") for it in doc["iterations"])
    capsys.readouterr()


@pytest.mark.slow
@pytest.mark.parametrize("fault", ("kill", "hang", "invalid"))
def test_episode_with_a_machinery_fault_replans_and_the_next_is_normal(
    fault: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The fault hits the episode's first planner call; the agent replans and achieves the task anyway."""
    _warm()
    if fault == "kill":
        _during_calls(monkeypatch, lambda pid: os.kill(pid, signal.SIGKILL))
    elif fault == "hang":
        _stopped_before_call(monkeypatch)
    else:
        up_plan = engines.PddlText.up_plan
        left = [1]

        def wrong(self: Any, steps: list[tuple[str, ...]]) -> Any:
            if left and steps:
                left.pop()
                steps = [*steps[1:], steps[0]] if len(steps) > 1 else [("teleport", *steps[0][1:])]
            return up_plan(self, steps)

        monkeypatch.setattr(engines.PddlText, "up_plan", wrong)
    code, doc = _run(tmp_path, fault, "--set", "planner.timeout_s=2")
    assert doc is not None, capsys.readouterr()
    calls = [it["call"] for it in doc["iterations"]]
    if fault == "invalid":  # the first call that made a plan
        wrong = [c for c in calls if c["status"] == "error"]
        assert len(wrong) == 1 and wrong[0]["reason"].startswith("plan failed validation"), calls
    else:
        expected = {"kill": ("solved", "unsolvable"), "hang": ("timeout",)}[fault]
        assert calls[0]["status"] in expected, calls[0]
        assert all(c["status"] != "error" for c in calls)
    assert code == 0 and doc["result"]["success"], doc["result"]
    assert trace_mod.validation_errors(doc) == []
    monkeypatch.undo()
    monkeypatch.delenv("EGOAGENT_NO_PLANNER_SERVER", raising=False)
    _episode_is_normal(tmp_path, capsys)


@pytest.mark.slow
def test_episode_whose_trace_cannot_be_written(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """The result is printed, then one error line (exit 2); no file is left; the next episode writes its trace."""

    def full(fd: int) -> None:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(trace_mod.os, "fsync", full)
    code, doc = _run(tmp_path, "full")
    out, err = capsys.readouterr()
    assert code == 2 and doc is None and _no_leftovers(tmp_path) == []
    assert "SUCCESS" in out and "trace: not written" in out
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: cannot write the trace") and "No space" in lines[0]
    monkeypatch.undo()
    _episode_is_normal(tmp_path, capsys)
