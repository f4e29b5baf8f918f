"""A fork server for the Python planners: imports Fast Downward's translator and pyperplan once, forks per call.

Starting a Python process and importing the translator costs 0.06-0.15 s a call, more than a small problem's own
translation. The server is a single-threaded child of ours (so forking it is safe) that keeps one worker forked
ahead of time, a *spare*, and hands the caller its pipes over a Unix socket. The caller writes its request straight
to the spare and reads the exit code straight from it, so no call waits on the server. When a spare takes a
request it tells the server, which forks the next one while this one works.

A worker runs the translator, then hands its output to Fast Downward's search binary, or runs pyperplan, with
their output in log files. The spare starts the search binary before any request (with the search options of
the last request; a different one is started if they differ), and the worker reports the search's exit code as
soon as the search prints its final message, not once the search process has exited. Each worker leads its own
process group, which the caller kills at its deadline. If the server cannot start, callers fall back to a fresh
process per call (``python -m egoagent.planning.forkserver --once KIND ARGS``, the same worker code).
"""

from __future__ import annotations

import argparse
import atexit
import gc
import json
import os
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from typing import Any

GRACE_S = 2.0  # how long a caller waits for the server's next spare
# Fast Downward's exit code when the translator proves the task unsolvable (driver/returncodes.py).
TRANSLATE_UNSOLVABLE = 10
# The search binary's last line before it exits with the code (its utils/system.cc). Other outcomes (errors,
# limits) are taken from its exit status.
_FINAL_CODE = {
    b"Solution found.": 0,
    b"Task is provably unsolvable.": 11,
    b"Search stopped without finding a solution.": 12,
}
_PROVEN_UNSOLVABLE: list[str] = []  # why the translator proved this worker's task unsolvable
_OPTIONS: dict[str, Any] = {}  # the translator's options for "DOMAIN PROBLEM --sas-file SAS", parsed once
_ENV: dict[str, str] = {}  # the environment for the search binary, this worker's own copy
_PLANS: list[str] = []  # the server's directory for plan files of searches started ahead of a request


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
    """The search binary, started before its task exists so that its start-up (2 ms) is off the call's path.

    It reads its task from a pipe and writes its output to another, which the worker copies to the log and
    watches for the final message. Spawned (vfork and exec), not exec'd in place: exec'ing from a forked worker
    first tears down its copy of the server's memory. The search's own timer counts CPU time, so the wait does
    not show in its "Total time".
    """

    def __init__(self, binary: str, search: str, plan_file: str) -> None:
        self.binary, self.search, self.plan_file = binary, search, plan_file
        task_r, self._task = os.pipe()
        self._out, out_w = os.pipe()
        try:
            self.pid = os.posix_spawn(
                binary,
                [binary, "--search", search, "--internal-plan-file", plan_file],
                _ENV or os.environ,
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
        self._log: Any = None
        _SEARCHES.append(self)

    def run(self, sas: str, log: str, plan_file: str) -> int:
        """Hand it the translator's output; its exit code, once its final message is out (or it has exited).

        Its plan, if it wrote one, is moved to ``plan_file``; its output so far is in ``log`` (``finish`` adds
        the rest).
        """
        self._send(sas)
        self._log = open(log, "wb")  # noqa: SIM115 - closed by finish(), after the code is reported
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
            self._close_task()

    def _close_task(self) -> None:
        if self._task >= 0:
            os.close(self._task)
            self._task = -1

    def finish(self) -> None:
        """After the report: the rest of its output into the log, and its exit (killed if it has not run)."""
        self._close_task()
        if self._log is None:
            self.stop()
        else:
            while chunk := os.read(self._out, 65536):
                self._log.write(chunk)
            self._log.close()
            self.reap()
        os.close(self._out)

    def stop(self) -> None:
        """Kill it if it still runs, and reap it."""
        if self._status is None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.reap()


def _move(src: str, dst: str) -> None:
    try:
        os.replace(src, dst)
    except OSError:  # another file system
        shutil.move(src, dst)


_SEARCHES: list[_Search] = []  # this worker's search processes, finished before it exits


def _search_for(binary: str, search: str) -> _Search:
    """The search started ahead of the request if its options match, else a new one (the other is stopped)."""
    for proc in _SEARCHES:
        if proc._log is None and proc._status is None and (proc.binary, proc.search) == (binary, search):
            return proc
        proc.stop()
    plans = _PLANS[0] if _PLANS else tempfile.gettempdir()
    return _Search(binary, search, os.path.join(plans, f"plan-{os.getpid()}-{len(_SEARCHES)}"))


def _work(kind: str, args: list[str]) -> int:
    if kind == "fd":  # translate, then search (one worker for the whole planner call)
        domain, problem, sas, plan_file, search, binary, search_log = args
        proc = _search_for(binary, search)
        code = _translate(domain, problem, sas)  # on an exception or a non-zero code the search is stopped
        return proc.run(sas, search_log, plan_file) if code == 0 else code
    for proc in _SEARCHES:
        proc.stop()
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


def _hint(msg: dict[str, Any]) -> dict[str, Any]:
    """What the next spare should start ahead of its request: the search binary of this one's, if any."""
    if msg.get("kind") == "fd" and len(msg.get("args", [])) == 7:
        return {"binary": msg["args"][5], "search": msg["args"][4]}
    return {}


class _Worker(_Child):
    """A spare: a forked child that waits for one request, tells the server it has it, runs it, reports its code.

    The request comes on ``request`` and the code goes out on ``done``; both are handed to the caller. The
    server keeps ``claimed``: the spare writes on it when its request has come (what the next spare should start
    ahead of its own), and it reads EOF once the spare has exited.
    """

    def __init__(self, hint: dict[str, Any], keep_out: list[int]) -> None:
        gc.freeze()  # the server's objects: a collection in the worker would copy every page that holds one
        request_r, self.request = os.pipe()
        self.done, done_w = os.pipe()
        self.claimed, claimed_w = os.pipe()
        self.pid = os.fork()
        if self.pid == 0:
            for fd in (self.request, self.done, self.claimed, *keep_out):
                os.close(fd)
            self._child(request_r, done_w, claimed_w, hint)
        os.close(request_r)
        os.close(done_w)
        os.close(claimed_w)
        try:
            os.setpgid(self.pid, self.pid)  # also done by the child: whichever runs first
        except OSError:
            pass

    @staticmethod
    def _child(request_r: int, done_w: int, claimed_w: int, hint: dict[str, Any]) -> None:
        code = 1
        try:
            os.setpgid(0, 0)
            _prepare(hint)
            req = _read_line(request_r)
            os.close(request_r)
            msg = json.loads(req) if req else {}
            if req:  # the server forks the next spare now; it sees this pipe close when this process exits
                os.write(claimed_w, json.dumps(_hint(msg)).encode())
            if not req:  # the caller or the server let this spare go
                code = 0
                return
            fd = os.open(msg["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            os.close(fd)
            sys.stderr = sys.stdout
            code = _run_worker(msg["kind"], msg["args"])
        finally:
            try:
                sys.stdout.flush()
                try:
                    os.write(done_w, str(code).encode())
                    os.close(done_w)  # reported now, not once the search and this process have exited
                except OSError:
                    pass  # the caller has gone
                for proc in _SEARCHES:
                    proc.finish()
            finally:
                os._exit(code if 0 <= code < 256 else 1)

    def handed(self) -> None:
        """The caller has the spare's pipes: the server's copies go (so the spare sees the caller's EOF)."""
        os.close(self.request)
        os.close(self.done)
        self.request = self.done = -1

    def stop(self) -> None:
        """Let a spare go that the server still holds (it exits at the closed request pipe), and reap it."""
        for fd in (self.request, self.done, self.claimed):
            if fd >= 0:
                os.close(fd)
        try:
            self.reap()
        except ChildProcessError:
            pass  # reaped with the orphans


def _prepare(hint: dict[str, Any]) -> None:
    """What a spare does before its request: its own copies of what the request path touches.

    After the fork, the first write to a page shared with the server copies it; done here, that is off the
    caller's path. So is the search binary's start-up, if the hint names one. The worker's input and output are
    /dev/null until the request names its log.
    """
    null = os.open(os.devnull, os.O_RDWR)
    os.dup2(null, 0)
    os.dup2(null, 1)
    os.close(null)
    sys.stdout = os.fdopen(1, "w", buffering=1, closefd=False)  # fd 1 becomes the log file
    _ENV.update(os.environ)
    _options()
    json.loads('{"kind": "fd", "args": ["domain"], "log": "log"}')
    if hint.get("binary") and os.path.exists(hint["binary"]):
        _search_for(hint["binary"], hint["search"])


def _read_line(fd: int) -> bytes:
    """One request line (empty at EOF before any)."""
    data = b""
    while not data.endswith(b"\n"):
        chunk = os.read(fd, 65536)
        if not chunk:
            break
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


def serve(sock: socket.socket) -> None:
    """The server loop (run as ``python -m egoagent.planning.forkserver --socket FD``); ends when the caller goes."""
    import fast_downward.translate.main as translator
    import pyperplan.planner  # noqa: F401 - imported once, shared by every fork

    import egoagent.planning.pyperplan_run  # noqa: F401

    _watch_unsolvable(translator)
    _options()
    _become_subreaper()
    _PLANS.append(tempfile.mkdtemp(prefix=f"egofork-{os.getpid()}-"))
    hint: dict[str, Any] = {}
    running: list[int] = []  # the claimed pipes of workers at work: each reads EOF once its worker has exited
    spare: _Worker | None = None
    try:
        while True:
            spare = _Worker(hint, [sock.fileno(), *running])
            try:
                socket.send_fds(sock, [json.dumps({"pid": spare.pid}).encode()], [spare.request, spare.done])
            except OSError:  # the caller has gone
                break
            spare.handed()
            while spare is not None:
                ready, _, _ = select.select([spare.claimed, sock.fileno(), *running], [], [], 0.5)
                if sock.fileno() in ready and not _recv(sock):  # the caller has gone (it sends nothing else)
                    return
                for fd in [fd for fd in running if fd in ready]:  # a worker has exited
                    os.close(fd)
                    running.remove(fd)
                if spare.claimed in ready:  # its request has come (or it has gone): fork the next spare
                    claim = os.read(spare.claimed, 65536)
                    if claim:
                        hint = json.loads(claim)
                        running.append(spare.claimed)
                    else:
                        os.close(spare.claimed)
                    spare = None
                _reap_orphans()  # exited workers, and the searches of killed ones
    finally:
        if spare is not None:
            spare.stop()
        for fd in running:
            os.close(fd)
        _reap_orphans()
        shutil.rmtree(_PLANS[0], ignore_errors=True)


def _recv(sock: socket.socket) -> bytes:
    try:
        return sock.recv(1)
    except OSError:  # reset: it went with a spare unreceived
        return b""


class ForkServer:
    """The client side: one server per process, used by one call at a time.

    Each call takes the server's current spare (its pid and pipes). A call that ends early (its deadline, an
    exception) kills the spare's process group; since each spare has its own pipes, nothing of it can reach a
    later call. A forked child of ours starts its own server.
    """

    def __init__(self) -> None:
        self._forget()
        os.register_at_fork(after_in_child=self._after_fork)

    def _forget(self) -> None:
        self._proc: subprocess.Popen[bytes] | None = None
        self._sock: socket.socket | None = None
        self._lock = threading.Lock()

    def _after_fork(self) -> None:
        if self._sock is not None:
            self._sock.close()  # the child's copy; the parent's connection stays
        self._forget()

    def _start(self) -> socket.socket:
        if self._proc is None or self._proc.poll() is not None or self._sock is None:
            self.close()
            ours, theirs = socket.socketpair(socket.AF_UNIX, socket.SOCK_SEQPACKET)
            try:
                self._proc = subprocess.Popen(
                    [sys.executable, "-m", "egoagent.planning.forkserver", "--socket", str(theirs.fileno())],
                    stdin=subprocess.DEVNULL,
                    pass_fds=[theirs.fileno()],
                    start_new_session=True,
                )
            finally:
                theirs.close()
            self._sock = ours
            atexit.register(self.close)
        return self._sock

    def _spare(self, sock: socket.socket) -> tuple[int, int, int]:
        """The server's spare: ``(pid, request pipe, done pipe)``."""
        ready, _, _ = select.select([sock], [], [], GRACE_S)
        if not ready:
            raise RuntimeError("planner fork server did not answer")
        msg, fds, _, _ = socket.recv_fds(sock, 1024, 2, socket.MSG_CMSG_CLOEXEC)
        if not msg or len(fds) != 2:
            for fd in fds:
                os.close(fd)
            raise RuntimeError("planner fork server exited")
        return int(json.loads(msg)["pid"]), fds[0], fds[1]

    def run(self, kind: str, args: list[str], log: str, deadline: float) -> int | None:
        """Run a worker; its exit code, or None if it was killed at ``deadline``."""
        with self._lock:
            sock = self._start()
            request = json.dumps({"kind": kind, "args": args, "log": log}).encode() + b"\n"
            for _ in range(2):  # a spare that died unclaimed: the server has sent the next one
                pid, req, done = self._spare(sock)
                try:
                    try:
                        os.write(req, request)
                    except BrokenPipeError:
                        continue
                    finally:
                        os.close(req)
                    return self._wait(pid, done, deadline)
                except BaseException:
                    _kill_group(pid)
                    raise
                finally:
                    os.close(done)
            raise RuntimeError("planner fork server's spares die unclaimed")

    @staticmethod
    def _wait(pid: int, done: int, deadline: float) -> int | None:
        """The worker's exit code as it reports it; None if the deadline came first (its group is killed)."""
        report = b""
        while True:
            left = deadline - time.perf_counter()
            ready = select.select([done], [], [], left)[0] if left > 0 else []
            if not ready:
                _kill_group(pid)
                return None
            chunk = os.read(done, 64)
            if not chunk:
                break
            report += chunk
        # A worker that died without a report (killed from outside): a crash, as a fresh process's would be.
        return int(report) if report else -signal.SIGKILL

    def close(self) -> None:
        if self._sock is not None:
            self._sock.close()
            self._sock = None
        if self._proc is not None and self._proc.poll() is None:
            try:
                self._proc.wait(timeout=2)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
        self._proc = None


def _kill_group(pid: int | None) -> None:
    if pid is not None:
        try:
            os.killpg(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass


SERVER = ForkServer()


def main(argv: list[str]) -> int:
    """``--once KIND ARGS``: one worker in this process (the fallback without a server); ``--socket FD``: serve."""
    if argv[:1] == ["--once"] and len(argv) >= 2:
        return _run_worker(argv[1], argv[2:])
    if argv[:1] == ["--socket"] and len(argv) == 2:
        serve(socket.socket(fileno=int(argv[1])))
        return 0
    print(
        "usage: python -m egoagent.planning.forkserver (--socket FD | --once KIND ARGS...)", file=sys.stderr
    )
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
