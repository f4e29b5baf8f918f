"""One registry mechanism (``egoagent.registry.Registry``) behind environments, domains, perception modes and
planners: found by name the same way, made lazily from "module:function", unknown names refused in one line."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from egoagent import envs
from egoagent.domains import DOMAINS
from egoagent.errors import UserError
from egoagent.perception.modes import MODES, make_perception
from egoagent.planning.planners import PLANNERS
from egoagent.registry import Registry, load

ROOT = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Thing:
    name: str
    entry_point: str


def test_a_registry_registers_makes_and_refuses() -> None:
    r: Registry[Thing] = Registry("widget", where="--widget")
    r.register(Thing("path", "pathlib:PurePosixPath"))
    r.register(Thing("join", "os.path:join"))
    assert r.known() == ["path", "join"] and "path" in r and "nope" not in r
    assert str(r.make("path", "a", "b")) == "a/b"
    assert r.make("join", "a", "b") == os.path.join("a", "b")
    with pytest.raises(UserError) as e:
        r.spec("nope")
    assert str(e.value) == "unknown widget 'nope' (known widgets: path, join (--widget))"
    r.unregister("join")
    assert r.known() == ["path"]
    with pytest.raises(ValueError, match="not 'module:function'"):
        load("pathlib")


def test_every_kind_is_found_through_a_registry() -> None:
    for registry in (envs.ENVS, DOMAINS, MODES, PLANNERS):
        assert isinstance(registry, Registry) and registry.known()
        for s in registry:
            assert ":" in s.entry_point and callable(load(s.entry_point)), s
    for s in envs.ENVS:  # an environment names its domain and the perception modes it supports
        assert s.domain in DOMAINS and s.perception_modes and all(m in MODES for m in s.perception_modes)
    assert envs.spec("alfred").perception_modes == ("oracle", "gt-frames", "learned")
    assert envs.spec("babyai").perception_modes == ("oracle",)
    assert make_perception("gt-frames").mode == "gt-frames"
    assert PLANNERS.spec("pyperplan").strips and PLANNERS.spec("blind-bfs").params == {
        "search": "astar(blind())"
    }
    assert PLANNERS.spec("up:pyperplan").path == "up"  # UP's factory, behind the registry


def test_an_unsupported_perception_mode_is_one_line_and_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    from egoagent.cli import main

    with pytest.raises(UserError, match="environment 'babyai' has no perception mode 'gt-frames'"):
        envs.check_perception("babyai", "gt-frames")
    assert main(["run", "--env", "babyai", "--perception", "gt-frames", "--task", "GoToObj"]) == 2
    err = capsys.readouterr().err.strip()
    assert (
        "no perception mode 'gt-frames'" in err and "its modes: oracle" in err and len(err.splitlines()) == 1
    )


def test_a_project_planner_name_and_an_unknown_one_need_no_unified_planning() -> None:
    code = (
        "import json, sys\n"
        "from egoagent.errors import UserError\n"
        "from egoagent.planning.planners import PLANNERS\n"
        "PLANNERS.spec('fast-downward')\n"
        "try:\n    PLANNERS.spec('fast-downwrd')\nexcept UserError as e:\n    err = str(e)\n"
        "print(json.dumps([err, sorted(m for m in sys.modules if m.startswith('unified_planning.engines'))]))"
    )
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    err, loaded = json.loads(r.stdout)
    assert err.startswith("unknown planner 'fast-downwrd'") and "pyperplan" in err and "up:NAME" in err
    assert loaded == []
