"""Fast Downward's search binary as child processes of the planner process: started ahead, fed, drained, reaped.

A search is started before its task exists, so that its start-up (2 ms) is off the call's path: after an ``fd``
call the server starts one with the same options for the next call (a call with other options stops it and starts
its own). It reads its task from a pipe and writes its output to another, which is copied to the call's log and
watched for the search's final line: the call is answered then, and the search is drained and reaped while the
server waits for the next request.
"""

from __future__ import annotations

import os
import shutil
import signal
import tempfile
import time
from typing import Any

from egoagent.planning import fd_codes
from egoagent.planning.protocol import FdCall

AHEAD: list[Search] = []  # the search started for the next call (at most one)
RUNNING: list[Search] = []  # this call's search; after the answer, it is drained while the server waits
PLAN_DIR: list[str] = []  # set in the server: its directory for the plans of searches started ahead


class Search:
    """One search process. Its own timer counts CPU time, so the wait for its task does not show in "Total time"."""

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
            code = next((fd_codes.FINAL_LINES[x] for x in lines if x in fd_codes.FINAL_LINES), None)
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

    def exited(self) -> bool:
        """Whether it has exited (killed while it waited for its task, say); reaped if so."""
        if self._status is None:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid == 0:
                return False
            self._status = os.waitstatus_to_exitcode(status)
        return True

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


def new_search(binary: str, search: str, near: str | None = None) -> Search:
    """A search process whose plan goes to a file of its own: in the server's directory, else beside ``near``."""
    plans = PLAN_DIR[0] if PLAN_DIR else os.path.dirname(near) if near else tempfile.gettempdir()
    return Search(binary, search, os.path.join(plans, f"plan-{os.getpid()}-{time.monotonic_ns()}"))


def start_ahead(call: object) -> None:
    """After an ``fd`` call, start a search with its options for the next one (off the next call's path)."""
    if not AHEAD and isinstance(call, FdCall):
        AHEAD.append(new_search(binary=call.binary, search=call.search))


def take(binary: str, search: str, plan_file: str) -> Search:
    """The search started ahead if its options match and it is alive (else it is stopped), or a new one."""
    if AHEAD and (AHEAD[0].binary, AHEAD[0].search) == (binary, search) and not AHEAD[0].exited():
        return AHEAD.pop()
    stop_ahead()
    return new_search(binary, search, near=plan_file)


def keep_for_next(proc: Search) -> None:
    """A search its call did not need: in the server it waits for the next call, else it is stopped."""
    if PLAN_DIR and not AHEAD:
        AHEAD.append(proc)
    else:
        proc.stop()


def stop_ahead() -> None:
    for proc in AHEAD:
        proc.stop()
    AHEAD.clear()


def finish_running() -> list[Search]:
    """This call's searches, handed over to be drained (they leave ``RUNNING``)."""
    done = list(RUNNING)
    RUNNING.clear()
    return done
