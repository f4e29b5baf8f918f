"""The planner processes: the resident server and its fallback, unsolvability, errors, timeouts, scratch files."""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from pathlib import Path

import pytest
from unified_planning.engines import PlanGenerationResultStatus as UPStatus
from unified_planning.shortcuts import OneshotPlanner

from egoagent.planning import client, engines, server
from egoagent.planning.config import PlannerConfig
from egoagent.planning.dispatch import DEFAULT_DOMAIN, plan
from egoagent.planning.pddl import load_domain
from egoagent.planning.scratch import scratch_dir
from egoagent.planning.write import domain_text

from .conftest import skill_problem

MODES = ("server", "fallback")


@pytest.fixture(autouse=True)
def _server_on(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every test uses the planner server unless it turns it off (the ``mode`` fixture's fallback)."""
    monkeypatch.delenv("EGOAGENT_NO_PLANNER_SERVER", raising=False)


@pytest.fixture(params=MODES)
def mode(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Each test once through the planner server and once with it turned off (a fresh process per call)."""
    if request.param == "fallback":
        monkeypatch.setenv("EGOAGENT_NO_PLANNER_SERVER", "1")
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


def _engine_on(
    problem_text: str,
    planner: str = engines.FD_ENGINE,
    objects: dict[str, str] | None = None,
    work_dir: Path | None = None,
) -> object:
    dom = load_domain(DEFAULT_DOMAIN)
    problem = engines.PddlText(domain_text(dom), problem_text, dom, objects or {}, "broken")
    problem.work_dir = str(work_dir) if work_dir else None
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


def test_a_timeout_replaces_the_server_and_leaves_no_process_behind() -> None:
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    first = client.SERVER._proc
    assert first is not None
    searches = _settled_children(first.pid)
    assert len(searches) == 1  # the search started ahead for the next call
    for timeout in (0.001, 0.02):
        assert plan(skill_problem("heatObject")[0], cfg.model_copy(update={"timeout_s": timeout})).status in (
            "timeout",
            "solved",
        )
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    assert first.poll() is not None and _gone(searches[0])
    now = client.SERVER._proc
    assert now is not None and now.poll() is None
    assert len(_settled_children(now.pid)) == 1


def _settled_children(pid: int) -> list[int]:
    """The children of ``pid`` once the last call's search has been reaped (it is, just after the answer)."""
    for _ in range(100):
        kids = _children(pid)
        if len(kids) <= 1:
            break
        time.sleep(0.05)
    return kids


def _gone(pid: int) -> bool:
    """Whether a process has exited (a zombie that init has not reaped yet counts as gone)."""
    for _ in range(100):
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            return True
        if state in ("Z", "X"):
            return True
        time.sleep(0.05)
    return False


def test_server_that_died_is_replaced() -> None:
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = client.SERVER._proc
    assert proc is not None
    proc.kill()
    proc.wait()
    call = plan(skill_problem("putObject")[0], cfg)
    assert call.status == "solved", call.reason


def test_server_answers_a_run_of_failing_and_solved_calls() -> None:
    """Input errors, crashes and unsolvable tasks are answers: the same server process goes on."""
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = client.SERVER._proc
    for _ in range(5):
        _engine_on("(define (problem p) (:domain alfred)")
        _engine_on("(define (problem p) (:domain alfred)", engines.PYPERPLAN_ENGINE)
        assert plan(_unsolvable_open(), cfg).status == "unsolvable"  # type: ignore[arg-type]
        assert plan(skill_problem("move")[0], cfg).status == "solved"
        assert plan(skill_problem("move")[0], PlannerConfig(name="pyperplan")).status == "solved"
    assert client.SERVER._proc is proc and proc is not None and proc.poll() is None


def test_a_problem_translates_the_same_whatever_ran_before(tmp_path: Path) -> None:
    """Calls share the server's process but no translator state: the same input, the same output and warnings."""
    spec, _ = skill_problem("putObject")
    spec.init.add(("atLocation", "loc_0"))  # written once; the translator warns about nothing here
    cfg = PlannerConfig(name="fast-downward", save_pddl_dir=str(tmp_path))
    first = plan(spec, cfg)
    for name in ("heatObject", "sliceObject", "toggleOn", "cleanObject"):
        plan(skill_problem(name)[0], cfg)
    again = plan(spec, cfg)
    assert first.pddl_dir and again.pddl_dir
    a, b = Path(first.pddl_dir), Path(again.pddl_dir)
    assert (a / "output.sas").read_bytes() == (b / "output.sas").read_bytes()
    assert _counters((a / "fd.log").read_text()) == _counters((b / "fd.log").read_text())


def _counters(log: str) -> list[str]:
    return [
        x for x in log.splitlines() if "effect conditions simplified" in x or "implied preconditions" in x
    ]


def test_warnings_are_printed_in_every_call_that_earns_them(tmp_path: Path) -> None:
    spec = skill_problem("move")[0]
    text = _problem_text(spec).replace("(:init", "(:init (atLocation loc_0)", 1)
    for _ in range(2):
        res = _engine_on(text, objects=spec.objects, work_dir=tmp_path)
        assert res.status == UPStatus.SOLVED_SATISFICING  # type: ignore[attr-defined]
        assert "specified twice" in (tmp_path / "fd.log").read_text()


def test_server_retires_above_its_memory_limit(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("EGOAGENT_PLANNER_SERVER_MAX_MB", "1")
    own = client.PlannerServer()
    monkeypatch.setattr(client, "SERVER", own)
    pids: list[int] = []
    start = own._start

    def spy() -> object:
        proc = start()
        pids.append(proc.pid)
        return proc

    monkeypatch.setattr(own, "_start", spy)
    for _ in range(2):
        assert plan(skill_problem("move")[0], PlannerConfig(name="fast-downward")).status == "solved"
        assert own._proc is None  # it said it would retire, and was let go
    assert len(pids) == 2 and pids[0] != pids[1]


class _Boom(Exception):
    pass


def test_call_cut_short_kills_the_server_and_leaves_nothing_for_the_next(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """An exception while the call runs (a signal handler's) kills the server; the next call gets a new one."""
    cfg = PlannerConfig(name="fast-downward")
    assert plan(skill_problem("move")[0], cfg).status == "solved"
    proc = client.SERVER._proc
    answer = client.PlannerServer._answer

    def cut(self: client.PlannerServer, proc: object, deadline: float) -> object:
        raise _Boom("interrupted")

    monkeypatch.setattr(client.PlannerServer, "_answer", cut)
    call = plan(skill_problem("heatObject")[0], cfg)
    assert call.status == "error" and "interrupted" in call.reason
    assert proc is not None and proc.poll() is not None and client.SERVER._proc is None
    monkeypatch.setattr(client.PlannerServer, "_answer", answer)
    spec, expected = skill_problem("putObject")
    call = plan(spec, cfg)
    assert call.status == "solved" and call.plan == expected


def test_forked_child_does_not_share_the_server() -> None:
    assert plan(skill_problem("move")[0], PlannerConfig(name="fast-downward")).status == "solved"
    assert client.SERVER._proc is not None
    pid = os.fork()
    if pid == 0:
        os._exit(0 if client.SERVER._proc is None else 1)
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
    assert server.main(["--once", "nosuchkind"]) == 2
    call = plan(skill_problem("move")[0], PlannerConfig(name="fast-downward", save_pddl_dir=str(tmp_path)))
    assert call.pddl_dir is not None
    d, sas = Path(call.pddl_dir), tmp_path / "again.sas"
    assert (
        server.main(["--once", "translate", str(d / "domain.pddl"), str(d / "problem.pddl"), str(sas)]) == 0
    )
    assert sas.read_text().startswith("begin_version")


def test_search_started_ahead_is_swapped_when_the_options_differ(tmp_path: Path) -> None:
    """The spare starts the last call's search configuration; a call with another one gets its own search."""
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
    own = client.PlannerServer()
    monkeypatch.setattr(client, "SERVER", own)
    assert plan(skill_problem("move")[0], PlannerConfig(name="fast-downward")).status == "solved"
    proc = own._proc
    assert proc is not None
    plans = [Path(own._plan_dir)] if own._plan_dir else []
    searches = _settled_children(proc.pid)
    own.close()
    assert proc.poll() is not None
    assert plans and not any(d.exists() for d in plans)
    assert searches and all(_gone(p) for p in searches)


def test_a_text_is_sent_once_and_again_to_a_new_server(monkeypatch: pytest.MonkeyPatch) -> None:
    """An unchanged domain goes as null to the server that has it, and whole to a server started since."""
    own = client.PlannerServer()
    monkeypatch.setattr(client, "SERVER", own)
    sent: list[dict[str, object]] = []
    dumps = client.json.dumps

    def spy(obj: object, **kw: object) -> str:
        if isinstance(obj, dict) and "texts" in obj:
            sent.append(dict(obj["texts"]))  # type: ignore[arg-type]
        return dumps(obj, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(client.json, "dumps", spy)
    cfg = PlannerConfig(name="fast-downward")
    for name in ("move", "putObject"):
        spec, expected = skill_problem(name)
        call = plan(spec, cfg)
        assert call.status == "solved" and call.plan == expected, call.reason
    own._kill()  # as after a timeout
    call = plan(skill_problem("move")[0], cfg)
    assert call.status == "solved", call.reason
    domain = [[t for n, t in texts.items() if n.endswith("domain.pddl")][0] for texts in sent]
    assert isinstance(domain[0], str) and domain[1] is None and isinstance(domain[2], str)
    assert all(isinstance(t, str) for texts in sent for n, t in texts.items() if n.endswith("problem.pddl"))


def test_server_refuses_a_reference_to_a_text_it_was_not_sent() -> None:
    server._KEPT.clear()
    assert server._texts({"a.pddl": "(define)"}) == {"a.pddl": "(define)"}
    assert server._texts({"a.pddl": None, "b.pddl": "(x)"}) == {"a.pddl": "(define)", "b.pddl": "(x)"}
    with pytest.raises(ValueError, match="c.pddl"):
        server._texts({"c.pddl": None})
    server._KEPT.clear()


def test_fallback_search_log_is_complete_when_the_call_returns(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """A fresh process per call (no server) waits for its search's exit, so nothing of it is left running."""
    monkeypatch.setenv("EGOAGENT_NO_PLANNER_SERVER", "1")
    call = plan(skill_problem("move")[0], PlannerConfig(name="fast-downward", save_pddl_dir=str(tmp_path)))
    assert call.status == "solved" and call.pddl_dir is not None
    text = (Path(call.pddl_dir) / "search.log").read_text()
    assert "Solution found." in text and "Peak memory" in text


CLI = "import sys; from egoagent.cli import main; sys.argv[0] = 'egoagent'; main()"


def _long_unsolvable(folder: Path, n: int = 20) -> tuple[Path, Path]:
    """A problem the translator cannot prove unsolvable and a search takes long to exhaust (2**n states): ``n``
    switches to turn on, but the goal also needs ``finished``, reached only with all off, after which none turns."""
    acts = [
        f"(:action on{i} :precondition (and (off{i}) (ready)) :effect (and (on{i}) (not (off{i}))))\n"
        f"(:action off{i} :precondition (and (on{i}) (ready)) :effect (and (off{i}) (not (on{i}))))"
        for i in range(n)
    ]
    offs = " ".join(f"(off{i})" for i in range(n))
    acts.append(f"(:action finish :precondition (and {offs} (ready)) :effect (and (finished) (not (ready))))")
    preds = " ".join(f"(on{i}) (off{i})" for i in range(n))
    domain, problem = folder / "switches.pddl", folder / "switches-problem.pddl"
    domain.write_text(
        f"(define (domain switches) (:predicates {preds} (ready) (finished))\n" + "\n".join(acts) + ")"
    )
    ons = " ".join(f"(on{i})" for i in range(n))
    problem.write_text(
        f"(define (problem p) (:domain switches) (:init (ready) {offs}) (:goal (and (finished) {ons})))"
    )
    return domain, problem


@pytest.mark.parametrize("mode", MODES)
def test_a_planner_process_ends_with_a_caller_killed_mid_search(tmp_path: Path, mode: str) -> None:
    """SIGKILL of the caller (a worker killed with its driver) leaves no planner process, search or plan directory:
    before, the search went on until it ended by itself."""
    import signal
    import subprocess
    import sys

    from egoagent.bench.procs import children

    domain, problem = _long_unsolvable(tmp_path)
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    if mode == "fallback":
        env["EGOAGENT_NO_PLANNER_SERVER"] = "1"
    else:
        env.pop("EGOAGENT_NO_PLANNER_SERVER", None)
    caller = subprocess.Popen(
        [sys.executable, "-c", CLI, "plan", str(domain), str(problem), "--timeout", "600"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    planner: list[int] = []
    search: list[int] = []
    for _ in range(600):  # until the caller's planner process has a search running (60 s at most)
        planner = children(caller.pid)
        search = [p for pid in planner for p in children(pid)]
        if search and any(b"downward" in Path(f"/proc/{p}/cmdline").read_bytes() for p in search):
            break
        time.sleep(0.1)
    assert planner and search, "the caller's planner process never started its search"
    time.sleep(0.5)  # the search is under way
    caller.send_signal(signal.SIGKILL)
    caller.wait()
    assert all(_gone(p) for p in planner + search)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith("egoplanner-")]
