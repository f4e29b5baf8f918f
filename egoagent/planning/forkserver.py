"""A fork server for the Python planners: imports Fast Downward's translator and pyperplan once, forks per call.

Starting a Python process and importing the translator costs 0.06-0.15 s a call, more than a small problem's own
translation. The server is a single-threaded child of ours (so forking it is safe) that reads one JSON request per
line and hands it to a worker it forked ahead of time (so the fork is not on the caller's path). The worker runs
the translator (with the search binary started alongside, waiting for its task) or pyperplan, with its output in
log files, and reports its exit code through a pipe before it exits. The server answers the worker's pid, then
its exit code. Each worker leads its own process group, which the caller kills at its deadline. If the server
cannot start, callers fall back to a fresh process per call (``python -m egoagent.planning.forkserver --once KIND
ARGS``, the same worker code).
"""

from __future__ import annotations

import argparse
import atexit
import gc
import json
import os
import select
import signal
import subprocess
import sys
import threading
import time
from typing import Any

GRACE_S = 2.0  # how long the server may take to answer what it owes at once (a pid; a killed worker's code)
# Fast Downward's exit code when the translator proves the task unsolvable (driver/returncodes.py).
TRANSLATE_UNSOLVABLE = 10
_PROVEN_UNSOLVABLE: list[str] = []  # why the translator proved this worker's task unsolvable
_OPTIONS: dict[str, Any] = {}  # the translator's options for "DOMAIN PROBLEM --sas-file SAS", parsed once
_ENV: dict[str, str] = {}  # the environment for the search binary, this worker's own copy


def _translate(domain: str, problem: str, sas: str) -> int:
    """Fast Downward's translator on the files; exit code 10 if it proves the task unsolvable."""
    from fast_downward.translate import main as translator
    from fast_downward.translate import options, pddl_parser

    _watch_unsolvable(translator)
    _PROVEN_UNSOLVABLE.clear()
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


class _Child:
    """A child process of ours, reaped once: its exit code is kept for later asks."""

    pid: int
    _status: int | None = None

    def reap(self) -> int:
        if self._status is None:
            _, status = os.waitpid(self.pid, 0)
            self._status = os.waitstatus_to_exitcode(status)
        return self._status


class _Search(_Child):
    """The search binary, started before the translation so that its start-up (2 ms) overlaps it.

    It waits on a pipe for its task, which it reads from standard input. Spawned (vfork and exec), not exec'd in
    place: exec'ing from a forked worker first tears down its copy of the server's memory. The search's own
    timer counts CPU time, so the wait does not show in its "Total time".
    """

    def __init__(self, binary: str, args: list[str], log: str) -> None:
        task_r, self._task = os.pipe()
        out = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        try:
            self.pid = os.posix_spawn(
                binary,
                [binary, *args],
                _ENV or os.environ,
                file_actions=[
                    (os.POSIX_SPAWN_DUP2, task_r, 0),
                    (os.POSIX_SPAWN_DUP2, out, 1),
                    (os.POSIX_SPAWN_DUP2, out, 2),
                ],
            )
        except BaseException:
            os.close(self._task)
            raise
        finally:
            os.close(task_r)
            os.close(out)
        _SEARCHES.append(self)

    def run(self, sas: str) -> int:
        """Hand it the translator's output; its exit code."""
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
        return self.reap()

    def stop(self) -> None:
        """Kill it if it still runs, and reap it."""
        if self._status is None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.reap()


_SEARCHES: list[_Search] = []  # this worker's search processes, stopped before it exits


def _work(kind: str, args: list[str]) -> int:
    if kind == "fd":  # translate, then search (one worker for the whole planner call)
        domain, problem, sas, plan_file, search, binary, search_log = args
        proc = _Search(binary, ["--search", search, "--internal-plan-file", plan_file], search_log)
        code = _translate(domain, problem, sas)  # on an exception or a non-zero code the search is stopped
        return proc.run(sas) if code == 0 else code
    if kind == "translate":
        domain, problem, sas = args
        return _translate(domain, problem, sas)
    if kind == "pyperplan":
        from egoagent.planning.pyperplan_run import main as run

        return run(args)
    return 2


def _run_worker(kind: str, args: list[str]) -> int:
    """``_work`` with a crash or ``sys.exit`` turned into an exit code (the traceback goes to the output)."""
    try:
        return _work(kind, args)
    except SystemExit as e:
        return e.code if isinstance(e.code, int) else 1
    except BaseException:  # noqa: BLE001 - the worker reports a crash as its exit code
        import traceback

        traceback.print_exc()
        return 1


class _Worker(_Child):
    """A forked child that waits for one request, runs it and reports its exit code through a pipe."""

    def __init__(self) -> None:
        gc.freeze()  # the server's objects: a collection in the worker would copy every page that holds one
        request_r, self._request = os.pipe()
        self._done, done_w = os.pipe()
        self.pid = os.fork()
        if self.pid == 0:
            os.close(self._request)
            os.close(self._done)
            self._child(request_r, done_w)
        os.close(request_r)
        os.close(done_w)
        try:
            os.setpgid(self.pid, self.pid)  # also done by the child: whichever runs first
        except OSError:
            pass

    @staticmethod
    def _child(request_r: int, done_w: int) -> None:
        code = 1
        try:
            os.setpgid(0, 0)
            _prepare()
            req = _read_all(request_r)
            if not req:  # the server is closing
                os._exit(0)
            msg = json.loads(req)
            fd = os.open(msg["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            os.close(fd)
            sys.stderr = sys.stdout
            code = _run_worker(msg["kind"], msg["args"])
        finally:
            try:
                sys.stdout.flush()
                os.write(done_w, str(code).encode())
                os.close(done_w)  # reported now, not once the exit has freed this process's memory
                for proc in _SEARCHES:
                    proc.stop()
            finally:
                os._exit(code if 0 <= code < 256 else 1)

    def start(self, request: bytes) -> None:
        """Hand over the request (a spare that died meanwhile shows as its exit status in ``wait``)."""
        try:
            os.write(self._request, request)
        except BrokenPipeError:
            pass
        os.close(self._request)

    def wait(self) -> int:
        """The worker's exit code, as soon as it reports it (or dies without)."""
        report = _read_all(self._done)
        os.close(self._done)
        return int(report) if report else self.reap()

    def stop(self) -> None:
        """A spare that never got a request: let it go."""
        os.close(self._request)
        os.close(self._done)
        self.reap()


def _prepare() -> None:
    """What a spare does before its request: its own copies of what the request path touches.

    After the fork, the first write to a page shared with the server copies it; done here, that is off the
    caller's path. The worker's input and output are /dev/null until the request names its log (it does not keep
    the server's pipes to the caller open).
    """
    null = os.open(os.devnull, os.O_RDWR)
    os.dup2(null, 0)
    os.dup2(null, 1)
    os.close(null)
    sys.stdout = os.fdopen(1, "w", buffering=1, closefd=False)  # fd 1 becomes the log file
    _ENV.update(os.environ)
    _options()
    json.loads('{"kind": "fd", "args": ["domain"], "log": "log"}')


def _read_all(fd: int) -> bytes:
    data = b""
    while chunk := os.read(fd, 65536):
        data += chunk
    return data


def _become_subreaper() -> None:
    """Adopt the search processes of killed workers so that they are reaped here (Linux; else init does)."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(36, 1, 0, 0, 0)  # PR_SET_CHILD_SUBREAPER
    except (OSError, AttributeError):
        pass


def _reap_orphans() -> None:
    try:
        while os.waitpid(-1, os.WNOHANG)[0]:
            pass
    except ChildProcessError:
        pass


def serve() -> None:
    """The server loop (run as ``python -m egoagent.planning.forkserver``)."""
    import fast_downward.translate.main as translator
    import pyperplan.planner  # noqa: F401 - imported once, shared by every fork

    import egoagent.planning.pyperplan_run  # noqa: F401

    _watch_unsolvable(translator)
    _options()
    _become_subreaper()
    out = sys.stdout.fileno()
    spare = _Worker()
    try:
        for line in sys.stdin.buffer:
            worker = spare
            worker.start(line)
            os.write(out, (json.dumps({"pid": worker.pid}) + "\n").encode())
            code = worker.wait()
            os.write(out, (json.dumps({"code": code}) + "\n").encode())
            worker.reap()
            _reap_orphans()
            spare = _Worker()
    finally:
        spare.stop()


class ForkServer:
    """The client side: one server per process, used by one call at a time.

    A call that ends in the middle of the exchange (an exception, e.g. from a signal handler) kills the worker and
    the server, so that no answer is left for the next call; a forked child of ours starts its own server.
    """

    def __init__(self) -> None:
        self._forget()
        os.register_at_fork(after_in_child=self._forget)

    def _forget(self) -> None:
        self._proc: subprocess.Popen[bytes] | None = None
        self._lock = threading.Lock()
        self._buf = b""

    def _start(self) -> subprocess.Popen[bytes]:
        if self._proc is None or self._proc.poll() is not None:
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "egoagent.planning.forkserver"],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                start_new_session=True,
            )
            self._buf = b""
            atexit.register(self.close)
        return self._proc

    def _line(self, proc: subprocess.Popen[bytes], deadline: float) -> dict[str, Any] | None:
        assert proc.stdout is not None
        fd = proc.stdout.fileno()
        while b"\n" not in self._buf:
            left = deadline - time.perf_counter()
            if left <= 0:
                return None
            ready, _, _ = select.select([fd], [], [], left)
            if not ready:
                return None
            chunk = os.read(fd, 65536)
            if not chunk:
                raise RuntimeError("planner fork server exited")
            self._buf += chunk
        line, _, self._buf = self._buf.partition(b"\n")
        return json.loads(line)

    def _must(self, proc: subprocess.Popen[bytes], deadline: float) -> dict[str, Any]:
        """An answer the server owes right away (a worker's pid; its exit code once it is killed)."""
        msg = self._line(proc, max(deadline, time.perf_counter()) + GRACE_S)
        if msg is None:
            raise RuntimeError("planner fork server did not answer")
        return msg

    def run(self, kind: str, args: list[str], log: str, deadline: float) -> int | None:
        """Run a worker; its exit code, or None if it was killed at ``deadline``."""
        with self._lock:
            proc = self._start()
            assert proc.stdin is not None
            pid = None
            try:
                proc.stdin.write((json.dumps({"kind": kind, "args": args, "log": log}) + "\n").encode())
                proc.stdin.flush()
                pid = int(self._must(proc, deadline)["pid"])
                done = self._line(proc, deadline)
                if done is None:
                    _kill_group(pid)  # the worker and the search binary it started
                    self._must(proc, deadline)
                    return None
                return int(done["code"])
            except BaseException:
                _kill_group(pid)
                self._abandon()
                raise

    def _abandon(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            self._proc.kill()
            self._proc.wait()
        self._proc = None

    def close(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            assert self._proc.stdin is not None
            self._proc.stdin.close()
            try:
                self._proc.wait(timeout=2)
            except subprocess.TimeoutExpired:
                self._proc.kill()
        self._proc = None


def _kill_group(pid: int | None) -> None:
    if pid is not None:
        try:
            os.killpg(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


SERVER = ForkServer()


def main(argv: list[str]) -> int:
    """``--once KIND ARGS``: one worker in this process (the fallback without a server); else serve."""
    if argv[:1] == ["--once"] and len(argv) >= 2:
        return _run_worker(argv[1], argv[2:])
    serve()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
