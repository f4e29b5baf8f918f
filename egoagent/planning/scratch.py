"""One reusable scratch directory per process and thread for the planners' files (removed at exit).

A fresh temporary directory per call costs its creation and removal; rewriting files in place is worse on ext4,
which flushes a truncated file's new data when it is closed. So each call gets the same directory, emptied first.
"""

from __future__ import annotations

import atexit
import multiprocessing.util
import os
import shutil
import tempfile
import threading
from pathlib import Path

_local = threading.local()
_made: list[tuple[int, Path]] = []
_cleanup_for: list[int] = []  # the process that registered the clean-up (a forked child registers its own)


def scratch_dir() -> Path:
    """This thread's scratch directory, empty."""
    d: Path | None = getattr(_local, "dir", None)
    if d is None or getattr(_local, "pid", None) != os.getpid() or not d.is_dir():
        d = Path(tempfile.mkdtemp(prefix="egoplan-"))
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
