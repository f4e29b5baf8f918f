"""Processes and files of a run, read from Linux's /proc: which processes carry a run's tag, their peak memory,
open files, and the temporary files a run leaves behind; and whether its run directory lost or doubled episodes.

A run is tagged by an environment variable (``TAG_VAR``) given to the process that starts it: forked workers and
the processes they start (the planner server) inherit it, so every process of the run can be found, even one that
outlived its parent.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from egoagent.evaluation.episodes import EpisodeSpec, safe_name
from egoagent.evaluation.store import RunDir

TAG_VAR = "EGOAGENT_RUN_TAG"
PLANNER_SERVER = "egoagent.planning.server"


def _read(path: str) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:  # the process ended, or is not ours to read
        return b""


def tagged(tag: str, exclude: int | None = None) -> dict[int, str]:
    """Live processes whose environment holds ``TAG_VAR=tag``: pid -> command line."""
    needle = f"{TAG_VAR}={tag}".encode()
    out: dict[int, str] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit() or int(entry) == exclude:
            continue
        if needle in _read(f"/proc/{entry}/environ").split(b"\0"):
            stat = _read(f"/proc/{entry}/stat")
            if b") Z" in stat or b") X" in stat:  # a zombie is gone, only not yet reaped
                continue
            out[int(entry)] = _read(f"/proc/{entry}/cmdline").replace(b"\0", b" ").decode(errors="replace")
    return out


def status_kb(pid: int, key: str) -> int:
    """A ``/proc/<pid>/status`` figure in kB (``VmHWM`` is the peak resident set, ``VmRSS`` the current one)."""
    for line in _read(f"/proc/{pid}/status").decode(errors="replace").splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1])
    return 0


def open_files(pid: int | None = None) -> int:
    """How many file descriptors the process (default: this one) holds open."""
    return len(os.listdir(f"/proc/{pid or os.getpid()}/fd"))


def children(pid: int | None = None) -> list[int]:
    """The live child processes of ``pid`` (default: this one)."""
    me = pid or os.getpid()
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            stat = _read(f"/proc/{entry}/stat").decode(errors="replace")
            rest = stat.rpartition(")")[2].split()
            if len(rest) > 2 and rest[0] not in ("Z", "X") and int(rest[1]) == me:
                out.append(int(entry))
    return out


def wait_gone(tag: str, exclude: int | None = None, timeout: float = 10.0) -> dict[int, str]:
    """Wait until no process of the run is left (up to ``timeout``); those still there."""
    deadline = time.monotonic() + timeout
    left = tagged(tag, exclude)
    while left and time.monotonic() < deadline:
        time.sleep(0.1)
        left = tagged(tag, exclude)
    return left


def temp_files(*folders: Path) -> list[Path]:
    """Files under ``folders`` that are temporaries of an atomic write (``.name.*``, ``*.tmp``)."""
    out: list[Path] = []
    for folder in folders:
        if folder.exists():
            out += [
                p for p in folder.rglob("*") if p.is_file() and (p.name.startswith(".") or p.suffix == ".tmp")
            ]
    return sorted(out)


def private_tmp_left(folder: Path) -> list[Path]:
    """What a run left in its private ``TMPDIR``: every file, and every directory of ours (``ego*``) even empty;
    third-party caches created on import (torch's empty ``torchinductor_*``) are not counted."""
    if not folder.exists():
        return []
    return sorted(p for p in folder.rglob("*") if p.is_file() or p.name.startswith("ego"))


@dataclass
class Sampler:
    """Samples a run's processes in a thread: the planner servers' peak RSS, the most processes at once."""

    tag: str
    exclude: int | None = None
    interval: float = 0.5
    server_peak_kb: int = 0
    worker_peak_kb: int = 0
    servers: set[int] = field(default_factory=set)
    most_processes: int = 0
    _stop: threading.Event = field(default_factory=threading.Event)
    _thread: threading.Thread | None = None

    def start(self) -> Sampler:
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        self.sample()

    def sample(self) -> None:
        procs = tagged(self.tag, self.exclude)
        self.most_processes = max(self.most_processes, len(procs))
        for pid, cmd in procs.items():
            peak = status_kb(pid, "VmHWM")
            if PLANNER_SERVER in cmd:
                self.servers.add(pid)
                self.server_peak_kb = max(self.server_peak_kb, peak)
            else:
                self.worker_peak_kb = max(self.worker_peak_kb, peak)

    def _loop(self) -> None:
        while not self._stop.wait(self.interval):
            self.sample()


def check_run(path: Path, episodes: list[EpisodeSpec]) -> dict[str, Any]:
    """Episodes lost (no record or no trace), counted twice (two records of one id) and files of no episode."""
    run = RunDir(path)
    want = {safe_name(e.episode_id) for e in episodes}
    recs = [p.stem for p in (path / "records").glob("*.json")]
    traces = [p.stem for p in (path / "traces").glob("*.json")]
    ids = [r["episode_id"] for r in run.records()]
    return {
        "episodes": len(episodes),
        "records": len(recs),
        "traces": len(traces),
        "lost": len(want - set(recs)) + len(want - set(traces)),
        "duplicated": len(ids) - len(set(ids)),
        "strays": len(set(recs) - want) + len(set(traces) - want),
        "running_markers": len(list((path / "running").glob("*"))) if (path / "running").exists() else 0,
    }
