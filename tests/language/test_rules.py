"""Fast tests of the lexicon, the generator and the keyword baseline (no model loading)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from egoagent.goals import REQUIRED_PARAMS, alfred_goal
from egoagent.language import generate as gen_mod
from egoagent.language.baseline import keyword_parse
from egoagent.language.generate import PARSED_TYPES, ROLES, generate
from egoagent.language.vocab import (
    LAMPS,
    MOVABLE_RECEPTACLES,
    NAMES,
    PICKUPABLE,
    RECEPTACLES,
    correct,
    find_mentions,
    plural,
)

ALFRED_CLASSES = {
    "AlarmClock",
    "Apple",
    "ArmChair",
    "BaseballBat",
    "BasketBall",
    "BathtubBasin",
    "Bed",
    "Book",
    "Bowl",
    "Box",
    "Bread",
    "ButterKnife",
    "Cabinet",
    "Candle",
    "Cart",
    "CD",
    "CellPhone",
    "Cloth",
    "CoffeeMachine",
    "CounterTop",
    "CreditCard",
    "Cup",
    "Desk",
    "DeskLamp",
    "DishSponge",
    "Drawer",
    "Dresser",
    "Egg",
    "FloorLamp",
    "Fork",
    "Fridge",
    "GarbageCan",
    "Glassbottle",
    "HandTowel",
    "HandTowelHolder",
    "Kettle",
    "KeyChain",
    "Knife",
    "Ladle",
    "Laptop",
    "LaundryHamper",
    "Lettuce",
    "Microwave",
    "Mug",
    "Newspaper",
    "Ottoman",
    "Pan",
    "PaperTowelRoll",
    "Pen",
    "Pencil",
    "PepperShaker",
    "Pillow",
    "Plate",
    "Plunger",
    "Pot",
    "Potato",
    "RemoteControl",
    "Safe",
    "SaltShaker",
    "ScrubBrush",
    "Shelf",
    "SideTable",
    "SinkBasin",
    "SoapBar",
    "SoapBottle",
    "Sofa",
    "Spatula",
    "Spoon",
    "SprayBottle",
    "Statue",
    "StoveBurner",
    "TVStand",
    "TeddyBear",
    "TennisRacket",
    "TissueBox",
    "Toaster",
    "Toilet",
    "ToiletPaper",
    "ToiletPaperHanger",
    "Tomato",
    "Towel",
    "TowelHolder",
    "Vase",
    "Watch",
    "WateringCan",
    "WineBottle",
    "CoffeeTable",
    "DiningTable",
}


def test_class_names_are_alfreds() -> None:
    try:
        from egoagent.sim import vocab as sim_vocab  # the simulator's class lists, once published

        known = (
            set(getattr(sim_vocab, "OBJECTS", ())) | set(getattr(sim_vocab, "RECEPTACLES", ()))
            or ALFRED_CLASSES
        )
    except ImportError:
        known = ALFRED_CLASSES
    for group in (NAMES, PICKUPABLE, RECEPTACLES, MOVABLE_RECEPTACLES, LAMPS):
        assert set(group) <= known | ALFRED_CLASSES


@pytest.mark.parametrize(
    ("text", "classes"),
    [
        ("Put a heated apple in the garbage can.", ["Apple", "GarbageCan"]),
        ("put two butter knives in the kitchen sink", ["ButterKnife", "SinkBasin"]),
        ("Examine the CDs under the floor lamp", ["CD", "FloorLamp"]),
        ("Put the tomatoe in the refrigerator", ["Tomato", "Fridge"]),
        ("Place the remote on the couch", ["RemoteControl", "Sofa"]),
        ("place the plate on the countertop", ["Plate", "CounterTop"]),
    ],
)
def test_mentions(text: str, classes: list[str]) -> None:
    assert [m.cls for m in find_mentions(text)] == classes


def test_plurals_and_typos() -> None:
    assert (
        plural("knife") == "knives" and plural("box") == "boxes" and plural("butter knife") == "butter knives"
    )
    assert find_mentions("two pencils")[0].plural
    assert correct("place") == "place"  # an everyday word is not "corrected" into a name
    assert correct("micowave") == "microwave"


def test_generator_is_seeded_and_labels_every_type() -> None:
    a, b = generate(300, 5), generate(300, 5)
    assert [e.text for e in a] == [e.text for e in b]
    assert {e.task_type for e in generate(600, 1)} == set(PARSED_TYPES)
    for e in a:
        ms = find_mentions(e.text)
        assert len(ms) == len(e.roles) and set(e.roles) <= set(ROLES)
        assert "object" in e.roles
        alfred_goal(e.task_type, e.params)  # every label is a valid goal
        assert all(getattr(e.params, k) for k in REQUIRED_PARAMS[e.task_type])


def test_keyword_baseline() -> None:
    assert keyword_parse("Put a heated apple in the garbage can.")[0] == "pick_heat_then_place_in_recep"
    t, p = keyword_parse("Examine a book under the desk lamp")
    assert t == "look_at_obj_in_light" and p.object_target == "Book" and p.toggle_target == "DeskLamp"


def test_training_code_never_opens_the_evaluation_file() -> None:
    """The training side (vocab, generator, model, train) must not name or read the shared evaluation data."""
    pkg = Path(gen_mod.__file__).resolve().parent
    for name in ("vocab.py", "generate.py", "model.py", "train.py"):
        src = (pkg / name).read_text()
        assert (
            "valid_seen" not in src
            and "alfred_language" not in src
            and "shared" not in src.replace("shared by", "")
        ), name
        tree = ast.parse(src)
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module} | {
            a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
        }
        assert not any(m.startswith(("egoagent.bench", "egoagent.evaluation")) for m in imported), name


def test_training_does_not_open_the_evaluation_file_at_run_time(monkeypatch: pytest.MonkeyPatch) -> None:
    """Generating the training set opens no file at all (so certainly not the evaluation file)."""
    import builtins

    opened: list[str] = []
    real_open = builtins.open

    def spy(file, *args, **kwargs):  # type: ignore[no-untyped-def]
        opened.append(str(file))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", spy)
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: opened.append(str(self)) or "")
    generate(200, 3)
    assert not [f for f in opened if "valid_seen" in f or "alfred_language" in f]
    assert opened == []
