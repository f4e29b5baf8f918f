"""Seen through frames, a basin seen only from its side leaves its faucet out of every view: the clean routine
looks for the faucet from poses that face the basin instead of refusing ("no faucet in view at the sink")."""

from __future__ import annotations

import pytest

from egoagent.agent.episode import run_episode
from egoagent.config import load_config
from egoagent.evaluation.suites import load_suite
from egoagent.evaluation.worker import default_make_task


@pytest.mark.slow
def test_the_faucet_behind_a_basin_seen_from_its_side_is_found() -> None:
    """valid_unseen 544 (FloorPlan10, clean an egg): the agent first sees the basin only from its side, where the
    faucet at the basin's back edge is out of view (before the search: "no faucet in view at the sink")."""
    spec = next(e for e in load_suite("valid_unseen") if e.episode_id == "valid_unseen/544")
    doc = run_episode(default_make_task(spec), load_config(None, ["agent.perception=gt-frames"]))
    errors = [s["error"] for s in doc["steps"] if s.get("error")]
    assert "no faucet in view at the sink" not in errors
    assert doc["result"]["success"], doc["result"]["reason"]
