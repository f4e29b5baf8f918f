"""End to end: an ALFRED episode on an unseen floor plan with ``agent.perception=learned``, with both planners.

The agent sees the simulator only through the network's class map and depth (tracks of its own, actions sent as
masks). The episode must reach its goal with a valid trace."""

from __future__ import annotations

import pytest

from egoagent.agent.episode import run_episode
from egoagent.agent.trace import validation_errors
from egoagent.config import load_config
from egoagent.evaluation.suites import instantiate, load_suite

EPISODE = 10  # of the ablation subset: pick_and_place_simple, a pillow on the bed, FloorPlan308 (unseen)


@pytest.mark.slow
@pytest.mark.parametrize("planner", ["fast-downward", "pyperplan"])
def test_learned_perception_episode_with_each_planner(planner: str) -> None:
    spec = load_suite("ablation")[EPISODE]
    # a loaded machine makes perception slow (150 s for this episode at load 12): the wall-clock cut-off is lifted
    cfg = load_config(
        None, [f"planner.name={planner}", "agent.perception=learned", "agent.episode_timeout_s=1200"]
    )
    doc = run_episode(instantiate(spec), cfg)
    assert validation_errors(doc) == []
    # reached with both planners by the weights of 2026-12-15 04:15 (both runs and the bad-weights test: 112 s at
    # load ~8); the 906-step weights before them took 54 and 48 steps, with 4 failed actions each
    assert doc["result"]["success"], doc["result"]


def test_bad_weights_stop_a_learned_run_with_one_line_and_exit_2(tmp_path, monkeypatch, capsys) -> None:  # noqa: ANN001
    from egoagent.cli import main

    bad = tmp_path / "unet.pt"
    bad.write_bytes(b"\x00" * 64)
    monkeypatch.setenv("EGOAGENT_PERCEPTION_WEIGHTS", str(bad))
    assert main(["run", "--task", f"ablation/{EPISODE}", "--perception", "learned", "--max-steps", "5"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(bad) in err and "make train-perception" in err
