"""A few generated inputs of each surface through the real `egoagent` command, in a fresh process each.

The in-process surfaces call ``main(argv)``; these check the same requirements where the installed entry point,
the interpreter's start-up and its exit (the planner server's clean-up, the temporary files) are real.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from .harness import fuzz
from .test_fuzz_config import config_files
from .test_fuzz_plan import pddl_pair
from .test_fuzz_task import tasks
from .test_fuzz_trace import trace_files

# `make fuzz` runs the surfaces on two workers (`--dist loadgroup`), in two groups of about equal CPU time at
# 10,000 inputs: plan, task and the fresh processes; parse, config and trace
pytestmark = pytest.mark.xdist_group("fuzz-a")

EGOAGENT = str(Path(sys.executable).with_name("egoagent"))


def _run(argv: list[str], work: Path, tmp: Path) -> None:
    env = {**os.environ, "TMPDIR": str(tmp)}
    p = subprocess.run(
        [EGOAGENT, *argv],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )
    assert "Traceback" not in p.stdout + p.stderr, (argv, p.stderr[-3000:])
    assert p.returncode in (0, 1, 2), (argv, p.returncode, p.stderr[-3000:])
    if p.returncode == 2:
        lines = [x for x in p.stderr.split("\n") if x.strip()]
        assert len(lines) == 1 and lines[0].startswith("error: "), (argv, p.stderr[-3000:])
    assert list(work.iterdir()) == []
    assert [
        x.name for x in tmp.iterdir() if not x.name.startswith("torchinductor_")
    ] == []  # all gone at exit


def _write(d: Path, name: str, data: str | bytes) -> Path:
    p = d / name
    p.write_bytes(data if isinstance(data, bytes) else data.encode(errors="surrogateescape"))
    return p


@pytest.mark.slow
def test_each_surface_in_fresh_processes(tmp_path: Path) -> None:
    work, inputs, tmp = tmp_path / "work", tmp_path / "inputs", tmp_path / "tmp"
    for d in (work, inputs, tmp):
        d.mkdir()

    @fuzz(examples=2)
    @given(
        pair=pddl_pair(),
        task=tasks(),
        config=config_files(),
        trace=trace_files(),
        text=st.text(max_size=300),
    )
    def one(
        pair: tuple[str | bytes, str | bytes],
        task: tuple[str, str | bytes | None, str | None],
        config: str | bytes,
        trace: str | bytes,
        text: str,
    ) -> None:
        for p in inputs.iterdir():
            p.unlink()
        dom, prob = _write(inputs, "domain.pddl", pair[0]), _write(inputs, "problem.pddl", pair[1])
        _run(["plan", str(dom), str(prob), "--timeout", "5"], work, tmp)
        goal, contents, scene = task
        if contents is not None:
            _write(inputs, "task.json", contents)
            goal = str(inputs / goal)
        argv = ["run", "--task", goal, "--max-steps", "40", "--trace", str(inputs / "trace.json")]
        _run(argv + (["--scene", scene] if scene is not None else []), work, tmp)
        _run(["config", "--config", str(_write(inputs, "config.yaml", config))], work, tmp)
        _run(["parse", "--", text], work, tmp)
        t = _write(inputs, "t.json", trace)
        _run(["trace", "show", str(t)], work, tmp)
        _run(["trace", "validate", str(t)], work, tmp)

    one()
