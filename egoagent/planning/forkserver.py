"""A fork server for the Python planners: imports Fast Downward's translator and pyperplan once, forks per call.

Starting a Python process and importing the translator costs 0.06-0.15 s a call, more than a small problem's own
translation. The server is a single-threaded child of ours (so forking it is safe) that reads one JSON request per
line, forks a worker that runs the translator or pyperplan with its output in a log file, and answers the worker's
pid, then its exit code. The caller kills the worker by pid at its deadline. If the server cannot start, callers
fall back to a fresh process per call.
"""

from __future__ import annotations

import atexit
import json
import os
import select
import signal
import subprocess
import sys
import threading
import time
from typing import Any


def _work(kind: str, args: list[str]) -> int:
    if kind == "fd":  # translate, then become the search binary (one worker for the whole planner call)
        domain, problem, sas, plan_file, search, binary = args
        code = _work("translate", [domain, problem, "--sas-file", sas])
        if code != 0:
            return code
        sys.stdout.flush()
        fd = os.open(sas, os.O_RDONLY)
        os.dup2(fd, 0)
        os.execv(binary, [binary, "--search", search, "--internal-plan-file", plan_file])
    if kind == "translate":
        from fast_downward.translate import pddl_parser
        from fast_downward.translate.main import main
        from fast_downward.translate.options import set_options

        set_options(args)
        try:
            main()
        except pddl_parser.ParseError as e:
            print(e)
            return 31
        except MemoryError:
            return 20
        return 0
    if kind == "pyperplan":
        from egoagent.planning.pyperplan_run import main as run

        return run(args)
    return 2


def serve() -> None:
    """The server loop (run as ``python -m egoagent.planning.forkserver``)."""
    import fast_downward.translate.main  # noqa: F401 - imported once, shared by every fork
    import pyperplan.planner  # noqa: F401

    import egoagent.planning.pyperplan_run  # noqa: F401

    out = sys.stdout.fileno()
    for line in sys.stdin:
        req = json.loads(line)
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                fd = os.open(req["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
                os.dup2(fd, 1)
                os.dup2(fd, 2)
                sys.stdout = os.fdopen(1, "w", buffering=1)
                sys.stderr = sys.stdout
                code = _work(req["kind"], req["args"])
            except SystemExit as e:
                code = e.code if isinstance(e.code, int) else 1
            except BaseException:  # noqa: BLE001 - the worker reports a crash as its exit code
                import traceback

                traceback.print_exc()
                code = 1
            finally:
                sys.stdout.flush()
                os._exit(code)
        os.write(out, (json.dumps({"pid": pid}) + "\n").encode())
        _, status = os.waitpid(pid, 0)
        code = os.waitstatus_to_exitcode(status)
        os.write(out, (json.dumps({"code": code}) + "\n").encode())


class ForkServer:
    """The client side: one server per process, used by one call at a time."""

    def __init__(self) -> None:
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

    def _line(self, proc: subprocess.Popen[bytes], deadline: float | None) -> dict[str, Any] | None:
        assert proc.stdout is not None
        fd = proc.stdout.fileno()
        while b"\n" not in self._buf:
            left = None if deadline is None else deadline - time.perf_counter()
            if left is not None and left <= 0:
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

    def run(self, kind: str, args: list[str], log: str, deadline: float) -> int | None:
        """Run a worker; its exit code, or None if it was killed at ``deadline``."""
        with self._lock:
            proc = self._start()
            assert proc.stdin is not None
            proc.stdin.write((json.dumps({"kind": kind, "args": args, "log": log}) + "\n").encode())
            proc.stdin.flush()
            first = self._line(proc, None)
            assert first is not None
            pid = int(first["pid"])
            done = self._line(proc, deadline)
            if done is None:
                try:
                    os.kill(pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self._line(proc, None)
                return None
            return int(done["code"])

    def close(self) -> None:
        if self._proc is not None and self._proc.poll() is None:
            assert self._proc.stdin is not None
            self._proc.stdin.close()
            try:
                self._proc.wait(timeout=2)
            except subprocess.TimeoutExpired:
                self._proc.kill()
        self._proc = None


SERVER = ForkServer()

if __name__ == "__main__":
    serve()
