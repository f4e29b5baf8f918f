"""The install's extras: a command that needs a missing one says how to install it (one line, exit code 2), and the
core install runs ALFRED without any of them."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from egoagent.cli import main
from egoagent.extras import EXTRAS

ROOT = Path(__file__).resolve().parents[2]

# Each command and the modules blocked under it (None in sys.modules: `import` raises ImportError).
GUARDED = [
    ("babyai", ["minigrid"], ["run", "--env", "babyai", "--task", "BabyAI-GoToObj-v0"]),
    ("babyai", ["pygame"], ["run", "--env", "babyai", "--task", "GoToObj", "--seed", "3"]),
    ("babyai", ["minigrid", "pygame"], ["eval", "--env", "babyai", "--levels", "GoToObj", "--seeds", "0-1"]),
    ("ray", ["ray"], ["eval", "--suite", "smoke", "--gt-goal", "--backend", "ray"]),
]


@pytest.mark.parametrize(
    ("extra", "blocked", "argv"), GUARDED, ids=lambda v: "-".join(v) if isinstance(v, list) else v
)
def test_a_missing_extra_is_one_line_with_its_install_line(
    extra: str,
    blocked: list[str],
    argv: list[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    for name in EXTRAS[extra][0]:
        if name not in blocked:
            pytest.importorskip(name)  # imported whole first, so a blocked one is not met half-way through it
    for name in blocked:
        monkeypatch.setitem(sys.modules, name, None)
    out = tmp_path / "run"
    if argv[0] == "eval":
        argv = [*argv, "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert f"pip install 'egoagent[{extra}]'" in lines[0]
    assert f"import of {blocked[0]} halted" in lines[0]  # names what could not be imported
    assert not out.exists()  # refused before anything is written


def test_the_extras_named_in_the_code_are_the_packaged_ones() -> None:
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    extras = meta["optional-dependencies"]
    core = " ".join(meta["dependencies"]).lower()
    for extra in EXTRAS:
        assert extra in extras, f"pyproject.toml has no [{extra}] extra"
    for pkg in ("minigrid", "pygame-ce", "ray"):
        assert pkg not in core, f"{pkg} is an extra, not a core dependency"
    assert {"minigrid==3.2.0", "pygame-ce==2.5.8"} <= set(extras["babyai"])
    assert "torch==2.13.0" in meta["dependencies"]  # ALFRED's language model and learned perception


BLOCKER = """
import sys
BLOCKED = {"minigrid", "pygame", "ray"}
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
sys.meta_path.insert(0, Block())
sys.argv = ["egoagent", *sys.argv[1:]]
from egoagent.cli import main
sys.exit(main())
"""


@pytest.mark.slow
def test_the_core_install_runs_alfred_without_any_extra(tmp_path: Path) -> None:
    """The README's first episode in a fresh interpreter that cannot import minigrid, pygame or Ray."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "HF_HUB_OFFLINE": "1", "TRANSFORMERS_OFFLINE": "1"}
    trace = tmp_path / "trace.json"
    task = "pick_heat_then_place_in_recep:Potato:CounterTop"
    argv = ["run", "--task", task, "--scene", "FloorPlan1", "--seed", "1", "--trace", str(trace)]
    r = subprocess.run(
        [sys.executable, "-c", BLOCKER, *argv],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert "SUCCESS" in r.stdout and trace.exists()
