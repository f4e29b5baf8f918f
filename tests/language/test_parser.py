"""The trained parser on generated and hand-written sentences of every task type, and its bad-input errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from egoagent.cli import main
from egoagent.errors import UserError
from egoagent.language.generate import generate
from egoagent.language.parser import Parser, load_parser

pytestmark = pytest.mark.slow  # loads MiniLM (a few seconds)


@pytest.fixture(scope="session")
def parser() -> Parser:
    return load_parser()


@pytest.mark.parametrize(
    ("text", "task_type", "params"),
    [
        (
            "Put a heated apple in the garbage can.",
            "pick_heat_then_place_in_recep",
            {"object_target": "Apple", "parent_target": "GarbageCan"},
        ),
        (
            "Put a chilled tomato on the dining table.",
            "pick_cool_then_place_in_recep",
            {"object_target": "Tomato", "parent_target": "DiningTable"},
        ),
        (
            "Rinse off a ladle and put it on the counter.",
            "pick_clean_then_place_in_recep",
            {"object_target": "Ladle", "parent_target": "CounterTop"},
        ),
        (
            "Put two pencils in the drawer.",
            "pick_two_obj_and_place",
            {"object_target": "Pencil", "parent_target": "Drawer"},
        ),
        (
            "Examine a book under the desk lamp.",
            "look_at_obj_in_light",
            {"object_target": "Book", "toggle_target": "DeskLamp"},
        ),
        (
            "Put a pencil in a mug and put the mug on the desk.",
            "pick_and_place_with_movable_recep",
            {"object_target": "Pencil", "mrecep_target": "Mug", "parent_target": "Desk"},
        ),
        (
            "Move the remote control to the sofa.",
            "pick_and_place_simple",
            {"object_target": "RemoteControl", "parent_target": "Sofa"},
        ),
        (
            "Put a slice of apple in the fridge.",
            "pick_and_place_simple",
            {"object_target": "Apple", "parent_target": "Fridge", "object_sliced": True},
        ),
    ],
)
def test_hand_written(parser: Parser, text: str, task_type: str, params: dict) -> None:
    r = parser.parse(text)
    assert r.task_type == task_type
    d = r.to_json()
    for k, v in params.items():
        assert d["pddl_params"][k] == v
    assert d["goal"].startswith("(exists") and 0 < d["confidence"] <= 1
    assert set(d) == {"task_type", "pddl_params", "goal", "confidence"}


def test_generated_sentences_every_type(parser: Parser) -> None:
    examples = generate(220, seed=12345)  # a seed the training never used
    results = parser.parse_many([e.text for e in examples])
    by_type: dict[str, list[int]] = {}
    for e, r in zip(examples, results, strict=True):
        by_type.setdefault(e.task_type, []).append(int(r.task_type == e.task_type and r.params == e.params))
    assert len(by_type) == 11
    total = sum(sum(v) for v in by_type.values()) / len(examples)
    assert total > 0.8
    for t in ("pick_and_place_simple", "pick_heat_then_place_in_recep", "look_at_obj_in_light"):
        assert sum(by_type[t]) / len(by_type[t]) > 0.6, t


def test_bad_input(parser: Parser) -> None:
    with pytest.raises(UserError, match="empty"):
        parser.parse("   ")
    with pytest.raises(UserError, match="names no object"):
        parser.parse("do the thing with the flux capacitor")


def test_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse", "--json", "Put a heated apple in the garbage can."]) == 0
    d = json.loads(capsys.readouterr().out)
    assert (
        d["task_type"] == "pick_heat_then_place_in_recep"
        and d["pddl_params"]["parent_target"] == "GarbageCan"
    )
    f = tmp_path / "in.txt"
    f.write_text("Put two pencils in the drawer.\nExamine a book under the desk lamp.\n")
    assert main(["parse", "--batch", str(f)]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [x["task_type"] for x in lines] == ["pick_two_obj_and_place", "look_at_obj_in_light"]
    # Lines end at newlines only: a vertical tab or a Unicode line separator inside a line does not cut it.
    f.write_text("Put two pencils\x0bin the drawer.\r\nsing\u2028me a song\n")
    assert main(["parse", "--batch", str(f)]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.split("\n") if x]
    assert len(lines) == 2 and lines[1] == {"line": 2, "error": lines[1]["error"]}
    assert main(["parse", ""]) == 2
    assert main(["parse", "sing me a song"]) == 2
    assert "names no object" in capsys.readouterr().err


# Sentences written for the patterns the generator was extended with (landmarks, movable receptacles, verb and
# adjective cues, lamp phrasing, ambiguous names read through ALFRED's receptacle table).
_S, _M, _L = "pick_and_place_simple", "pick_and_place_with_movable_recep", "look_at_obj_in_light"


@pytest.mark.parametrize(
    ("text", "task_type", "params"),
    [
        (
            "Put the soap bar in the cabinet under the sink.",
            _S,
            {"object_target": "SoapBar", "parent_target": "Cabinet"},
        ),
        (
            "Place the keys in the drawer to the right of the stove.",
            _S,
            {"object_target": "KeyChain", "parent_target": "Drawer"},
        ),
        (
            "Put a roll of toilet paper on the shelf above the toilet.",
            _S,
            {"object_target": "ToiletPaper", "parent_target": "Shelf"},
        ),
        (
            "Set the mug on the counter next to the coffee maker.",
            _S,
            {"object_target": "Mug", "parent_target": "CounterTop"},
        ),
        (
            "Put a plate with an apple on it on the kitchen table.",
            _M,
            {"object_target": "Apple", "mrecep_target": "Plate", "parent_target": "DiningTable"},
        ),
        (
            "Carry the pen in a cup over to the desk.",
            _M,
            {
                "object_target": "Pen",
                "mrecep_target": "Mug",
                "parent_target": "Desk",
            },  # cups by desks are Mugs,
        ),
        (
            "Place the pan holding an egg in the refrigerator.",
            _M,
            {"object_target": "Egg", "mrecep_target": "Pan", "parent_target": "Fridge"},
        ),
        (
            "Wash the fork and put it in the drawer.",
            "pick_clean_then_place_in_recep",
            {"object_target": "Fork", "parent_target": "Drawer"},
        ),
        (
            "Warm up a potato and set it on the counter.",
            "pick_heat_then_place_in_recep",
            {"object_target": "Potato", "parent_target": "CounterTop"},
        ),
        ("Put a cold tomato on the table.", "pick_cool_then_place_in_recep", {"object_target": "Tomato"}),
        (
            "Give the plate a rinse, then put it in the cupboard.",
            "pick_clean_then_place_in_recep",
            {"object_target": "Plate", "parent_target": "Cabinet"},
        ),
        ("Look at the watch by lamp light.", _L, {"object_target": "Watch"}),
        (
            "Turn on the floor lamp while holding the pillow.",
            _L,
            {"object_target": "Pillow", "toggle_target": "FloorLamp"},
        ),
        (
            "With the remote in hand, switch on the floor lamp.",
            _L,
            {"object_target": "RemoteControl", "toggle_target": "FloorLamp"},
        ),
        ("Put the towel in the cabinet.", _S, {"object_target": "HandTowel", "parent_target": "Cabinet"}),
        ("Hang the towel on the towel rack.", _S, {"object_target": "Towel", "parent_target": "TowelHolder"}),
        # "a <container> with <thing> in it" makes the container carry the thing; general names added later
        (
            "Put a bowl with a sponge in it in the sink.",
            _M,
            {"object_target": "DishSponge", "mrecep_target": "Bowl", "parent_target": "SinkBasin"},
        ),
        (
            "Set a pot containing a slice of potato on the counter.",
            _M,
            {"object_target": "Potato", "mrecep_target": "Pot", "object_sliced": True},
        ),
        (
            "Bring a container with a spatula in it to the dining table.",
            _M,
            {"object_target": "Spatula", "parent_target": "DiningTable"},
        ),
        ("Put the lap top on the bed.", _S, {"object_target": "Laptop", "parent_target": "Bed"}),
        ("Put a pan on the gas stove.", _S, {"object_target": "Pan", "parent_target": "StoveBurner"}),
    ],
)
def test_new_patterns(parser: Parser, text: str, task_type: str, params: dict) -> None:
    r = parser.parse(text)
    d = r.to_json()
    assert (r.task_type, {k: d["pddl_params"][k] for k in params}) == (task_type, params)


def test_look_at_needs_a_word_of_looking_or_light(parser: Parser) -> None:
    # the place is unknown to the vocabulary and nothing speaks of light: the towel goes to a likely place (the
    # role left unnamed is filled), but it is not a look-at task
    r = parser.parse("Put a towel near the television.")
    assert r.task_type != _L and r.params.object_target in ("Towel", "HandTowel") and r.params.parent_target
    assert parser.parse("Hold the towel up to the light.").task_type == _L
