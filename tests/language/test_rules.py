"""Fast tests of the lexicon, the generator and the keyword baseline (no model loading)."""

from __future__ import annotations

import ast
import functools
import re
from pathlib import Path

import pytest

from egoagent.catalogue import REQUIRED_PARAMS, alfred_goal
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
    assert correct("scrubbed") == "scrubbed"  # a verb form is not a name missing its ending ("scrubber")
    assert [m.cls for m in find_mentions("Store a scrubbed plate in the fridge.")] == ["Plate", "Fridge"]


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


@pytest.mark.parametrize(
    ("text", "classes"),
    [
        ("put the spoon in the desk drawer", ["Spoon", "Drawer"]),
        ("set the vase on the bookcase", ["Vase", "Shelf"]),
        ("store the soap in the sink cabinet", ["SoapBar", "Cabinet"]),
        ("put the salt on the top shelf", ["SaltShaker", "Shelf"]),
    ],
)
def test_furniture_part_names(text: str, classes: list[str]) -> None:
    assert [m.cls for m in find_mentions(text)] == classes


def test_receptacle_table() -> None:
    from egoagent.language.vocab import fits

    assert fits("HandTowel", "Cabinet") and not fits("Towel", "Cabinet")
    assert fits("Towel", "TowelHolder") and fits("Apple", "Fridge") and not fits("Sofa", "Fridge")
    assert fits("Apple", "Statue")  # a class the table does not list is not ruled out


@functools.lru_cache(maxsize=1)
def _generated() -> list:
    return generate(3000, 11)


def _some(examples: list, task: str, pattern: str) -> list:
    return [e for e in examples if e.task_type == task and re.search(pattern, e.text.lower())]


def test_generator_landmarks_are_not_destinations() -> None:
    ex = _generated()
    marked = [
        e
        for e in ex
        if re.search(r"\b(under|next to|left of|right of|beside|above|below) (the |a )?\w", e.text.lower())
        and e.roles[-1] == "other"
        and "parent" in e.roles
    ]
    assert len(marked) > 50
    for e in marked[:50]:
        ms = find_mentions(e.text)
        last_parent = max(i for i, r in enumerate(e.roles) if r == "parent")
        assert ms[last_parent].cls in RECEPTACLES


def test_generator_movable_receptacle_constructions() -> None:
    ex = _generated()
    task = "pick_and_place_with_movable_recep"
    holding = _some(ex, task, r"\b(holding|containing|with|filled with)\b")
    assert len(holding) > 40
    # "a pot holding an egg": the container named first is the movable receptacle, the thing inside the object
    first = [e for e in holding if e.roles[0] == "mrecep" and e.roles[1] == "object"]
    assert len(first) > 20
    assert _some(ex, task, r"^(using|with) ")


@pytest.mark.parametrize(
    ("task", "pattern"),
    [
        ("pick_heat_then_place_in_recep", r"\b(warm \w+ up|heat \w+ up|make \w+ hot|warm it up)\b"),
        ("pick_cool_then_place_in_recep", r"\b(make \w+ cold|get \w+ cold|chill \w+|cool \w+ down)\b"),
        ("pick_clean_then_place_in_recep", r"\b(rinse \w+ off|give \w+( \w+)? a rinse|run \w+ under)\b"),
        ("look_at_obj_in_light", r"\b(in hand|turn the \w+ on|by (the )?lamp ?light|under the light)\b"),
    ],
)
def test_generator_verb_and_adjective_cues(task: str, pattern: str) -> None:
    assert len(_some(_generated(), task, pattern)) >= 3


def test_landmark_feature() -> None:
    from egoagent.language.model import mention_features

    text = "put the soap in the cabinet under the sink"
    f = mention_features(text, find_mentions(text))
    assert list(f[:, -8]) == [0.0, 0.0, 1.0]  # only the sink is a landmark
    text = "place a pot holding an egg in the fridge"
    f = mention_features(text, find_mentions(text))
    assert list(f[:, -7]) == [0.0, 1.0, 0.0]  # the egg is inside the pot


def test_state_said_by_using_the_appliance() -> None:
    from egoagent.language.model import STATE_WORDS

    def said(text: str) -> set[str]:
        return {k for k, r in STATE_WORDS.items() if r.search(text)}

    assert said("microwave the potato and rinse it") == {"heat", "clean"}
    assert said("leave the egg in the fridge for a while, then run it under the tap") == {"cool", "clean"}
    assert said("put the mug in the microwave") == set()  # a destination, not a change


def test_names_built_on_state_words_are_not_state_words() -> None:
    from egoagent.language.model import STATE_WORDS

    for text in (
        "the refrigerator",
        "a washcloth",
        "the freezer",
        "the glass cleaner",
        "the toaster",
        "the cooktop",
    ):
        assert not any(r.search(text) for r in STATE_WORDS.values()), text
    assert STATE_WORDS["cool"].search("refrigerate it") and STATE_WORDS["clean"].search("scrubbed")


@pytest.mark.parametrize(
    ("text", "cls"),
    [
        # colour, material and shape words inside a name are passed over (at most two)
        ("the small black table", "SideTable"),
        ("a large stainless steel spoon", "Ladle"),
        ("the tall white lamp", "FloorLamp"),
        # a material that is also a name, right before another name, is what that thing is made of
        ("a chilled glass bowl", "Bowl"),
        ("the paper plate", "Plate"),
        # but a name of its own stays whole
        ("a glass bottle", "Glassbottle"),
        ("the metal rack", "Cart"),
    ],
)
def test_modifiers_and_materials_in_names(text: str, cls: str) -> None:
    ms = find_mentions(text)
    assert len(ms) == 1 and ms[0].cls == cls


def test_a_modifier_is_passed_over_only_inside_a_name() -> None:
    # "small" names nothing alone: the colour after it does not glue it to a later, unrelated name
    assert [m.cls for m in find_mentions("a small red apple on the table")] == ["Apple", "DiningTable"]
