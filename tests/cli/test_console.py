"""Output piped to a file or a CI log keeps its lines whole (rich wraps at 80 columns when it finds no terminal)."""

from __future__ import annotations

import io
import os
import subprocess
import sys
from pathlib import Path

import pytest
from rich.table import Table

from egoagent.cli.common import PIPE_WIDTH, make_console

REPO = Path(__file__).resolve().parents[2]
LONG = "[bold]iter   1[/] explore solved   3 plan steps " + "x" * 120 + " | steps   12  failures 0"


def _console_on(out: io.StringIO) -> object:
    c = make_console()
    c.file = out  # type: ignore[attr-defined]
    return c


def test_a_line_longer_than_80_columns_stays_whole_in_a_file(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("COLUMNS", raising=False)
    out = io.StringIO()
    c = _console_on(out)
    c.print(LONG)  # type: ignore[attr-defined]
    lines = out.getvalue().splitlines()
    assert len(lines) == 1 and lines[0].endswith("failures 0") and len(lines[0]) > 150
    tab = Table("iter", "plan")
    tab.add_row("1", "y" * 150)
    c.print(tab)  # type: ignore[attr-defined]
    rows = out.getvalue().splitlines()[1:]
    assert any("y" * 150 in r for r in rows) and max(len(r) for r in rows) <= PIPE_WIDTH


def test_columns_still_rules_when_given(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "80")
    out = io.StringIO()
    c = _console_on(out)
    c.print("word " * 40)  # type: ignore[attr-defined]
    assert max(len(x) for x in out.getvalue().splitlines()) <= 80


def test_a_terminal_still_wraps_at_its_width() -> None:
    c = make_console()
    out = io.StringIO()
    c.file = out
    c._force_terminal = True  # what rich's force_terminal sets
    c.size = (60, 25)
    c.print("word " * 40)
    assert len(out.getvalue().splitlines()) > 1


@pytest.mark.slow
def test_egoagent_run_piped_keeps_each_line_whole(tmp_path: Path) -> None:
    """`make demo`'s command with its output in a pipe: every iteration line ends with its failures count."""
    env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES")}
    egoagent = str(Path(sys.executable).with_name("egoagent"))
    cmd = [egoagent, "run", "--task", "pick_heat_then_place_in_recep:Potato:CounterTop"]
    cmd += ["--scene", "FloorPlan1", "--seed", "1", "--trace", str(tmp_path / "t.json")]
    p = subprocess.run(
        cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL
    )
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    iters = [x for x in lines if x.startswith("iter ")]
    assert iters and all(x.rstrip().endswith(("failures 0", "failures 1", "failures 2")) for x in iters), (
        lines
    )
    assert not any(x.strip().startswith("failures") for x in lines)
    summary = [x for x in lines if x.startswith("SUCCESS")]
    assert len(summary) == 1 and "iterations" in summary[0]
