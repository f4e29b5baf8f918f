"""BabyAI's skills refuse with what they lack, and the domain answers with what to explore or learn for it: staged
mental states, one per refusal kind, then small levels end to end (KeyCorridorS3R1's one-cell rooms, where no
cell is out of the way to put the key down; MiniBossLevel 18, where a ball blocks the only way to the cells
beside it)."""

from __future__ import annotations

import pytest

from egoagent.agent.domain import (
    BLOCKED_APPROACH,
    NEEDS_FREE_CELL_NEAR,
    NO_KNOWN_PATH,
    NOT_IN_VIEW,
    SkillRefusal,
)
from egoagent.agent.episode import run_episode
from egoagent.agent.trace import validation_errors
from egoagent.config import load_config
from egoagent.domains.babyai.domain import BabyAIDomain
from egoagent.domains.babyai.env import make_task
from egoagent.domains.babyai.problem import BuiltProblem
from egoagent.domains.babyai.skills import expand
from egoagent.domains.babyai.state import DROP, MentalState, Thing
from egoagent.planning.api import ProblemSpec

KINDS = {"b": "ball", "k": "key", "x": "box"}


def staged(rows: list[str], held: str | None = None) -> tuple[MentalState, BuiltProblem]:
    """A mental state drawn as ``render`` draws one: # wall, . floor, d D closed and open door, b k x ball key box, a space an
    unseen cell, > v < ^ the agent (on floor). Things are named <colour>_<type>_<n> in reading order (all grey)."""
    ms = MentalState()
    bp = BuiltProblem(ProblemSpec("t", {}, set(), "(handEmpty)"))
    for y, row in enumerate(rows):
        for x, ch in enumerate(row):
            c = (x, y)
            if ch == " ":
                continue
            if ch in ">v<^":
                ms.pos, ms.dir = c, ">v<^".index(ch)
                ch = "."
            kind = {"#": "wall", ".": "empty", "d": "door", "D": "door"}.get(ch) or KINDS[ch]
            ms.cells[c] = kind
            if kind in ("door", *KINDS.values()):
                t = ms._new(kind, "grey", c, from_box=False)
                t.state = {"d": "closed", "D": "open"}.get(ch, "")
                bp.things[t.id] = t
    if held is not None:
        t = Thing(held, held.split("_")[1], held.split("_")[0], None, (0, 0))
        ms.things[held], ms.held = t, held
        bp.things[held] = t
    return ms, bp


def refusal(step: tuple[str, ...], ms: MentalState, bp: BuiltProblem) -> SkillRefusal:
    with pytest.raises(SkillRefusal) as e:
        list(expand(step, bp, ms))
    return e.value


# A corridor one cell wide between two closed doors onto unseen cells: each free cell is beside a door.
CORRIDOR = [
    " ##### ",
    " d.>.d ",
    " ##### ",
]
# One-cell rooms off a corridor, all seen: each free cell stands beside a door or cuts the corridor in two.
ROOMS = [
    "#######",
    "#.#.#.#",
    "#D#D#D#",
    "#..>..#",
    "#######",
]


def test_a_drop_with_no_cell_out_of_the_way_asks_for_a_free_cell_and_explores_the_frontier_first() -> None:
    ms, bp = staged(CORRIDOR, held="grey_key_1")
    r = refusal(("drop", "grey_key_1", "r0"), ms, bp)
    assert (r.kind, r.about) == (NEEDS_FREE_CELL_NEAR, None)
    answer = BabyAIDomain().on_refusal(ms, None, r, bp, frozenset())
    assert {a.name for a in answer.anchors} <= {"door_1", "door_2"} and answer.anchors
    assert not ms.loose_drop


def test_with_nothing_left_to_explore_a_drop_learns_the_looser_choice_and_then_drops() -> None:
    ms, bp = staged(ROOMS, held="grey_key_1")
    r = refusal(("drop", "grey_key_1", "r0"), ms, bp)
    answer = BabyAIDomain().on_refusal(ms, None, r, bp, frozenset())
    assert answer.anchors == () and answer.learned and ms.loose_drop
    acts = list(expand(("drop", "grey_key_1", "r0"), bp, ms))
    assert acts[-1].index == DROP  # into a one-cell room, from its door: the corridor stays whole
    # asked again with nothing new: nothing is left to try
    assert not BabyAIDomain().on_refusal(ms, None, r, bp, frozenset()).learned


def test_a_put_next_with_no_known_free_cell_beside_the_thing_explores_near_it() -> None:
    ms, bp = staged(
        [
            "#########",
            "#>..#b   ",
            "#...d    ",
            "#########",
        ],
        held="grey_key_9",
    )
    r = refusal(("putNext", "grey_key_9", "grey_ball_1", "r0"), ms, bp)
    assert (r.kind, r.about) == (NEEDS_FREE_CELL_NEAR, "grey_ball_1")
    answer = BabyAIDomain().on_refusal(ms, None, r, bp, frozenset())
    assert [a.name for a in answer.anchors] == ["door_1"]  # the door onto the ball's unseen side


def test_a_pick_up_with_no_known_path_explores_toward_the_thing() -> None:
    ms, bp = staged(
        [
            "#######",
            "#>.   #",
            "#..  b#",
            "#######",
        ]
    )
    r = refusal(("pickup", "grey_ball_1", "r0"), ms, bp)
    assert (r.kind, r.about) == (NO_KNOWN_PATH, "grey_ball_1")
    answer = BabyAIDomain().on_refusal(ms, None, r, bp, frozenset())
    assert answer.anchors and answer.anchors[0].kind == "location"


def test_reaching_a_door_with_no_known_path_explores_toward_it() -> None:
    ms, bp = staged(
        [
            "#######",
            "#>.  d#",
            "#######",
        ]
    )
    r = refusal(("openDoor", "door_1", "r0"), ms, bp)
    assert (r.kind, r.about) == (NO_KNOWN_PATH, "door_1")
    assert BabyAIDomain().on_refusal(ms, None, r, bp, frozenset()).anchors


def test_a_thing_walled_in_is_a_blocked_approach_and_with_everything_seen_nothing_is_left_to_try() -> None:
    ms, bp = staged(
        [
            "#######",
            "#>.#b##",
            "#..####",
            "#######",
        ]
    )
    r = refusal(("pickup", "grey_ball_1", "r0"), ms, bp)
    assert (r.kind, r.about) == (BLOCKED_APPROACH, "grey_ball_1")
    answer = BabyAIDomain().on_refusal(ms, None, r, bp, frozenset())
    assert answer.anchors == () and not answer.learned


def test_a_thing_carried_off_is_not_in_view() -> None:
    ms, bp = staged(["#####", "#>.b#", "#####"])
    bp.things["grey_ball_1"].pos = None
    r = refusal(("pickup", "grey_ball_1", "r0"), ms, bp)
    assert (r.kind, r.about) == (NOT_IN_VIEW, "grey_ball_1")


def episode(level: str, seed: int) -> dict:
    doc = run_episode(make_task(level, seed), load_config(None, ["env.name=babyai"]))
    assert validation_errors(doc) == []
    return doc


@pytest.mark.parametrize("seed", [0, 1])
def test_one_cell_rooms_the_key_is_put_down_where_it_cuts_nothing_off(seed: int) -> None:
    """KeyCorridorS3R1: the key must be put down to pick up the ball behind the door it unlocked; no cell of the
    corridor of one-cell rooms is out of the way (before: the same plan three times, failure mode other)."""
    doc = episode("KeyCorridorS3R1", seed)
    r = doc["result"]
    assert r["success"], r["reason"]
    assert any(x["kind"] == NEEDS_FREE_CELL_NEAR and x["learned"] for x in r["refusals"])


@pytest.mark.slow
def test_a_ball_blocking_the_only_way_beside_it_ends_as_skill_refused_naming_it() -> None:
    """MiniBossLevel 18: everything is seen, and the only way to the cells beside grey_ball_1 runs through it."""
    r = episode("MiniBossLevel", 18)["result"]
    assert not r["success"]
    assert r["failure_mode"] == "skill_refused"
    assert "a cell next to grey_ball_1" in r["reason"]
