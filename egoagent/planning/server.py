"""A resident planner process: Fast Downward's translator and pyperplan imported once and run in it, call by call.

Starting a Python process and importing the translator costs 0.06-0.15 s a call, more than a small problem's own
translation; forking a warm process per call still costs about 1,200 copy-on-write page faults and 13 ms of CPU.
So one child process of ours runs every planner call of its caller in turn. It reads one JSON request per line,
runs the translator (then hands its output to Fast Downward's search binary) or pyperplan with their output
redirected to the request's log file, and answers one line with the exit code. The search binary for the next
call is started once the answer is out (with the same options; a call with other options starts its own), so
its start-up is off the call's path, and the search's exit code is answered when it prints its final line, not
once its process has exited.

Calls share no state through the translator: its options, counters and once-only warnings are reset before each
call (``tests/planning/test_server.py`` checks that a problem's output does not depend on what ran before). A call
that times out or is cut short kills the process and its search; the next call starts a new one, as it does after
the process has retired itself for holding more than ``RECYCLE_RSS_MB``. If the process cannot be used, callers
fall back to a fresh process per call (``python -m egoagent.planning.server --once KIND ARGS``, the same code).
"""

from __future__ import annotations

import argparse
import atexit
import functools
import gc
import io
import json
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from typing import Any

GRACE_S = 2.0  # how long a killed server may take to go
# A server holding more memory than this (MB) after a call retires; the next call starts a new one.
RECYCLE_RSS_MB = float(os.environ.get("EGOAGENT_PLANNER_SERVER_MAX_MB", "1024"))
# Fast Downward's exit code when the translator proves the task unsolvable (driver/returncodes.py).
TRANSLATE_UNSOLVABLE = 10
# The search binary's last line before it exits with the code (its utils/system.cc). Other outcomes (errors,
# limits) are taken from its exit status.
_FINAL_CODE = {
    b"Solution found.": 0,
    b"Task is provably unsolvable.": 11,
    b"Search stopped without finding a solution.": 12,
}
_PROVEN_UNSOLVABLE: list[str] = []  # why the translator proved this call's task unsolvable
_OPTIONS: dict[str, Any] = {}  # the translator's options for "DOMAIN PROBLEM --sas-file SAS", parsed once
_RESIDENT: list[str] = []  # set in the server: its directory for the plans of searches started ahead


def _translate(domain: str, problem: str, sas: str, texts: dict[str, str] | None = None) -> int:
    """Fast Downward's translator on the files (or on ``texts``, by file name); code 10 if it proves unsolvability."""
    from fast_downward.translate import main as translator
    from fast_downward.translate import options, pddl_parser
    from fast_downward.translate.pddl_parser import pddl_file, warning

    pddl_file.file_open = functools.partial(
        _open_text, texts or {}
    )  # the parser's hook for opening its input
    _watch_unsolvable(translator)
    _PROVEN_UNSOLVABLE.clear()
    translator.simplified_effect_condition_counter = 0  # statistics it prints, kept per process
    translator.added_implied_precondition_counter = 0
    warning.printed_warnings.clear()  # each warning once per call, not once per process
    # What options.set_options([domain, problem, "--sas-file", sas]) sets, without building its parser again.
    options.options = argparse.Namespace(
        **{**_options(), "domain": domain, "problem": problem, "sas_file": sas}
    )
    try:
        translator.main()
    except pddl_parser.ParseError as e:
        print(e)
        return 31
    except MemoryError:
        return 20
    return TRANSLATE_UNSOLVABLE if _PROVEN_UNSOLVABLE else 0


def _open_text(texts: dict[str, str], name: str, *args: Any, **kwargs: Any) -> Any:
    """A file of the request's texts as a stream of lines, or a real file."""
    if name in texts:
        return io.StringIO(texts[name])
    return open(name, *args, **kwargs)  # noqa: SIM115 - the parser reads it to its end


def _options() -> dict[str, Any]:
    if not _OPTIONS:
        from fast_downward.translate import options

        _OPTIONS.update(vars(options.get_arg_parser().parse_args(["DOMAIN", "PROBLEM", "--sas-file", "SAS"])))
    return _OPTIONS


def _watch_unsolvable(translator: Any) -> None:
    """Note when the translator writes its trivially unsolvable task (it does so only when it proves that)."""
    write_unsolvable = translator.unsolvable_sas_task
    if getattr(write_unsolvable, "egoagent_watch", False):
        return

    def unsolvable_sas_task(msg: str) -> Any:
        _PROVEN_UNSOLVABLE.append(msg)
        return write_unsolvable(msg)

    unsolvable_sas_task.egoagent_watch = True  # type: ignore[attr-defined]
    translator.unsolvable_sas_task = unsolvable_sas_task


class _Search:
    """The search binary, started before its task exists so that its start-up (2 ms) is off the call's path.

    It reads its task from a pipe and writes its output to another, which we copy to the log and watch for its
    final line. Its own timer counts CPU time, so the wait does not show in its "Total time".
    """

    def __init__(self, binary: str, search: str, plan_file: str) -> None:
        self.binary, self.search, self.plan_file = binary, search, plan_file
        task_r, self._task = os.pipe()
        self._out, out_w = os.pipe()
        try:
            self.pid = os.posix_spawn(
                binary,
                [binary, "--search", search, "--internal-plan-file", plan_file],
                os.environ,
                file_actions=[
                    (os.POSIX_SPAWN_DUP2, task_r, 0),
                    (os.POSIX_SPAWN_DUP2, out_w, 1),
                    (os.POSIX_SPAWN_DUP2, out_w, 2),
                ],
            )
        except BaseException:
            os.close(self._task)
            os.close(self._out)
            raise
        finally:
            os.close(task_r)
            os.close(out_w)
        self._status: int | None = None
        self._log: Any = None

    def run(self, sas: str, log: str, plan_file: str) -> int:
        """Hand it the translator's output; its exit code, once its final line is out (or it has exited).

        Its plan, if it wrote one, is moved to ``plan_file``; its output so far is in ``log`` (``finish`` adds
        the rest).
        """
        self._send(sas)
        self._log = open(log, "wb")  # noqa: SIM115 - closed by finish(), after the code is answered
        code = None
        line = b""
        while code is None:
            chunk = os.read(self._out, 65536)
            if not chunk:
                code = self.reap()
                break
            self._log.write(chunk)
            *lines, line = (line + chunk).split(b"\n")
            code = next((_FINAL_CODE[x] for x in lines if x in _FINAL_CODE), None)
        self._log.flush()
        if os.path.exists(self.plan_file):
            _move(self.plan_file, plan_file)
        return code

    def _send(self, sas: str) -> None:
        try:
            with open(sas, "rb") as f:
                while chunk := f.read(1 << 20):
                    view = memoryview(chunk)
                    while view:
                        view = view[os.write(self._task, view) :]
        except BrokenPipeError:
            pass  # it exited early; its exit code says why
        finally:
            os.close(self._task)
            self._task = -1

    @property
    def out(self) -> int:
        return self._out

    def drain(self) -> bool:
        """After the answer, when its output is readable: copy it to the log; True once it has exited (reaped)."""
        chunk = os.read(self._out, 65536)
        if chunk:
            if self._log is not None:  # None if the call failed before the search started
                self._log.write(chunk)
            return False
        if self._log is not None:
            self._log.close()
        os.close(self._out)
        self._out = -1
        self.reap()
        return True

    def finish(self) -> None:
        """The rest of its output into the log, and its exit (waited for)."""
        while not self.drain():
            pass

    def reap(self) -> int:
        if self._status is None:
            _, status = os.waitpid(self.pid, 0)
            self._status = os.waitstatus_to_exitcode(status)
        return self._status

    def stop(self) -> None:
        """Kill a search that never got its task, and reap it."""
        if self._status is None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.reap()
        for fd in (self._task, self._out):
            if fd >= 0:
                os.close(fd)
        self._task = self._out = -1


def _move(src: str, dst: str) -> None:
    try:
        os.replace(src, dst)
    except OSError:  # another file system
        shutil.move(src, dst)


_AHEAD: list[_Search] = []  # the search started for the next call (at most one)
_RUNNING: list[_Search] = []  # this call's search; after the answer, it is drained while the server waits


def _new_search(binary: str, search: str) -> _Search:
    """A search process whose plan goes to a file of its own (in the server's directory, or a temporary one)."""
    plans = _RESIDENT[0] if _RESIDENT else tempfile.gettempdir()
    return _Search(binary, search, os.path.join(plans, f"plan-{os.getpid()}-{time.monotonic_ns()}"))


def _start_ahead(msg: dict[str, Any]) -> None:
    """After an ``fd`` call, start a search with its options for the next one (off the next call's path)."""
    if not _AHEAD and msg.get("kind") == "fd" and len(msg.get("args", [])) == 7:
        _AHEAD.append(_new_search(binary=msg["args"][5], search=msg["args"][4]))


def _take_search(binary: str, search: str) -> _Search:
    """The search started ahead if its options match (else it is stopped), or a new one started now."""
    if _AHEAD and (_AHEAD[0].binary, _AHEAD[0].search) == (binary, search):
        return _AHEAD.pop()
    for proc in _AHEAD:
        proc.stop()
    _AHEAD.clear()
    return _new_search(binary, search)


def _work(kind: str, args: list[str], texts: dict[str, str] | None = None) -> int:
    if kind == "fd":  # translate, then search
        domain, problem, sas, plan_file, search, binary, search_log = args
        proc = _take_search(binary, search)  # starting while the translator runs, if none was started ahead
        try:
            code = _translate(domain, problem, sas, texts)
        except BaseException:
            proc.stop()
            raise
        if code != 0:  # no search needed: in the server, it waits for the next call
            if _RESIDENT and not _AHEAD:
                _AHEAD.append(proc)
            else:
                proc.stop()
            return code
        _RUNNING.append(proc)
        return proc.run(sas, search_log, plan_file)
    if kind == "translate":
        domain, problem, sas = args
        return _translate(domain, problem, sas)
    if kind == "pyperplan":
        from egoagent.planning.pyperplan_run import main as run

        return run(args)
    if kind == "up":  # UP's own path for any other engine (imports unified_planning on first use)
        from egoagent.planning import up_path

        return up_path.run(args, texts)
    return 2


def _run_worker(kind: str, args: list[str], texts: dict[str, str] | None = None) -> int:
    """``_work`` with a crash or ``sys.exit`` turned into an exit code (the traceback goes to the output)."""
    try:
        return _work(kind, args, texts)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else 1
    except Exception:  # noqa: BLE001 - a crash is reported as an exit code
        import traceback

        traceback.print_exc()
        return 1


_KEPT: dict[
    str, str
] = {}  # the last request's texts by name (a request sends null for one that is unchanged)


def _texts(sent: dict[str, str | None] | None) -> dict[str, str]:
    """The request's texts, with those it sent as null taken from the last request's."""
    missing = [name for name, text in (sent or {}).items() if text is None and name not in _KEPT]
    if missing:
        raise ValueError(f"the request refers to texts this server was not sent: {missing}")
    texts = {name: _KEPT[name] if text is None else text for name, text in (sent or {}).items()}
    _KEPT.clear()
    _KEPT.update(texts)
    return texts


def _call(msg: dict[str, Any], stderr: int) -> int:
    """One request, with the process's output (fds 1 and 2) in its log file for its duration."""
    fd = os.open(msg["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    try:
        try:
            texts = _texts(msg.get("texts"))
        except ValueError as e:
            print(e)
            return 1
        return _run_worker(msg["kind"], msg["args"], texts)
    finally:
        sys.stdout.flush()
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)
        os.dup2(stderr, 2)


def _lines(fd: int, exiting: list[_Search]) -> Any:
    """The lines read from ``fd`` until its end; meanwhile the output of ``exiting`` searches goes to their logs.

    Large reads: a request with its texts is tens of KB. A search that has answered is left to exit while the
    next request is served (its exit takes about a millisecond).
    """
    buf = b""
    while True:
        while b"\n" not in buf:
            ready = select.select([fd, *(p.out for p in exiting)], [], [])[0]
            exiting[:] = [p for p in exiting if p.out not in ready or not p.drain()]
            if fd in ready:
                chunk = os.read(fd, 1 << 20)
                if not chunk:
                    return
                buf += chunk
        line, _, buf = buf.partition(b"\n")
        yield line


def _rss_mb() -> float:
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        return 0.0


def serve() -> None:
    """The server loop (``python -m egoagent.planning.server``): requests on stdin, answers on stdout."""
    import fast_downward.translate.main as translator
    import pyperplan.planner  # noqa: F401 - imported once, used by every call

    import egoagent.planning.pyperplan_run  # noqa: F401

    _watch_unsolvable(translator)
    _options()
    _RESIDENT.append(tempfile.mkdtemp(prefix=f"egoplanner-{os.getpid()}-"))
    answers, stderr = os.dup(1), os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.close(null)
    sys.stdout = sys.stderr = os.fdopen(1, "w", buffering=1, closefd=False)  # fd 1: the current call's log
    gc.freeze()  # what is loaded now is never garbage: collections skip it
    exiting: list[_Search] = []  # searches that have answered, until they exit
    try:
        for line in _lines(0, exiting):
            msg = json.loads(line)
            code = _call(msg, stderr)
            retire = _rss_mb() > RECYCLE_RSS_MB
            os.write(answers, (json.dumps({"code": code, "retire": retire}) + "\n").encode())
            exiting += _RUNNING
            _RUNNING.clear()
            if retire:
                break
            _start_ahead(msg)
    finally:
        for proc in exiting + _RUNNING:
            proc.finish()
        for proc in _AHEAD:
            proc.stop()
        shutil.rmtree(_RESIDENT[0], ignore_errors=True)


class PlannerServer:
    """The caller's side: one server process per process of ours, used by one call at a time.

    A call that does not end with an answer (its deadline, an exception such as a signal handler's) kills the
    server and its search, so nothing of it reaches a later call; the next call starts a new server. A forked
    child of ours starts its own.
    """

    def __init__(self) -> None:
        self._forget()
        os.register_at_fork(after_in_child=self._after_fork)
        atexit.register(self.close)  # once: a server started later (after a timeout) is closed the same way

    def _forget(self) -> None:
        self._proc: subprocess.Popen[bytes] | None = None
        self._lock = threading.Lock()
        self._buf = b""
        self._kept: dict[str, str] = {}  # the texts the server holds from our last request

    def _after_fork(self) -> None:
        if self._proc is not None:  # the child's copies of the pipes; the parent's server is untouched
            for f in (self._proc.stdin, self._proc.stdout):
                if f is not None:
                    f.close()
        self._forget()

    def _start(self) -> subprocess.Popen[bytes]:
        if self._proc is None or self._proc.poll() is not None:
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "egoagent.planning.server"],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                start_new_session=True,
            )
            self._buf = b""
            self._kept = {}
        return self._proc

    def run(
        self,
        kind: str,
        args: list[str],
        log: str,
        deadline: float,
        texts: dict[str, str] | None = None,
        while_waiting: Callable[[], None] | None = None,
    ) -> int | None:
        """Run a call in the server; its exit code, or None if it was killed at ``deadline``.

        ``texts``: file contents by name, which the translator reads instead of those files (a text the server
        has from the last request, such as an unchanged domain, is not sent again). ``while_waiting``: the
        caller's own work, done once the request is out, while the server works (it must not raise).
        """
        request: dict[str, Any] = {"kind": kind, "args": args, "log": log}
        with self._lock:
            proc = self._start()
            assert proc.stdin is not None
            if texts:
                request["texts"] = {n: None if self._kept.get(n) == t else t for n, t in texts.items()}
            try:
                proc.stdin.write((json.dumps(request) + "\n").encode())
                proc.stdin.flush()
                if while_waiting is not None:
                    while_waiting()
                answer = self._answer(proc, deadline)
            except BaseException:
                self._kill()
                raise
            if answer is None:
                self._kill()
                return None
            self._kept = dict(texts or {})
            if answer.get("retire"):
                self.close()
            return int(answer["code"])

    def _answer(self, proc: subprocess.Popen[bytes], deadline: float) -> dict[str, Any] | None:
        """The server's answer line, or None at ``deadline``."""
        assert proc.stdout is not None
        fd = proc.stdout.fileno()
        while b"\n" not in self._buf:
            left = deadline - time.perf_counter()
            if left <= 0 or not select.select([fd], [], [], left)[0]:
                return None
            chunk = os.read(fd, 65536)
            if not chunk:
                raise RuntimeError("planner server exited")
            self._buf += chunk
        line, _, self._buf = self._buf.partition(b"\n")
        return json.loads(line)

    def _kill(self) -> None:
        """Kill the server and its search (its process group)."""
        if self._proc is not None:
            try:
                os.killpg(self._proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                self._proc.kill()
            self._proc.wait()
        self._proc = None

    def close(self) -> None:
        """Let the server go (it ends at the end of its input), killed if it does not within ``GRACE_S``."""
        if self._proc is not None and self._proc.poll() is None:
            assert self._proc.stdin is not None
            self._proc.stdin.close()
            try:
                self._proc.wait(timeout=GRACE_S)
            except subprocess.TimeoutExpired:
                self._kill()
        self._proc = None


SERVER = PlannerServer()


def main(argv: list[str]) -> int:
    """``--once KIND ARGS``: one call in this process (the fallback without a server); else serve."""
    if argv[:1] == ["--once"] and len(argv) >= 2:
        try:
            return _run_worker(argv[1], argv[2:])
        finally:
            for proc in _RUNNING:
                proc.finish()  # the rest of its log, and its exit
            for proc in _AHEAD:
                proc.stop()
    if argv:
        print("usage: python -m egoagent.planning.server [--once KIND ARGS...]", file=sys.stderr)
        return 2
    serve()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
