"""`egoagent run --env babyai`: a level runs to the environment's success (exit 0); an unknown level id is a
one-line error listing the registered BabyAI ids (exit 2)."""

from __future__ import annotations

import json

from egoagent.cli import main
from egoagent.domains.babyai.env import registered_levels


def test_unknown_level_lists_the_registered_ids(capsys):
    assert main(["run", "--env", "babyai", "--task", "BabyAI-NoSuchLevel-v0", "--seed", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "unknown BabyAI level 'BabyAI-NoSuchLevel-v0'" in err
    assert all(i in err for i in registered_levels()) and "BabyAI-BossLevel-v0" in err


def test_a_level_runs_and_leaves_a_trace(tmp_path, capsys):
    trace = tmp_path / "t.json"
    argv = ["run", "--env", "babyai", "--task", "BabyAI-GoToObj-v0", "--seed", "0", "--trace", str(trace)]
    assert main(argv) == 0
    assert "Sampling rejected" not in capsys.readouterr().out
    doc = json.loads(trace.read_text())
    assert doc["result"]["success"] and doc["task"]["level"] == "BabyAI-GoToObj-v0"
