"""The learned perception's data split: frames come from ALFRED's training floor plans only, never an unseen one."""

from __future__ import annotations

import json

from egoagent.evaluation.suites import SUITE_DIR, UNSEEN_FLOOR_PLANS, load_suite
from egoagent.perception.learned import data
from egoagent.perception.learned.data import EVAL_FLOOR_PLANS, episode_samples, training_floor_plans
from egoagent.perception.learned.weights import read_weights
from egoagent.sim import vocab


def _unseen_suite_plans() -> set[str]:
    lines = (SUITE_DIR / "valid_unseen.jsonl").read_text().splitlines()[1:]
    return {json.loads(line)["floor_plan"] for line in lines if line.strip()}


def test_training_list_holds_no_unseen_or_test_floor_plan() -> None:
    train = set(training_floor_plans())
    unseen = _unseen_suite_plans() | set(UNSEEN_FLOOR_PLANS) | {e.floor_plan for e in load_suite("ablation")}
    assert {"FloorPlan10", "FloorPlan219", "FloorPlan308", "FloorPlan424"} <= unseen
    assert not train & unseen
    assert not train & {f"FloorPlan{n}" for n in vocab.TEST_SCENES}
    assert train <= {f"FloorPlan{n}" for n in vocab.TRAIN_SCENES}
    assert len(train) == len(vocab.TRAIN_SCENES) - 4  # every other training floor plan is used
    assert set(EVAL_FLOOR_PLANS) == set(UNSEEN_FLOOR_PLANS)


def test_make_perception_data_renders_the_training_list_only(monkeypatch, tmp_path) -> None:
    seen: list[list[str]] = []
    monkeypatch.setattr(
        data,
        "build_dataset",
        lambda out, plans, *a: seen.append(plans) or {"frames": 0, "kinds": {}, "seconds": 0},
    )
    assert data.main(["--out", str(tmp_path)]) == 0
    assert seen == [training_floor_plans()]


def test_frames_of_an_episode_come_from_its_floor_plan() -> None:
    fp = training_floor_plans()[0]
    samples = list(episode_samples(fp, 0))
    assert len(samples) >= 20 and {s.floor_plan for s in samples} == {fp}
    assert {"explore", "receptacle", "expert", "look"} <= {s.kind for s in samples}
    assert len({s.frames.pose.horizon for s in samples}) >= 3  # several horizons


def test_shipped_weights_were_trained_on_training_floor_plans_only() -> None:
    info = read_weights()["train"]
    used = set(info["train_floor_plans"]) | set(info["heldout_floor_plans"])
    assert used and used <= set(training_floor_plans())
    assert not used & _unseen_suite_plans()
