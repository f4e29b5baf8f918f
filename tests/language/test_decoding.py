"""The parser's decoding rules, on crafted head outputs (no model is loaded): what the text says constrains which
reading wins, whatever the heads make of it."""

from __future__ import annotations

import numpy as np

from egoagent.language import parser as P
from egoagent.language.config import LanguageConfig
from egoagent.language.generate import PARSED_TYPES, ROLES
from egoagent.language.model import Heads
from egoagent.language.vocab import find_mentions


def _decide(text: str, types: dict[str, float], roles: list[str]) -> P.ParseResult:
    ms = find_mentions(text)
    assert len(ms) == len(roles), [m.text for m in ms]
    p_type = np.full(len(PARSED_TYPES), 1e-4)
    for t, p in types.items():
        p_type[PARSED_TYPES.index(t)] = p
    p_role = np.full((len(ms), len(ROLES)), 0.01)
    for i, r in enumerate(roles):
        p_role[i, ROLES.index(r)] = 0.95
    parser = P.Parser(None, Heads(len(PARSED_TYPES), len(ROLES)), LanguageConfig())  # type: ignore[arg-type]
    return parser._decide(text, ms, p_type / p_type.sum(), 0.1, p_role)


def test_types_the_text_rules_out_are_passed_over_not_refused() -> None:
    # the heads' five likeliest types all need a change or a light the text does not speak of
    types = {
        "pick_heat_then_place_in_recep": 0.3,
        "pick_clean_and_heat_then_place_in_recep": 0.2,
        "pick_clean_then_place_in_recep": 0.2,
        "pick_heat_and_cool_then_place_in_recep": 0.15,
        "look_at_obj_in_light": 0.1,
        "pick_and_place_simple": 0.03,
    }
    r = _decide("Cut the potato and put a piece in the garbage can.", types, ["object", "parent"])
    assert r.task_type == "pick_and_place_simple" and r.params.parent_target == "GarbageCan"


def test_a_task_does_not_end_in_its_own_appliance() -> None:
    # the heads lean to heating, but the thing ends in the microwave after a stop in the fridge: it is cooled
    r = _decide(
        "Take the mug out of the microwave, put it in the fridge, then back in the microwave.",
        {"pick_heat_then_place_in_recep": 0.6, "pick_cool_then_place_in_recep": 0.4},
        ["other", "object", "other", "parent"],
    )
    assert r.task_type == "pick_cool_then_place_in_recep" and r.params.parent_target == "Microwave"


def test_a_change_the_text_says_outweighs_the_plain_placing() -> None:
    r = _decide(
        "Put a wet sponge in the bathtub.",
        {"pick_and_place_simple": 0.55, "pick_clean_then_place_in_recep": 0.45},
        ["object", "parent"],
    )
    assert r.task_type == "pick_clean_then_place_in_recep"


def test_state_words_with_a_slip_still_say_the_change() -> None:
    # typos: a letter swapped, dropped or added in a verb of the change
    assert P.changes_said("put the rinesd mug away")["clean"]
    assert P.changes_said("cihll the apple")["cool"]
    assert P.changes_said("the heatd potato")["heat"]
    # but a real word a slip away ("clear") is that word, and a slip between two changes says neither
    assert not any(P.changes_said("a clear glass").values())


def test_the_change_said_by_using_the_appliance() -> None:
    text = "Microwave the egg and put it on the counter."
    unnamed = text.lower().replace("microwave", " " * 9)
    assert P.changes_said(unnamed, text.lower())["heat"]


def test_two_different_things_joined_by_and_are_both_moved() -> None:
    # the heads lean to moving one thing, but the text joins two different things by "and" to one place
    r = _decide(
        "Place a book and a tissue box on the shelf.",
        {"pick_and_place_simple": 0.78, "pick_two_obj_and_place": 0.16, "pick_two_diff_obj_and_place": 0.06},
        ["object", "object2", "parent"],
    )
    assert r.task_type == "pick_two_diff_obj_and_place"
    assert {r.params.object_target, r.params.object2_target} == {"Book", "TissueBox"}


def test_a_knife_joined_to_a_thing_the_text_cuts_is_no_second_thing() -> None:
    r = _decide(
        "Cut the bread, then carry a knife and a slice of bread to the counter.",
        {"pick_and_place_simple": 0.7, "pick_two_diff_obj_and_place": 0.3},
        ["object", "other", "object", "parent"],
    )
    assert r.task_type == "pick_and_place_simple"


def test_how_common_a_class_is_does_not_overrule_a_name() -> None:
    # mugs are in more of ALFRED's rooms than cups, but "cup" still reads as a cup when nothing else named says
    # otherwise (the rooms' frequencies only rank the alternatives)
    r = _decide("Heat a cup.", {"pick_heat_then_place_in_recep": 1.0}, ["object"])
    assert r.params.object_target == "Cup"
    assert any(a.params.object_target == "Mug" for a in r.alternatives)


def test_each_goal_is_read_once_best_first() -> None:
    # "the light of the lamp" names the lamp twice, and each name may be a desk or a floor lamp: the same goal is
    # read by several paths; each distinct goal comes once, at its best score, so the alternatives (the agent's
    # goal hypotheses) are all different goals
    r = _decide(
        "Look at the book on the table by the light of the lamp.",
        {"look_at_obj_in_light": 0.9, "pick_and_place_simple": 0.1},
        ["object", "other", "toggle", "toggle"],
    )
    goals = [(r.task_type, r.params), *((a.task_type, a.params) for a in r.alternatives)]
    assert len(goals) == len(set(goals)) >= 2
    confs = [r.confidence, *(a.confidence for a in r.alternatives)]
    assert confs == sorted(confs, reverse=True)
