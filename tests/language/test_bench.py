"""The language benchmark's scoring, and its clear failure when the shared evaluation file is absent."""

from __future__ import annotations

from pathlib import Path

from egoagent.bench.language import main, score
from egoagent.goals import TaskParams

REC = {
    "task_type": "pick_heat_then_place_in_recep",
    "pddl_params": {
        "object_target": "Apple",
        "parent_target": "GarbageCan",
        "mrecep_target": None,
        "toggle_target": None,
        "object_sliced": False,
    },
}


def test_score_counts_full_goal_and_parameters() -> None:
    def parse(text: str) -> tuple[str, TaskParams] | None:
        if text == "right":
            return "pick_heat_then_place_in_recep", TaskParams("Apple", "GarbageCan")
        if text == "wrong parent":
            return "pick_heat_then_place_in_recep", TaskParams("Apple", "Fridge")
        return None

    s, wrong = score([("right", REC), ("wrong parent", REC), ("nothing", REC)], parse)
    assert s["full_goal_exact"] == round(1 / 3, 4) and s["task_type_acc"] == round(2 / 3, 4)
    assert s["param_acc"]["object_target"] == round(2 / 3, 4) and s["param_acc"]["parent_target"] == round(
        1 / 3, 4
    )
    assert len(wrong) == 2


def test_missing_file_is_a_clear_error(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["--data", str(tmp_path / "absent.jsonl")]) == 2
    assert "is missing" in capsys.readouterr().err
