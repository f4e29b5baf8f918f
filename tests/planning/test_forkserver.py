"""The planner processes: fork server and its fallback, unsolvable-by-translator, errors, timeouts, scratch files."""

from __future__ import annotations

import multiprocessing
import os
import tempfile
import threading
import time
from pathlib import Path

import pytest
from unified_planning.engines import PlanGenerationResultStatus as UPStatus
from unified_planning.shortcuts import OneshotPlanner

from egoagent.planning import engines, forkserver
from egoagent.planning.config import PlannerConfig
from egoagent.planning.dispatch import DEFAULT_DOMAIN, plan
from egoagent.planning.pddl import load_domain
from egoagent.planning.scratch import scratch_dir
from egoagent.planning.write import domain_text

from .conftest import skill_problem

MODES = ("server", "fallback")


@pytest.fixture(params=MODES)
def mode(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Each test once through the fork server and once with it turned off (a fresh process per call)."""
    if request.param == "fallback":
        monkeypatch.setenv("EGOAGENT_NO_FORKSERVER", "1")
    else:
        monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    return str(request.param)


def _unsolvable_open() -> object:
    spec, _ = skill_problem("openObject")
    spec.init.discard(("openable", "fridge_1"))
    return spec


@pytest.mark.parametrize("planner", ("fast-downward", "pyperplan"))
def test_both_modes_solve_and_report_the_planners_time(planner: str, mode: str) -> None:
    spec, expected = skill_problem("putObject")
    call = plan(spec, PlannerConfig(name=planner))
    assert call.status == "solved", call.reason
    assert call.plan == expected and call.validated
    assert call.planner_time and call.planner_time > 0


def test_translator_proof_of_unsolvability_skips_the_search(mode: str) -> None:
    call = plan(_unsolvable_open(), PlannerConfig(name="fast-downward"))  # type: ignore[arg-type]
    assert call.status == "unsolvable" and call.plan == []
    assert "proved" in call.reason
    assert call.times["search"] == 0.0 and call.planner_time == call.times["translate"]
    res = _engine_on(_problem_text(_unsolvable_open()))
    assert res.status == UPStatus.UNSOLVABLE_PROVEN  # type: ignore[attr-defined]
    log = " ".join(m.message for m in res.log_messages)  # type: ignore[attr-defined]
    assert "Generating unsolvable task" in log and "Total time" not in log
    assert "search_time" not in res.metrics  # type: ignore[attr-defined]


def _problem_text(spec: object) -> str:
    from egoagent.planning.write import write_pddl

    s = spec  # a ProblemSpec
    return write_pddl(load_domain(DEFAULT_DOMAIN), s.name, s.objects, s.init, s.goal, with_domain=False)[1]  # type: ignore[attr-defined]


def test_a_search_that_runs_then_a_translator_proof(mode: str) -> None:
    """Consecutive calls share the scratch directory: the second must not see the first one's plan."""
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    call = plan(_unsolvable_open(), cfg)  # type: ignore[arg-type]
    assert call.status == "unsolvable" and call.plan == []


def test_tiny_timeout(mode: str) -> None:
    call = plan(skill_problem("putObject")[0], PlannerConfig(name="fast-downward", timeout_s=0.001))
    assert call.status == "timeout"


def _engine_on(problem_text: str, planner: str = engines.FD_ENGINE) -> object:
    dom = load_domain(DEFAULT_DOMAIN)
    problem = engines.PddlText(domain_text(dom), problem_text, dom, {}, "broken")
    with OneshotPlanner(name=planner) as p:
        return p.solve(problem, timeout=30)


def test_translator_input_error_is_an_internal_error_with_its_message(mode: str) -> None:
    res = _engine_on(
        "(define (problem p) (:domain alfred) (:objects loc_0 - nosuchtype) (:init) (:goal (and)))"
    )
    assert res.status == UPStatus.INTERNAL_ERROR  # type: ignore[attr-defined]
    log = " ".join(m.message for m in res.log_messages)  # type: ignore[attr-defined]
    assert "nosuchtype" in log


def test_pyperplan_crash_is_an_internal_error(mode: str) -> None:
    res = _engine_on("(define (problem p) (:domain alfred)", engines.PYPERPLAN_ENGINE)
    assert res.status == UPStatus.INTERNAL_ERROR  # type: ignore[attr-defined]


def _children(pid: int) -> list[int]:
    path = Path(f"/proc/{pid}/task/{pid}/children")
    if not path.exists():
        pytest.skip("needs Linux /proc children lists")
    return [int(x) for x in path.read_text().split()]


def test_server_reaps_killed_workers_and_keeps_one_spare(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    cfg = PlannerConfig(name="fast-downward")
    for timeout in (0.001, 0.02, 0.05):
        plan(skill_problem("heatObject")[0], cfg.model_copy(update={"timeout_s": timeout}))
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = forkserver.SERVER._proc
    assert proc is not None
    for _ in range(100):  # the server reaps and forks its next spare after it has answered
        if len(_children(proc.pid)) == 1:
            break
        time.sleep(0.05)
    assert len(_children(proc.pid)) == 1  # the spare; no zombies of killed workers or their searches


def test_server_that_died_is_replaced(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = forkserver.SERVER._proc
    assert proc is not None
    proc.kill()
    proc.wait()
    call = plan(skill_problem("putObject")[0], cfg)
    assert call.status == "solved", call.reason


def test_server_survives_timeouts_and_errors(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same server process answers a run of calls that time out, fail and succeed."""
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = forkserver.SERVER._proc
    for _ in range(10):
        plan(skill_problem("heatObject")[0], cfg.model_copy(update={"timeout_s": 0.001}))
        _engine_on("(define (problem p) (:domain alfred)")
        assert plan(skill_problem("move")[0], cfg).status == "solved"
    assert forkserver.SERVER._proc is proc and proc is not None and proc.poll() is None


class _Boom(Exception):
    pass


def test_call_cut_short_kills_its_worker_and_leaves_nothing_for_the_next(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """An exception while the worker runs (a signal handler's) kills the worker; the server and next call go on."""
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = forkserver.SERVER._proc
    wait = forkserver.ForkServer._wait
    pids: list[int] = []

    def cut(pid: int, done: int, deadline: float) -> int | None:
        pids.append(pid)
        raise _Boom("interrupted")

    monkeypatch.setattr(forkserver.ForkServer, "_wait", staticmethod(cut))
    call = plan(skill_problem("heatObject")[0], cfg)
    assert call.status == "error" and "interrupted" in call.reason
    monkeypatch.setattr(forkserver.ForkServer, "_wait", staticmethod(wait))
    spec, expected = skill_problem("putObject")
    call = plan(spec, cfg)
    assert call.status == "solved" and call.plan == expected
    assert forkserver.SERVER._proc is proc and proc is not None and proc.poll() is None
    for _ in range(100):  # the interrupted worker was killed (and reaped by the server)
        if not Path(f"/proc/{pids[0]}").exists():
            break
        time.sleep(0.05)
    assert not Path(f"/proc/{pids[0]}").exists()


def test_forked_child_does_not_share_the_server(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    assert plan(skill_problem("move")[0], PlannerConfig(name="fast-downward")).status == "solved"
    assert forkserver.SERVER._proc is not None
    pid = os.fork()
    if pid == 0:
        os._exit(0 if forkserver.SERVER._proc is None else 1)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0


def test_scratch_dir_is_emptied_and_per_thread() -> None:
    d = scratch_dir()
    (d / "sas_plan").write_text("(move loc_0 loc_1)\n")
    (d / "sub").mkdir()
    assert scratch_dir() == d and list(d.iterdir()) == []
    other: list[Path] = []
    t = threading.Thread(target=lambda: other.append(scratch_dir()))
    t.start()
    t.join()
    assert other[0] != d and other[0].is_dir()


def _scratch_in_child(q: object) -> None:
    q.put(str(scratch_dir()))  # type: ignore[attr-defined]


def test_scratch_dir_of_a_multiprocessing_child_is_removed() -> None:
    """Pool workers end with os._exit (no atexit); their scratch directories still go."""
    ctx = multiprocessing.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_scratch_in_child, args=(q,))
    p.start()
    path = Path(q.get(timeout=30))
    p.join(30)
    assert p.exitcode == 0 and not path.exists()


def test_once_mode_runs_the_worker_code(tmp_path: Path) -> None:
    """The fallback's entry point: an unknown kind is exit code 2; a translation writes its SAS file."""
    assert forkserver.main(["--once", "nosuchkind"]) == 2
    call = plan(skill_problem("move")[0], PlannerConfig(name="fast-downward", save_pddl_dir=str(tmp_path)))
    assert call.pddl_dir is not None
    d, sas = Path(call.pddl_dir), tmp_path / "again.sas"
    assert (
        forkserver.main(["--once", "translate", str(d / "domain.pddl"), str(d / "problem.pddl"), str(sas)])
        == 0
    )
    assert sas.read_text().startswith("begin_version")


def test_search_started_ahead_is_swapped_when_the_options_differ(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """The spare starts the last call's search configuration; a call with another one gets its own search."""
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    spec, expected = skill_problem("putObject")
    signature = {"fast-downward": "lazy best first search", "blind-bfs": "blind search heuristic"}
    for name in ("fast-downward", "fast-downward", "blind-bfs", "blind-bfs", "pyperplan", "fast-downward"):
        call = plan(spec, PlannerConfig(name=name, save_pddl_dir=str(tmp_path)))
        assert call.status == "solved" and call.plan == expected, (name, call.reason)
        if name in signature:
            assert call.pddl_dir is not None
            log = (Path(call.pddl_dir) / "search.log").read_text()
            assert all((sig in log) == (n == name) for n, sig in signature.items()), (name, log[:2000])


def test_the_code_is_reported_before_the_search_exits_and_its_log_is_completed(tmp_path: Path) -> None:
    """The worker answers at the search's final line; the rest of the search's output still reaches its log."""
    call = plan(skill_problem("move")[0], PlannerConfig(name="fast-downward", save_pddl_dir=str(tmp_path)))
    assert call.status == "solved" and call.pddl_dir is not None
    log = Path(call.pddl_dir) / "search.log"
    for _ in range(100):
        if "Peak memory" in log.read_text():
            break
        time.sleep(0.05)
    text = log.read_text()
    assert "Solution found." in text and "Peak memory" in text
    assert text.index("Solution found.") < text.index("Peak memory")


def test_server_ends_with_its_caller_and_removes_its_files(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("EGOAGENT_NO_FORKSERVER", raising=False)
    server = forkserver.ForkServer()
    monkeypatch.setattr(forkserver, "SERVER", server)
    assert plan(skill_problem("move")[0], PlannerConfig(name="fast-downward")).status == "solved"
    proc = server._proc
    assert proc is not None
    plans = list(Path(tempfile.gettempdir()).glob(f"egofork-{proc.pid}-*"))
    server.close()
    assert proc.poll() is not None
    assert plans and not any(d.exists() for d in plans)
