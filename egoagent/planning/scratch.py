"""One reusable scratch directory per process and thread for the planners' files (removed at exit).

A fresh temporary directory per call costs its creation and removal; rewriting files in place is worse on ext4,
which flushes a truncated file's new data when it is closed. So each call gets the same directory, emptied first.
"""

from __future__ import annotations

import atexit
import os
import shutil
import tempfile
import threading
from pathlib import Path

_local = threading.local()
_made: list[tuple[int, Path]] = []


def scratch_dir() -> Path:
    """This thread's scratch directory, empty."""
    d: Path | None = getattr(_local, "dir", None)
    if d is None or getattr(_local, "pid", None) != os.getpid() or not d.is_dir():
        d = Path(tempfile.mkdtemp(prefix="egoplan-"))
        _local.dir, _local.pid = d, os.getpid()
        if not _made:
            atexit.register(_remove)
        _made.append((os.getpid(), d))
        return d
    with os.scandir(d) as entries:
        for e in entries:
            if e.is_dir(follow_symlinks=False):
                shutil.rmtree(e.path, ignore_errors=True)
            else:
                os.unlink(e.path)
    return d


def _remove() -> None:
    for pid, d in _made:
        if pid == os.getpid():
            shutil.rmtree(d, ignore_errors=True)
