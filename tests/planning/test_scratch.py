"""The planners' scratch directories: a killed process's are swept by the next process that makes one."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MAKE_AND_HANG = (
    "import sys, time\n"
    "from egoagent.planning.scratch import scratch_dir\n"
    "print(scratch_dir(), flush=True)\n"
    "time.sleep(60)\n"
)


def test_a_sigkilled_processs_scratch_directory_is_swept_by_the_next_one(tmp_path: Path) -> None:
    env = {**os.environ, "TMPDIR": str(tmp_path), "PYTHONPATH": str(ROOT)}
    p = subprocess.Popen([sys.executable, "-c", MAKE_AND_HANG], stdout=subprocess.PIPE, text=True, env=env)
    assert p.stdout is not None
    left = Path(p.stdout.readline().strip())
    os.kill(p.pid, signal.SIGKILL)
    p.wait()
    assert left.is_dir() and left.name.startswith(f"egoplan-{p.pid}-")  # a killed process cannot clean up
    alive = tmp_path / f"egoplan-{os.getpid()}-mine"  # a live process's directory is kept
    alive.mkdir()
    code = "from egoagent.planning.scratch import scratch_dir; print(scratch_dir())"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    assert not left.exists() and alive.is_dir()
    assert Path(out.stdout.strip()).parent == tmp_path
    assert tempfile.gettempdir() != str(tmp_path)  # this process's own temporary directory was not touched
