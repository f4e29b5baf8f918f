"""One reusable scratch directory per process and thread for the planners' files (removed at exit).

A fresh temporary directory per call costs its creation and removal; rewriting files in place is worse on ext4,
which flushes a truncated file's new data when it is closed. So each call gets the same directory, emptied first.
A process killed with SIGKILL cannot remove its directories: their names carry the process id, and the first
process to make one removes those of processes that no longer exist (``sweep_stale``).
"""

from __future__ import annotations

import atexit
import multiprocessing.util
import os
import shutil
import tempfile
import threading
from pathlib import Path

from egoagent.processes import pid_alive

_local = threading.local()
_made: list[tuple[int, Path]] = []
_cleanup_for: list[int] = []  # the process that registered the clean-up (a forked child registers its own)


PREFIX = "egoplan-"
_swept: set[tuple[int, str]] = set()  # (process, prefix) swept already


def sweep_stale(prefix: str) -> None:
    """Remove the temporary directories ``<prefix><pid>-*`` of processes that no longer exist (killed ones)."""
    root = Path(tempfile.gettempdir())
    with os.scandir(root) as entries:
        for e in entries:
            if not e.name.startswith(prefix) or not e.is_dir(follow_symlinks=False):
                continue
            pid = e.name[len(prefix) :].split("-", 1)[0]
            if pid.isdigit() and int(pid) != os.getpid() and not pid_alive(int(pid)):
                shutil.rmtree(e.path, ignore_errors=True)


def make_dir(prefix: str) -> Path:
    """A new temporary directory named for this process, after the dead processes' ones are swept (once)."""
    if (os.getpid(), prefix) not in _swept:
        _swept.add((os.getpid(), prefix))
        sweep_stale(prefix)
    return Path(tempfile.mkdtemp(prefix=f"{prefix}{os.getpid()}-"))


def scratch_dir() -> Path:
    """This thread's scratch directory, empty."""
    d: Path | None = getattr(_local, "dir", None)
    if d is None or getattr(_local, "pid", None) != os.getpid() or not d.is_dir():
        d = make_dir(PREFIX)
        _local.dir, _local.pid = d, os.getpid()
        _register_cleanup()
        _made.append((os.getpid(), d))
        return d
    with os.scandir(d) as entries:
        for e in entries:
            if e.is_dir(follow_symlinks=False):
                shutil.rmtree(e.path, ignore_errors=True)
            else:
                os.unlink(e.path)
    return d


def _register_cleanup() -> None:
    """Remove this process's directories at exit, also as a multiprocessing child (which skips atexit)."""
    if _cleanup_for[-1:] == [os.getpid()]:
        return
    _cleanup_for.append(os.getpid())
    atexit.register(_remove)
    multiprocessing.util.Finalize(None, _remove, exitpriority=0)


def _remove() -> None:
    for pid, d in [m for m in _made if m[0] == os.getpid()]:
        shutil.rmtree(d, ignore_errors=True)
        _made.remove((pid, d))
