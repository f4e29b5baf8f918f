"""The paper's two ablation tables on learned perception (``configs/ablations/learned_*.yaml``): every row loads,
sees through the network, and differs from the base row only in what the row names."""

from __future__ import annotations

from typing import Any

import pytest

from egoagent.config import REPO_ROOT, load_config

PRESETS = REPO_ROOT / "configs" / "ablations"
# row -> the settings in which it differs from learned_base (dotted keys)
ROWS: dict[str, dict[str, Any]] = {
    "base": {},
    "gt_segmentation": {"agent.perception_gt": ["segmentation"]},
    "gt_depth": {"agent.perception_gt": ["depth"]},
    "gt_goal": {"eval.gt_goal": True},
    "all_gt": {"agent.perception_gt": ["segmentation", "depth"], "eval.gt_goal": True},
    "no_fault_recovery": {"agent.fault_recovery": False},
    "no_object_preference": {"agent.object_preference": False},
    "no_init_observation": {"agent.init_observation_steps": 0},
    "init_observation_200": {"agent.init_observation_steps": 200},
    # blind search without relevance pruning, under the paper's 10-minute cut-off per episode
    "no_symbolic_planning": {
        "agent.symbolic_planning": False,
        "planner.prune": False,
        "agent.episode_timeout_s": 600.0,
        "planner.timeout_s": 600.0,
    },
}


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out |= _flat(v, f"{prefix}{k}.")
        else:
            out[f"{prefix}{k}"] = v
    return out


def test_every_learned_preset_is_a_row() -> None:
    assert {p.stem.removeprefix("learned_") for p in PRESETS.glob("learned_*.yaml")} == set(ROWS)


@pytest.mark.parametrize("row", sorted(ROWS))
def test_a_row_differs_from_the_base_only_in_what_it_names(row: str) -> None:
    base = _flat(load_config(PRESETS / "learned_base.yaml").model_dump())
    cfg = _flat(load_config(PRESETS / f"learned_{row}.yaml").model_dump())
    assert cfg["agent.perception"] == "learned" and base["agent.init_observation_steps"] == 500
    assert base["eval.gt_goal"] is False and base["agent.perception_gt"] == []
    diff = {k: v for k, v in cfg.items() if base[k] != v}
    assert diff == ROWS[row]
