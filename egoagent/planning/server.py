"""The planner process's loop: one JSON request per line on stdin, one answer line with the exit code on stdout.

Starting a Python process and importing the translator costs 0.06-0.15 s a call, more than a small problem's own
translation; forking a warm process per call still costs about 1,200 copy-on-write page faults and 13 ms of CPU.
So one child process of ours (started by ``client.py``) runs every planner call of its caller in turn. For each
request (``protocol.py``) it runs the translator (``translate.py``) then hands its output to a search process
(``searches.py``), or pyperplan, or UP's own path (``up_path.py``), with their output redirected to the request's
log file, and answers with the exit code; the search for the next call is started once the answer is out.

Calls share no state through the translator (``tests/planning/test_server.py`` checks that a problem's output does
not depend on what ran before). The process retires itself after a call that leaves it holding more than
``RECYCLE_RSS_MB``. ``python -m egoagent.planning.server --once KIND FIELD...`` runs one call in a fresh process
(the fallback when the server is off or fails): the same code. ``--plan-dir DIR`` names the server's directory for
the plans of its searches, which its caller removes if it has to kill it.

A planner process ends with its caller: its caller's ``SIGKILL`` (a worker killed with its driver) closes no
search, so a thread watches the parent and, once it is gone, removes the plan directory and kills the process with
its searches (``die_with_parent``). Without it a search went on for as long as it ran, past the caller's timeout.
"""

from __future__ import annotations

import gc
import json
import os
import select
import shutil
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Iterator
from typing import Any

from egoagent.planning import fd_codes, searches
from egoagent.planning.protocol import Call, FdCall, PyperplanCall, TranslateCall, UpCall, decode, from_args
from egoagent.planning.translate import parsed_options, translate, watch_unsolvable

# A server holding more memory than this (MB) after a call retires; the next call starts a new one.
RECYCLE_RSS_MB = float(os.environ.get("EGOAGENT_PLANNER_SERVER_MAX_MB", "1024"))
UNKNOWN_KIND = 2  # the exit code of a request this server cannot run


def _work(call: Call, texts: dict[str, str] | None = None) -> int:
    if isinstance(call, FdCall):  # translate, then search
        proc = searches.take(
            call.binary, call.search, call.plan_file
        )  # starting while the translator runs, if none is ahead
        try:
            code = translate(call.domain, call.problem, call.sas, texts)
        except BaseException:
            proc.stop()
            raise
        if code != fd_codes.SUCCESS:  # no search needed
            searches.keep_for_next(proc)
            return code
        searches.RUNNING.append(proc)
        return proc.run(call.sas, call.search_log, call.plan_file)
    if isinstance(call, TranslateCall):
        return translate(call.domain, call.problem, call.sas, texts)
    if isinstance(call, PyperplanCall):
        from egoagent.planning.pyperplan_run import main as run

        return run([call.domain, call.problem, call.search, call.heuristic])
    if isinstance(call, UpCall):  # UP's own path for any other engine (imports unified_planning on first use)
        from egoagent.planning import up_path

        return up_path.run(call, texts)
    return UNKNOWN_KIND


def _run_worker(call: Call, texts: dict[str, str] | None = None) -> int:
    """``_work`` with a crash or ``sys.exit`` turned into an exit code (the traceback goes to the output)."""
    try:
        return _work(call, texts)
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


def _call(msg: dict[str, Any], stderr: int) -> tuple[Call | None, int]:
    """One request, with the process's output (fds 1 and 2) in its log file for its duration."""
    fd = os.open(msg["log"], os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    os.dup2(fd, 1)
    os.dup2(fd, 2)
    os.close(fd)
    try:
        try:
            call = decode(msg["kind"], msg["fields"])
            texts = _texts(msg.get("texts"))
        except (ValueError, KeyError, TypeError) as e:
            print(f"bad request: {e}")
            return None, UNKNOWN_KIND
        return call, _run_worker(call, texts)
    finally:
        sys.stdout.flush()
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)
        os.dup2(stderr, 2)


PARENT_POLL_S = 0.2  # how often a planner process checks that its caller is alive


def _end_orphan() -> None:
    """The caller is gone: the plans' directory removed, then this process and its searches killed."""
    for d in searches.PLAN_DIR:
        shutil.rmtree(d, ignore_errors=True)
    if os.getpgid(0) == os.getpid():  # started in a session of its own (client.py): its group is its searches
        os.killpg(os.getpid(), signal.SIGKILL)
    for proc in searches.AHEAD + searches.RUNNING:
        try:
            os.kill(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    os._exit(1)


def die_with_parent(poll_s: float = PARENT_POLL_S) -> threading.Thread:
    """Watch the parent process from a daemon thread and end this one once it has gone (it is reparented)."""
    parent = os.getppid()

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(poll_s)
        _end_orphan()

    thread = threading.Thread(target=watch, name="die-with-parent", daemon=True)
    thread.start()
    return thread


def _lines(fd: int, exiting: list[searches.Search]) -> Iterator[bytes]:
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


def serve(plan_dir: str | None = None) -> None:
    """The server loop (``python -m egoagent.planning.server``): requests on stdin, answers on stdout.

    ``plan_dir``: where the searches started ahead write their plans (made by the caller, which removes it if the
    server is killed); a temporary directory of its own if None. It is removed when the server ends.
    """
    die_with_parent()
    import fast_downward.translate.main as translator
    import pyperplan.planner  # noqa: F401 - imported once, used by every call

    import egoagent.planning.pyperplan_run  # noqa: F401

    watch_unsolvable(translator)
    parsed_options()
    if plan_dir is None:
        plan_dir = tempfile.mkdtemp(prefix=f"egoplanner-{os.getpid()}-")
    searches.PLAN_DIR.append(plan_dir)
    answers, stderr = os.dup(1), os.dup(2)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.close(null)
    sys.stdout = sys.stderr = os.fdopen(1, "w", buffering=1, closefd=False)  # fd 1: the current call's log
    gc.freeze()  # what is loaded now is never garbage: collections skip it
    exiting: list[searches.Search] = []  # searches that have answered, until they exit
    try:
        for line in _lines(0, exiting):
            msg = json.loads(line)
            call, code = _call(msg, stderr)
            retire = _rss_mb() > RECYCLE_RSS_MB
            os.write(answers, (json.dumps({"code": code, "retire": retire}) + "\n").encode())
            exiting += searches.finish_running()
            if retire:
                break
            searches.start_ahead(call)
    finally:
        for proc in exiting + searches.finish_running():
            proc.finish()
        searches.stop_ahead()
        shutil.rmtree(searches.PLAN_DIR[0], ignore_errors=True)


def main(argv: list[str]) -> int:
    """``--once KIND FIELD...``: one call in this process (the fallback without a server); else serve."""
    if argv[:1] == ["--once"] and len(argv) >= 2:
        try:
            call = from_args(argv[1], argv[2:])
        except ValueError as e:
            print(f"error: {e}", file=sys.stderr)
            return UNKNOWN_KIND
        die_with_parent()
        try:
            return _run_worker(call)
        finally:
            for proc in searches.finish_running():
                proc.finish()  # the rest of its log, and its exit
            searches.stop_ahead()
    if argv[:1] == ["--plan-dir"] and len(argv) == 2:
        serve(argv[1])
        return 0
    if argv:
        print(
            "usage: python -m egoagent.planning.server [--plan-dir DIR | --once KIND FIELD...]",
            file=sys.stderr,
        )
        return 2
    serve()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
