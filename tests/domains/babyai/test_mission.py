"""BabyAI's mission grammar: every construction, the order of stages, errors outside the grammar, and every mission
the 19 levels generate over many seeds."""

from __future__ import annotations

import contextlib
import io

import gymnasium as gym
import minigrid  # noqa: F401 - registers the BabyAI levels
import pytest

from egoagent.domains.babyai.env import LEVELS
from egoagent.domains.babyai.mission import Clause, ObjDesc, parse_mission
from egoagent.errors import UserError


def one(text: str) -> Clause:
    m = parse_mission(text)
    assert len(m.stages) == 1 and len(m.stages[0]) == 1
    return m.stages[0][0]


def test_the_four_actions():
    assert one("go to the red ball") == Clause("goto", ObjDesc("ball", "red", None, True))
    assert one("pick up a key") == Clause("pickup", ObjDesc("key", None, None, False))
    assert one("open the purple door") == Clause("open", ObjDesc("door", "purple", None, True))
    assert one("put the blue box next to a grey door") == Clause(
        "putnext", ObjDesc("box", "blue", None, True), ObjDesc("door", "grey", None, False)
    )


@pytest.mark.parametrize(
    "words,loc",
    [
        ("in front of you", "front"),
        ("behind you", "behind"),
        ("on your left", "left"),
        ("on your right", "right"),
    ],
)
def test_location_words(words, loc):
    c = one(f"pick up the yellow key {words}")
    assert c.obj == ObjDesc("key", "yellow", loc, True)
    c = one(f"put a ball {words} next to the box {words}")
    assert c.obj.loc == loc and c.fixed is not None and c.fixed.loc == loc


@pytest.mark.parametrize("colour", ["red", "green", "blue", "purple", "yellow", "grey"])
def test_every_colour(colour):
    assert one(f"go to a {colour} box").obj.color == colour


def test_object_of_any_type():
    assert one("go to the green object").obj == ObjDesc(None, "green", None, True)


def test_and_is_one_stage_in_any_order():
    m = parse_mission("go to the red door and pick up a ball")
    assert [[c.kind for c in st] for st in m.stages] == [["goto", "pickup"]]


def test_then_keeps_the_order_and_after_reverses_it():
    m = parse_mission("open a door, then pick up the key")
    assert [[c.kind for c in st] for st in m.stages] == [["open"], ["pickup"]]
    m = parse_mission("open a door after you pick up the key")
    assert [[c.kind for c in st] for st in m.stages] == [["pickup"], ["open"]]


def test_sequences_of_conjunctions():
    m = parse_mission("go to a key and open the red door, then put the ball next to a box and go to a door")
    assert [[c.kind for c in st] for st in m.stages] == [["goto", "open"], ["putnext", "goto"]]
    m = parse_mission("pick up the ball after you go to the box and open a door on your left")
    assert [[c.kind for c in st] for st in m.stages] == [["goto", "open"], ["pickup"]]
    assert m.stages[0][1].obj.loc == "left"


@pytest.mark.parametrize(
    "text,why",
    [
        ("", "empty"),
        ("fly to the moon", "does not start"),
        ("go to the red dragon", "expected one of"),
        ("go to red ball", "starts with 'a' or 'the'"),
        ("pick up the door", "cannot be picked up"),
        ("open the red ball", "only doors"),
        ("put the ball on the box", "next to"),
        ("go to the ball in the corner", "unknown location"),
        ("go to a ball and go to a key and go to a box", "at most two"),
    ],
)
def test_outside_the_grammar_is_a_user_error(text, why):
    with pytest.raises(UserError) as e:
        parse_mission(text)
    assert why in str(e.value) and "outside BabyAI's grammar" in str(e.value)


def _text(m) -> str:
    return ", then ".join(" and ".join(c.text() for c in st) for st in m.stages)


@pytest.mark.slow
@pytest.mark.parametrize("level", LEVELS)
def test_every_generated_mission_parses(level):
    """40 seeds of each level: the parse reads back as the mission (after-you missions with their stages swapped)."""
    env = gym.make(f"BabyAI-{level}-v0")
    for seed in range(40):
        with contextlib.redirect_stdout(io.StringIO()):
            obs, _ = env.reset(seed=seed)
        text = obs["mission"]
        m = parse_mission(text)
        if " after you " in text:
            a, b = text.split(" after you ")
            assert _text(m) == f"{b}, then {a}"
        else:
            assert _text(m) == text
