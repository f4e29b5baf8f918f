"""Universal and negative descriptions (issue 28): each family read by the parser from sentences written for these
tests, quantifier words that must stay existential, one-line refusals, and ``describe``'s round trip."""

from __future__ import annotations

import json
import random

import pytest

from egoagent.catalogue import UNIVERSAL_TASK_TYPES, TaskParams
from egoagent.cli import main
from egoagent.errors import UserError
from egoagent.language.generate import generate
from egoagent.language.parser import Parser, load_parser
from egoagent.language.universal import (
    OPENABLE_RECEPTACLES,
    TOGGLES,
    UNIVERSAL_TYPES,
    describe,
    names_for,
    read_universal,
    role_classes,
)
from egoagent.language.vocab import find_mentions, fits

_PA, _P2, _RM = "put_all_in_recep", "put_all_two_in_recep", "remove_all_from_recep"
_CL, _OFF = "close_all_recep", "turn_off_all"

# (sentence, task type, parameters): every family at least three times, every quantifier word and form.
FAMILIES = [
    ("Put every egg in the fridge.", _PA, {"object_target": "Egg", "parent_target": "Fridge"}),
    ("put all the apples on the counter", _PA, {"object_target": "Apple", "parent_target": "CounterTop"}),
    (
        "Move each remote control to the sofa.",
        _PA,
        {"object_target": "RemoteControl", "parent_target": "Sofa"},
    ),
    (
        "Make sure all of the pencils are in the drawer.",
        _PA,
        {"object_target": "Pencil", "parent_target": "Drawer"},
    ),
    (
        "Every single book should end up on the shelf.",
        _PA,
        {"object_target": "Book", "parent_target": "Shelf"},
    ),
    (
        "Take every mug out of the cabinet and put them on the counter.",
        _PA,
        {"object_target": "Mug", "parent_target": "CounterTop"},
    ),
    ("Put all the red tomatoes in the big bowl.", _PA, {"object_target": "Tomato", "parent_target": "Bowl"}),
    (
        "Put all the apples and every tomato on the counter.",
        _P2,
        {"object_target": "Apple", "object2_target": "Tomato", "parent_target": "CounterTop"},
    ),
    (
        "put all the forks and spoons in the drawer",
        _P2,
        {"object_target": "Fork", "object2_target": "Spoon", "parent_target": "Drawer"},
    ),
    (
        "Move each pillow and each teddy bear onto the bed.",
        _P2,
        {"object_target": "Pillow", "object2_target": "TeddyBear", "parent_target": "Bed"},
    ),
    ("Cook every potato.", "heat_all", {"object_target": "Potato"}),
    ("Make sure all the potatoes are cooked.", "heat_all", {"object_target": "Potato"}),
    ("Microwave all the mugs.", "heat_all", {"object_target": "Mug"}),
    ("Warm up each egg in the microwave.", "heat_all", {"object_target": "Egg"}),
    ("Chill all the apples.", "cool_all", {"object_target": "Apple"}),
    ("Cool every tomato in the fridge.", "cool_all", {"object_target": "Tomato"}),
    ("Make sure each head of lettuce is cold.", "cool_all", {"object_target": "Lettuce"}),
    ("Wash every plate.", "clean_all", {"object_target": "Plate"}),
    ("Rinse all of the bowls in the sink.", "clean_all", {"object_target": "Bowl"}),
    ("make sure no plate is dirty", "clean_all", {"object_target": "Plate"}),
    ("Clean each fork.", "clean_all", {"object_target": "Fork"}),
    ("Close all the cabinets.", _CL, {"parent_target": "Cabinet"}),
    ("Make sure no drawer is open.", _CL, {"parent_target": "Drawer"}),
    ("shut every cupboard", _CL, {"parent_target": "Cabinet"}),
    ("Make sure none of the drawers are left open.", _CL, {"parent_target": "Drawer"}),
    ("Turn off all the lamps.", _OFF, {"toggle_target": "DeskLamp"}),
    ("Switch off every desk lamp.", _OFF, {"toggle_target": "DeskLamp"}),
    ("Make sure no floor lamp is on.", _OFF, {"toggle_target": "FloorLamp"}),
    ("Turn every floor lamp off.", _OFF, {"toggle_target": "FloorLamp"}),
    (
        "Make sure there is no apple in the sink.",
        _RM,
        {"object_target": "Apple", "parent_target": "SinkBasin"},
    ),
    ("Take every mug out of the cabinet.", _RM, {"object_target": "Mug", "parent_target": "Cabinet"}),
    ("Remove all the forks from the drawer.", _RM, {"object_target": "Fork", "parent_target": "Drawer"}),
    ("Don't leave any mugs in the sink.", _RM, {"object_target": "Mug", "parent_target": "SinkBasin"}),
    ("There shouldn't be any eggs in the fridge.", _RM, {"object_target": "Egg", "parent_target": "Fridge"}),
    (
        "None of the apples should be on the counter.",
        _RM,
        {"object_target": "Apple", "parent_target": "CounterTop"},
    ),
    (
        "make sure there isn't an egg in the microwave",
        _RM,
        {"object_target": "Egg", "parent_target": "Microwave"},
    ),
    ("Make sure there's no apple in any drawer.", _RM, {"object_target": "Apple", "parent_target": "Drawer"}),
    (
        "Make sure no dirty plate is left in the sink.",
        _RM,
        {"object_target": "Plate", "parent_target": "SinkBasin"},
    ),
    ("The fridge should have no eggs in it.", _RM, {"object_target": "Egg", "parent_target": "Fridge"}),
    ("Get rid of all the apples in the fridge.", _RM, {"object_target": "Apple", "parent_target": "Fridge"}),
    (
        "Remove all the apples from the fridge and put them on the counter.",
        _PA,
        {"object_target": "Apple", "parent_target": "CounterTop"},
    ),
    ("Throw away all the apples.", _PA, {"object_target": "Apple", "parent_target": "GarbageCan"}),
]

# Quantifier words that do not make a description universal: existential "any", "no" that quantifies nothing,
# "all of" a single thing, "each" over a counted group. (sentence, object, place) of the existential reading.
EXISTENTIAL = [
    ("Put an apple in any drawer.", "Apple", "Drawer"),
    ("Put the apple that is no longer hot in the fridge.", "Apple", "Fridge"),
    ("Pick up any mug and put it in the sink.", "Mug", "SinkBasin"),
    ("No need to wash it, just put the mug in the cabinet.", "Mug", "Cabinet"),
    ("Put the pencil in the drawer, nothing else.", "Pencil", "Drawer"),
    ("Pick up all of the lettuce and put it in the fridge.", "Lettuce", "Fridge"),
    ("Take two pencils and put each pencil in the drawer.", "Pencil", "Drawer"),
    ("Put the book on the desk, that is all.", "Book", "Desk"),
]

# More such words in sentences of today's tasks, checked by the rules alone (no reading is universal).
NOT_QUANTIFIED = [
    "Walk all the way to the fridge and put the apple inside.",
    "Put a knife in the sink, no, in the drawer.",
    "Any apple will do; put it in the fridge.",
    "Place each of the two apples in the fridge.",
    "Carry the mug all the way over to the coffee maker.",
    "There is no time, put the apple on the table now.",
    "Put two mugs in the cabinet, each on its own shelf.",
    "Slice all of the bread and put a piece on the plate.",
]

# Quantified descriptions of goals no family reads: refused with one line.
REFUSED = [
    ("Put a mug in every cabinet.", "the quantifier reaches a place"),
    ("Turn on all the lamps.", "turning every one on"),
    ("Open every drawer.", "opening every one"),
    ("Leave nothing in the sink.", "not what kind of thing"),
    ("Put all the apple slices in the fridge.", "slices"),
    ("Cook every potato and put them on the counter.", "a state change and a place"),
    ("Make sure there are no apples or tomatoes in the sink.", "two kinds of thing"),
    ("Put every apple in the bowl and the bowl on the table.", "two places"),
    ("Make sure all the apples are red.", "not where it goes"),
]


@pytest.fixture(scope="module")
def parser() -> Parser:
    return load_parser()


def _check(task_type: str, params: TaskParams, want_type: str, want: dict[str, str]) -> None:
    assert task_type == want_type
    got = {k: v for k, v in params.__dict__.items() if v}
    assert got == want


@pytest.mark.slow
@pytest.mark.parametrize(("text", "task_type", "params"), FAMILIES)
def test_families(parser: Parser, text: str, task_type: str, params: dict[str, str]) -> None:
    r = parser.parse(text)
    _check(r.task_type, r.params, task_type, params)
    goal = r.goal.to_pddl()
    assert goal.startswith("(forall") or goal.startswith("(and (forall")
    for cls in params.values():
        assert f"{cls}Type" in goal
    assert r.to_json()["goal"] == goal and 0 < r.confidence <= 1


def test_every_family_and_form_covered() -> None:
    assert UNIVERSAL_TYPES == UNIVERSAL_TASK_TYPES
    for t in UNIVERSAL_TASK_TYPES:
        assert sum(1 for _, tt, _ in FAMILIES if tt == t) >= 3, t
    words = " ".join(s.lower() for s, _, _ in FAMILIES)
    for w in (
        "every",
        "all",
        "each",
        " no ",
        "none",
        "any",
        "turn off",
        "make sure there is no",
        "close all",
    ):
        assert w in words, w


@pytest.mark.slow
@pytest.mark.parametrize(("text", "obj", "place"), EXISTENTIAL)
def test_quantifier_words_that_stay_existential(parser: Parser, text: str, obj: str, place: str) -> None:
    assert read_universal(text, find_mentions(text)) is None
    r = parser.parse(text)
    assert r.task_type not in UNIVERSAL_TASK_TYPES and r.goal.to_pddl().startswith("(exists")
    assert (r.params.object_target, r.params.parent_target) == (obj, place)


@pytest.mark.parametrize("text", NOT_QUANTIFIED)
def test_quantifier_words_that_quantify_no_name(text: str) -> None:
    assert read_universal(text, find_mentions(text)) is None


@pytest.mark.parametrize(("text", "why"), REFUSED)
def test_unreadable_universal_is_refused_in_one_line(text: str, why: str) -> None:
    with pytest.raises(UserError) as e:
        read_universal(text, find_mentions(text))
    assert why in str(e.value) and "\n" not in str(e.value)


@pytest.mark.slow
def test_cli_prints_the_universal_reading_and_refuses_in_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse", "close all the cabinets"]) == 0
    out = capsys.readouterr().out
    assert "task type:   close_all_recep" in out and "parent_target:   Cabinet" in out
    assert "(forall (?r - receptacle) (imply (receptacleType ?r CabinetType) (not (isOpen ?r))))" in out
    assert main(["parse", "--json", "put every egg in the fridge"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["task_type"] == _PA and d["pddl_params"]["object_target"] == "Egg"
    assert main(["parse", "put a mug in every cabinet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot read the universal task" in err and "Traceback" not in err


def test_generated_existential_sentences_are_not_read_as_universal() -> None:
    # the training generator's sentences say "each" and "them" of two things but quantify over no class
    for e in generate(3000, seed=2468):
        assert read_universal(e.text, find_mentions(e.text)) is None, e.text


def _tasks(task_type: str, rng: random.Random, n: int) -> list[TaskParams]:
    """``n`` parameter sets of ``task_type``: every class of its first role, the others drawn to fit."""
    roles = {k: sorted(v) for k, v in role_classes(task_type).items()}
    first = next(iter(roles))
    out = []
    for i in range(n):
        vals = {first: roles[first][i % len(roles[first])]}
        for k, pool in roles.items():
            if k == first:
                continue
            obj = vals.get("object_target")
            fitting = [
                c for c in pool if c not in vals.values() and (k != "parent_target" or fits(obj or "", c))
            ]
            if k == "object2_target":
                fitting = [
                    c for c in fitting if "parent_target" not in vals or fits(c, vals["parent_target"])
                ]
            if not fitting:
                break
            vals[k] = rng.choice(fitting)
        else:
            out.append(TaskParams(**vals))
    return out


def test_describe_round_trip_every_family_and_class() -> None:
    rng = random.Random(7)
    n = 0
    for t in UNIVERSAL_TASK_TYPES:
        for p in _tasks(t, rng, 120):
            for _ in range(3):
                text = describe(t, p, rng)
                r = read_universal(text, find_mentions(text))
                assert r is not None, text
                assert (r[0].task_type, r[0].params) == (t, p), text
                n += 1
    assert n > 2000


@pytest.mark.slow
def test_describe_round_trip_through_the_parser(parser: Parser) -> None:
    rng = random.Random(11)
    tasks = [(t, p) for t in UNIVERSAL_TASK_TYPES for p in _tasks(t, rng, 25)]
    texts = [describe(t, p, rng) for t, p in tasks]
    for (t, p), text, r in zip(tasks, texts, parser.parse_many(texts), strict=True):
        assert (r.task_type, r.params) == (t, p), text


def test_affordances_are_alfreds() -> None:
    from egoagent.sim import vocab

    assert OPENABLE_RECEPTACLES == vocab.OPENABLE & vocab.RECEPTACLE_CLASSES
    assert TOGGLES <= vocab.TOGGLEABLE and {"DeskLamp", "FloorLamp"} <= TOGGLES


def test_describe_refuses_what_it_cannot_write() -> None:
    with pytest.raises(UserError, match="no descriptions of task type"):
        describe("pick_and_place_simple", TaskParams("Apple", "Fridge"), random.Random(0))
    with pytest.raises(UserError, match="needs"):
        describe(_PA, TaskParams(object_target="Apple"), random.Random(0))
    # a name that says an act of putting ("throw it away") is not written for the garbage can
    assert names_for("GarbageCan") and not any("throw" in n for n in names_for("GarbageCan"))
    # seeded: the same generator state gives the same sentence
    p = TaskParams(object_target="Egg", parent_target="Fridge")
    assert describe(_PA, p, random.Random(3)) == describe(_PA, p, random.Random(3))
