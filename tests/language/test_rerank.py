"""The reranker: canonical goals, near-miss goals, reordering by the combined score, and the shipped scorer."""

from __future__ import annotations

import random

import numpy as np
import pytest
import torch

from egoagent.catalogue import REQUIRED_PARAMS, TaskParams, alfred_goal
from egoagent.language.config import LanguageConfig
from egoagent.language.generate import PARSED_TYPES
from egoagent.language.model import DIM
from egoagent.language.parser import Reading, load_parser
from egoagent.language.rerank import N_FINAL, WEIGHTS, Compat, Reranker, Tables, canonical, pair_features
from egoagent.language.train_rerank import near_misses, same_goal
from egoagent.language.vocab import find_mentions


def test_canonical_sentence_names_every_argument() -> None:
    p = TaskParams("Apple", "Fridge", object_sliced=True)
    assert canonical("pick_heat_then_place_in_recep", p) == "heat a slice of apple and put it in the fridge"
    s = canonical("pick_and_place_with_movable_recep", TaskParams("Pencil", "Desk", mrecep_target="Mug"))
    assert "pencil" in s and "mug" in s and "desk" in s
    assert "desk lamp" in canonical("look_at_obj_in_light", TaskParams("Book", toggle_target="DeskLamp"))


@pytest.mark.parametrize("task", PARSED_TYPES)
def test_near_misses_are_other_goals_that_a_goal_can_be_made_of(task: str) -> None:
    p = TaskParams(
        "Potato",
        None if task == "look_at_obj_in_light" else "CounterTop",
        mrecep_target="Bowl" if task == "pick_and_place_with_movable_recep" else None,
        toggle_target="FloorLamp" if task == "look_at_obj_in_light" else None,
        object_sliced=task != "look_at_obj_in_light",
        object2_target="Egg" if task == "pick_two_diff_obj_and_place" else None,
    )
    misses = near_misses(random.Random(3), task, p, k=6)
    assert len(misses) == 6
    for t, q in misses:
        assert not same_goal(task, p, t, q)
        assert all(getattr(q, k) for k in REQUIRED_PARAMS[t])
        alfred_goal(t, q)  # a well-formed goal


def test_two_things_in_either_order_are_one_goal() -> None:
    a = TaskParams("Book", "Desk", object2_target="Pen")
    b = TaskParams("Pen", "Desk", object2_target="Book")
    assert same_goal("pick_two_diff_obj_and_place", a, "pick_two_diff_obj_and_place", b)
    assert not same_goal("pick_and_place_simple", TaskParams("Book", "Desk"), "pick_and_place_simple", a)


def _tables() -> Tables:
    rng = np.random.default_rng(0)
    from egoagent.language.rerank import CLASSES

    return Tables(
        rng.normal(size=(2 * len(PARSED_TYPES), DIM)).astype(np.float32),
        rng.normal(size=(len(CLASSES), DIM)).astype(np.float32),
        rng.normal(size=(len(CLASSES), DIM)).astype(np.float32),
    )


def test_reranking_follows_the_combined_score_and_keeps_confidences_ordered() -> None:
    text = "put a mug on the desk"
    ms = find_mentions(text)
    readings = [
        Reading("pick_and_place_simple", TaskParams("Mug", "Desk"), 0.6),
        Reading("pick_heat_then_place_in_recep", TaskParams("Mug", "Desk"), 0.3),
        Reading("pick_cool_then_place_in_recep", TaskParams("Mug", "Desk"), 0.1),
    ]
    sent = np.ones(DIM, dtype=np.float32) / np.sqrt(DIM)
    men = np.ones((len(ms), DIM), dtype=np.float32) / np.sqrt(DIM)
    parser_order = np.zeros(N_FINAL, dtype=np.float32)
    parser_order[0] = 10.0  # the parser's log score alone
    same = Reranker(_tables(), Compat(), parser_order, top=6).rerank(sent, men, ms, readings)
    assert [r.task_type for r in same] == [r.task_type for r in readings]
    # a scorer whose g favours the heating reading, and weights that trust g alone, move it first
    compat = Compat()
    with torch.no_grad():
        for prm in compat.parameters():
            prm.zero_()
    heat = PARSED_TYPES.index("pick_heat_then_place_in_recep")
    lin = compat.net[0]
    with torch.no_grad():
        lin.weight[0, 4 + heat] = 1.0  # the task type's one-hot among the scalars
        compat.net[2].weight[0, 0] = 5.0
    g_only = np.zeros(N_FINAL, dtype=np.float32)
    g_only[-1] = 1.0
    moved = Reranker(_tables(), compat, g_only, top=6).rerank(sent, men, ms, readings)
    assert moved[0].task_type == "pick_heat_then_place_in_recep"
    confs = [r.confidence for r in moved]
    assert confs == sorted(confs, reverse=True)
    assert abs(sum(confs) - 1.0) < 1e-5  # the parser's total over the reordered readings is kept
    # only the first ``top`` are reordered
    kept = Reranker(_tables(), compat, g_only, top=1).rerank(sent, men, ms, readings)
    assert [r.task_type for r in kept] == [r.task_type for r in readings]


def test_pair_features_say_whether_each_argument_is_named() -> None:
    text = "put the lamp on the dresser"
    ms = find_mentions(text)
    men = np.zeros((len(ms), DIM), dtype=np.float32)
    scal, prod = pair_features(
        _tables(),
        np.zeros(DIM, dtype=np.float32),
        men,
        ms,
        "pick_and_place_simple",
        TaskParams("Pen", "Dresser"),
    )
    assert prod.shape == (DIM,)
    # object (Pen) unnamed; parent (Dresser) named in its usual sense
    base = 4 + len(PARSED_TYPES)
    obj, parent = scal[base : base + 6], scal[base + 12 : base + 18]
    assert list(obj[:4]) == [1.0, 0.0, 0.0, 1.0]
    assert list(parent[:4]) == [1.0, 1.0, 0.0, 0.0]


@pytest.mark.slow
def test_shipped_reranker_loads_and_reads_plain_descriptions() -> None:
    assert WEIGHTS.exists() and WEIGHTS.stat().st_size < 2_000_000  # small, offline
    parser = load_parser(LanguageConfig(rerank=True))
    assert parser.reranker is not None
    assert load_parser().reranker is None  # off by default: it measured worse on human descriptions
    for text, task, obj, parent in [
        (
            "Warm up an egg and leave it on the kitchen counter.",
            "pick_heat_then_place_in_recep",
            "Egg",
            "CounterTop",
        ),
        (
            "Set a box with a watch inside onto the couch.",
            "pick_and_place_with_movable_recep",
            "Watch",
            "Sofa",
        ),
        ("Move two pillows to the armchair.", "pick_two_obj_and_place", "Pillow", "ArmChair"),
    ]:
        r = parser.parse(text)
        assert (r.task_type, r.params.object_target, r.params.parent_target) == (task, obj, parent)
        confs = [r.confidence, *(a.confidence for a in r.alternatives)]
        assert confs == sorted(confs, reverse=True)


@pytest.mark.parametrize("args", [[], ["--set", "language.rerank=true"]])
def test_parse_of_empty_text_exits_2_with_one_line(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    from egoagent.cli import main

    assert main(["parse", *args, ""]) == 2
    err = capsys.readouterr().err.strip()
    assert "empty" in err and len(err.splitlines()) == 1
