"""The caller's side of the planner process: send a call, wait for its answer until the deadline, or kill it.

``run_call`` is what the engines use: it runs one call (``protocol.py``) in the resident server (``server.py``),
started on first use, or, if the server is off (``EGOAGENT_NO_PLANNER_SERVER=1``) or fails (it died, it answered
nonsense), in a fresh process of the same code. Either way a call cut off at its deadline is killed with its
search and comes back as code ``None``; nothing of it reaches the next call.
"""

from __future__ import annotations

import atexit
import json
import os
import select
import shutil
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from egoagent.planning.protocol import Call, fields, to_args
from egoagent.planning.scratch import make_dir

GRACE_S = 2.0  # how long a server that is let go may take to end


def planner_env() -> dict[str, str]:
    """The planner processes' environment: ours, with a fixed hash seed. The planners (Fast Downward's translator,
    pyperplan) keep facts in sets and dicts, whose order, and so which of several equally short plans comes out,
    follows the process's hash seed; fixed, every call answers the same from one run (or machine) to the next."""
    return {**os.environ, "PYTHONHASHSEED": "0"}


def server_on() -> bool:
    return os.environ.get("EGOAGENT_NO_PLANNER_SERVER") != "1"


class PlannerServer:
    """One server process per process of ours, used by one call at a time.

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
        self._plan_dir: str | None = None
        self._lock = threading.Lock()
        self._buf = b""
        self._kept: dict[str, str] = {}  # the texts the server holds from our last request

    def _after_fork(self) -> None:
        if self._proc is not None:  # the child's copies of the pipes; the parent's server is untouched
            for f in (self._proc.stdin, self._proc.stdout):
                if f is not None:
                    f.close()
        self._forget()

    @property
    def pid(self) -> int | None:
        """The running server's process id (None before the first call, or after it was let go)."""
        return self._proc.pid if self._proc is not None and self._proc.poll() is None else None

    def _start(self) -> subprocess.Popen[bytes]:
        if self._proc is None or self._proc.poll() is not None:
            self._remove_plan_dir()
            self._plan_dir = str(make_dir("egoplanner-"))  # its searches' plans; removed with it
            self._proc = subprocess.Popen(
                [sys.executable, "-m", "egoagent.planning.server", "--plan-dir", self._plan_dir],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                start_new_session=True,
                env=planner_env(),
            )
            self._buf = b""
            self._kept = {}
        return self._proc

    def _remove_plan_dir(self) -> None:
        """The directory of a server that has ended (a killed one cannot remove it itself)."""
        if self._plan_dir is not None:
            shutil.rmtree(self._plan_dir, ignore_errors=True)
            self._plan_dir = None

    def run(
        self,
        call: Call,
        log: str,
        deadline: float,
        texts: dict[str, str] | None = None,
        while_waiting: Callable[[], None] | None = None,
    ) -> int | None:
        """Run a call in the server; its exit code, or None if it was killed at ``deadline``.

        ``texts``: file contents by name, which the planner reads instead of those files (a text the server has
        from the last request, such as an unchanged domain, is not sent again). ``while_waiting``: the caller's
        own work, done once the request is out, while the server works (it must not raise).
        """
        request: dict[str, Any] = {"kind": call.kind, "fields": fields(call), "log": log}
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
        answer = json.loads(line)
        if not isinstance(answer, dict) or not isinstance(answer.get("code"), int):
            raise ValueError(f"planner server answered {line[:200]!r}")
        return answer

    def _kill(self) -> None:
        """Kill the server and its search (its process group)."""
        if self._proc is not None:
            try:
                os.killpg(self._proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                self._proc.kill()
            self._proc.wait()
        self._proc = None
        self._remove_plan_dir()

    def close(self) -> None:
        """Let the server go (it ends at the end of its input), killed if it does not within ``GRACE_S``."""
        if self._proc is not None and self._proc.poll() is None:
            assert self._proc.stdin is not None
            try:
                self._proc.stdin.close()
            except OSError:  # it died with our last request unread
                pass
            try:
                self._proc.wait(timeout=GRACE_S)
            except subprocess.TimeoutExpired:
                self._kill()
        self._proc = None
        self._remove_plan_dir()


SERVER = PlannerServer()


def run_call(
    call: Call,
    work: Path,
    deadline: float,
    texts: dict[str, str] | None = None,
    while_waiting: Callable[[], None] | None = None,
) -> tuple[int | None, str]:
    """Run ``call`` in the planner server (a fresh process if it is off or fails): its exit code and output.

    ``texts``: file contents by name that the call reads; a fresh process gets them written to those files.
    ``while_waiting``: the caller's work to do once the server has the request. The code is None for a call
    killed at ``deadline`` (perf_counter time).
    """
    if server_on():
        log = work / f"{call.kind}.log"
        try:
            code = SERVER.run(call, str(log), deadline, texts, while_waiting)
            return code, log.read_text(errors="replace") if log.exists() else ""
        except (OSError, RuntimeError, ValueError):
            SERVER._kill()  # it died or answered nonsense: this call goes to a fresh process, the next to a new server
    for name, text in (texts or {}).items():
        if not Path(name).exists():  # written already if they are to be kept
            Path(name).write_text(text)
    return fresh_process(call, deadline)


def fresh_process(call: Call, deadline: float) -> tuple[int | None, str]:
    """The planner server's code for one call in a fresh Python process (``server --once``)."""
    return run_until(
        [sys.executable, "-m", "egoagent.planning.server", "--once", call.kind, *to_args(call)],
        deadline,
        env=planner_env(),
    )


def run_until(cmd: list[str], deadline: float, **kw: Any) -> tuple[int | None, str]:
    """Run ``cmd`` until ``deadline`` (perf_counter time); ``(None, output)`` if it had to be killed."""
    left = deadline - time.perf_counter()
    if left <= 0:
        return None, ""
    proc = subprocess.Popen(
        cmd,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        errors="replace",
        start_new_session=True,
        **kw,
    )
    try:
        out, _ = proc.communicate(timeout=left)
        return proc.returncode, out
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        return None, out or ""
