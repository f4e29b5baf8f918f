"""The language benchmark's scoring, and its clear failure when the shared evaluation file is absent."""

from __future__ import annotations

from pathlib import Path

from egoagent.bench.language import film_fields, film_key, main, score, score_film_fields
from egoagent.catalogue import TaskParams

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


def test_film_fields_read_basins_as_fixtures_and_skip_fields_film_lacks() -> None:
    look = {
        "task_type": "look_at_obj_in_light",
        "pddl_params": {"object_target": "Book", "toggle_target": "DeskLamp", "object_sliced": False},
    }
    # FILM predicts no parent and no lamp for a look-at task: neither counts
    assert all(film_fields(("look_at_obj_in_light", TaskParams("Book")), look).values())
    sink = {"task_type": "pick_clean_then_place_in_recep", "pddl_params": {**REC["pddl_params"]}}
    sink["pddl_params"]["parent_target"] = "SinkBasin"
    oks = film_fields(("pick_clean_then_place_in_recep", TaskParams("Apple", "Sink")), sink)
    assert all(oks.values())
    oks = film_fields(
        ("pick_clean_then_place_in_recep", TaskParams("Apple", "Sink", object_sliced=True)), sink
    )
    assert not oks["sliced"] and oks["parent"]
    assert not any(film_fields(None, REC).values())


def test_film_key_matches_films_way_of_keying() -> None:
    assert film_key("Place two CD's in a desk drawer.") == "place two cds in a desk drawer"
    assert (
        film_key(" Box a remote control, move it  near the door.")
        == "box a remote control move it near the door"
    )


def test_score_film_fields_counts_exact_on_films_fields() -> None:
    def parse(text: str) -> tuple[str, TaskParams] | None:
        # the toggle target is not one of FILM's fields: a wrong one still counts as exact there
        return ("pick_heat_then_place_in_recep", TaskParams("Apple", "GarbageCan", toggle_target="DeskLamp"))

    s = score_film_fields([("a", REC), ("b", REC)], parse)
    assert s["exact"] == 1.0 and s["task_type"] == 1.0 and s["n"] == 2


def test_goal_recall_counts_the_goal_among_the_hypotheses_and_what_was_never_proposed() -> None:
    from egoagent.bench.language import goal_recall

    right = ("pick_heat_then_place_in_recep", TaskParams("Apple", "GarbageCan"))
    wrong_parent = ("pick_heat_then_place_in_recep", TaskParams("Apple", "Fridge"))
    wrong_type = ("pick_cool_then_place_in_recep", TaskParams("Apple", "GarbageCan"))
    hyps = {"a": [right], "b": [wrong_parent, right], "c": [wrong_parent], "d": [wrong_parent, wrong_type]}
    r = goal_recall([(t, REC) for t in "abcde"], hyps)
    assert (r["first"], r["among_hypotheses"]) == (1, 2)
    # c never proposes the parent; d proposes each field somewhere but not together; e has no reading at all
    assert r["never_proposed"] == {
        "combination": 1,
        "mrecep": 1,
        "object": 1,
        "parent": 2,
        "sliced": 1,
        "task_type": 1,
    }
