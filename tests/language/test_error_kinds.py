"""One test per kind of error the parser was changed to address, on sentences written for these tests.

Each kind is general (how people write, or a fact of ALFRED's world), never a sentence of the evaluation data.
"""

from __future__ import annotations

import pytest

from egoagent.language.parser import Parser, load_parser

pytestmark = pytest.mark.slow  # loads MiniLM (a few seconds)

_S = "pick_and_place_simple"
_M = "pick_and_place_with_movable_recep"
_L = "look_at_obj_in_light"


@pytest.fixture(scope="module")
def parser() -> Parser:
    return load_parser()


def _read(parser: Parser, text: str) -> tuple[str, dict]:
    r = parser.parse(text)
    return r.task_type, r.to_json()["pddl_params"]


@pytest.mark.parametrize(
    ("text", "task_type", "named"),
    [
        # a step the task type implies is left out: the place ("rinse the spatula") or the thing ("turn on the lamp")
        ("Rinse the spatula.", "pick_clean_then_place_in_recep", {"object_target": "Spatula"}),
        ("Give the potato a quick warm-up.", "pick_heat_then_place_in_recep", {"object_target": "Potato"}),
        ("Switch on the floor lamp.", _L, {"toggle_target": "FloorLamp"}),
        ("Hold a pillow up to the light.", _L, {"object_target": "Pillow"}),
    ],
)
def test_an_unnamed_role_is_filled_not_refused(
    parser: Parser, text: str, task_type: str, named: dict
) -> None:
    got_type, p = _read(parser, text)
    assert got_type == task_type and {k: p[k] for k in named} == named
    filled = ("toggle_target", "object_target") if task_type == _L else ("object_target", "parent_target")
    assert all(p[k] for k in filled)


def test_an_unnamed_place_fits_the_object(parser: Parser) -> None:
    _, p = _read(parser, "Chill the wine bottle.")
    assert p["parent_target"] not in (
        None,
        "Fridge",
        "Bowl",
        "Cup",
    )  # not the appliance, not a small container


@pytest.mark.parametrize(
    ("text", "obj"),
    [
        # a generic container named by its content: the content says the class
        ("Put a bottle of lotion on the dresser.", "SoapBottle"),
        ("Set two bottles of glass cleaner on the shelf.", "SprayBottle"),
        ("Put the bottle of wine in the cabinet.", "WineBottle"),
    ],
)
def test_a_container_named_by_its_content(parser: Parser, text: str, obj: str) -> None:
    assert _read(parser, text)[1]["object_target"] == obj


@pytest.mark.parametrize(
    ("text", "obj"),
    [
        # a knife named beside a sliceable thing the text cuts is the tool, not the thing moved
        ("Carry a knife and a slice of bread to the counter.", "Bread"),
        ("Cut the potato with the knife and put a piece in the garbage can.", "Potato"),
    ],
)
def test_the_knife_is_the_tool_when_something_is_cut(parser: Parser, text: str, obj: str) -> None:
    _, p = _read(parser, text)
    assert p["object_target"] == obj and p["object_sliced"]


@pytest.mark.parametrize(
    ("text", "parent"),
    [
        # "under the sink" as a destination is the cabinet below it
        ("Store the sponge under the kitchen sink.", "Cabinet"),
        ("Put the spray bottle underneath the sink.", "Cabinet"),
        # "the drawer of the desk": the second name only says which drawer
        ("Put the pen in the top drawer of the dresser.", "Drawer"),
        ("Place a book on the bottom shelf of the side table.", "Shelf"),
        # names of small and low tables
        ("Put the key on the little table.", "SideTable"),
        ("Set the vase on the centre table.", "CoffeeTable"),
    ],
)
def test_which_place_is_meant(parser: Parser, text: str, parent: str) -> None:
    assert _read(parser, text)[1]["parent_target"] == parent


@pytest.mark.parametrize(
    ("text", "obj", "mrecep", "parent"),
    [
        # "<thing> in a <container> on the <place>": the container is a stop on the way and carries the thing
        ("Set a fork on a plate on the counter.", "Fork", "Plate", "CounterTop"),
        ("Put a slice of apple in a bowl in the microwave.", "Apple", "Bowl", "Microwave"),
        # "<thing> and <container>" taken to one place
        ("Bring a pencil and a mug to the desk.", "Pencil", "Mug", "Desk"),
        ("Put a bowl and a key on the coffee table.", "KeyChain", "Bowl", "CoffeeTable"),
    ],
)
def test_a_container_on_the_way_carries_the_thing(
    parser: Parser, text: str, obj: str | None, mrecep: str, parent: str
) -> None:
    got_type, p = _read(parser, text)
    assert got_type == _M and (p["mrecep_target"], p["parent_target"]) == (mrecep, parent)
    assert obj is None or p["object_target"] == obj


@pytest.mark.parametrize(
    ("text", "obj", "obj2"),
    [
        # a reading that leaves out a second, different thing to move counts less than the one that moves both
        ("Set a candle and a watch on the dresser.", "Candle", "Watch"),
        # (known gap: "a pen and a cell phone" is still read as one object, the role head calling the pen a tool)
    ],
)
def test_two_different_things_are_both_moved(parser: Parser, text: str, obj: str, obj2: str) -> None:
    got_type, p = _read(parser, text)
    assert got_type == "pick_two_diff_obj_and_place" and {p["object_target"], p.get("object2_target")} == {
        obj,
        obj2,
    }


@pytest.mark.parametrize(
    ("text", "role", "cls"),
    [
        # colour, material and shape words inside a name do not hide it: "small [wooden] table", "large [steel] spoon"
        ("Put the candle on the small wooden table.", "parent_target", "SideTable"),
        ("Rinse the large steel spoon and leave it on the counter.", "object_target", "Ladle"),
        ("Examine the book under the tall black lamp.", "toggle_target", "FloorLamp"),
    ],
)
def test_modifiers_inside_a_name(parser: Parser, text: str, role: str, cls: str) -> None:
    assert _read(parser, text)[1][role] == cls


@pytest.mark.parametrize(
    ("text", "role", "cls"),
    [
        # everyday names of ALFRED's classes: a wine glass is a glass to drink from, a stool a low seat
        ("Warm the wine glass and put it in the cabinet.", "object_target", "Cup"),
        ("Put the newsletter in the drawer.", "object_target", "Newspaper"),
        ("Wash the green vegetable and put it on the counter.", "object_target", "Lettuce"),
        ("Put the remote on the stool.", "parent_target", "Ottoman"),
    ],
)
def test_everyday_names(parser: Parser, text: str, role: str, cls: str) -> None:
    assert _read(parser, text)[1][role] == cls


def test_ice_cream_is_no_cooling_word(parser: Parser) -> None:
    # a cue word inside a compound name ("ice cream scoop") does not say the state change
    got_type, p = _read(parser, "Put a rinsed ice cream scoop in the drawer.")
    assert got_type == "pick_clean_then_place_in_recep" and p["object_target"] == "Ladle"


@pytest.mark.parametrize(
    "text",
    [
        # an ordinal that says which place is meant is not a count
        "Put the vase on the second shelf from the top.",
        "Place the watch in the second drawer.",
    ],
)
def test_an_ordinal_place_is_not_a_count(parser: Parser, text: str) -> None:
    assert _read(parser, text)[0] == _S


def test_the_way_told_as_stops_implies_the_change(parser: Parser) -> None:
    # the appliance is a stop on the way ("to the fridge, then to the table"): its change is the task
    got_type, p = _read(parser, "Take the mug to the fridge, then to the coffee table.")
    assert got_type == "pick_cool_then_place_in_recep" and p["parent_target"] == "CoffeeTable"


@pytest.mark.parametrize(
    ("text", "task_type", "obj"),
    [
        # the end state of a change said by an adjective the cue words lacked
        ("Set a polished bowl down on the shelf.", "pick_clean_then_place_in_recep", "Bowl"),
        ("Leave a spotless cup in the cabinet.", "pick_clean_then_place_in_recep", "Cup"),
        ("Put a reheated mug on the desk.", "pick_heat_then_place_in_recep", "Mug"),
        # the change said by the use of the appliance: the thing held under running water
        (
            "Hold the fork under running water, then drop it in a drawer.",
            "pick_clean_then_place_in_recep",
            "Fork",
        ),
    ],
)
def test_a_change_said_by_its_end_state_or_the_appliance(
    parser: Parser, text: str, task_type: str, obj: str
) -> None:
    got_type, p = _read(parser, text)
    assert (got_type, p["object_target"]) == (task_type, obj)


def test_a_name_built_on_a_state_word_says_no_change(parser: Parser) -> None:
    # "nail polish" is a thing, not a polishing
    got_type, _ = _read(parser, "Put the nail polish bottle on the dresser.")
    assert got_type == _S


@pytest.mark.parametrize(
    ("text", "task_type", "obj"),
    [
        # the appliance left again ("... and take it out") is a stop where the change is made, not the place
        ("Set a cup in the fridge and take it out again.", "pick_cool_then_place_in_recep", "Cup"),
        ("Put a potato in the microwave, then take it back out.", "pick_heat_then_place_in_recep", "Potato"),
    ],
)
def test_an_appliance_left_again_is_a_stop(parser: Parser, text: str, task_type: str, obj: str) -> None:
    got_type, p = _read(parser, text)
    assert (got_type, p["object_target"]) == (task_type, obj)
    own = "Fridge" if task_type == "pick_cool_then_place_in_recep" else "Microwave"
    assert p["parent_target"] not in (own, None)


@pytest.mark.parametrize(
    "text", ["Move a section of apple to the counter.", "Put a portion of lettuce in the garbage can."]
)
def test_words_for_a_piece_say_sliced(parser: Parser, text: str) -> None:
    _, p = _read(parser, text)
    assert p["object_sliced"] is True


def test_a_name_the_role_head_rules_out_leaves_the_role_unnamed(parser: Parser) -> None:
    # a task type's only fitting name all but ruled out of its role is left out, not forced in: the reading is not
    # one of many that score next to nothing (a clean mug once came out as a container task in a fridge)
    r = parser.parse("Put a washed mug under the sink faucet's handle.")
    assert r.task_type == "pick_clean_then_place_in_recep" and r.params.object_target == "Mug"
    assert r.confidence > 1e-4


@pytest.mark.parametrize(
    ("text", "task_type", "obj", "parent"),
    [
        # where the thing came from is where it goes back to
        (
            "Grab a plate from the shelf, rinse it and put it back.",
            "pick_clean_then_place_in_recep",
            "Plate",
            "Shelf",
        ),
        (
            "Take the egg out of the fridge, warm it and place it back.",
            "pick_heat_then_place_in_recep",
            "Egg",
            "Fridge",
        ),
        # a mug set under the coffee maker is put in the machine
        (
            "Set a rinsed mug beneath the coffee maker.",
            "pick_clean_then_place_in_recep",
            "Mug",
            "CoffeeMachine",
        ),
    ],
)
def test_a_place_said_by_its_source_or_by_under_the_machine(
    parser: Parser, text: str, task_type: str, obj: str, parent: str
) -> None:
    got_type, p = _read(parser, text)
    assert (got_type, p["object_target"], p["parent_target"]) == (task_type, obj, parent)
