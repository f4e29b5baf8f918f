"""Names the lexicon lacks, matched to classes by their glosses, and the wider set of readings kept as hypotheses
(the sentences are written for these tests)."""

from __future__ import annotations

import pytest

from egoagent.language.hypotheses import GoalHypotheses
from egoagent.language.parser import Parser, load_parser
from egoagent.language.unknown_names import noun_phrases
from egoagent.language.vocab import find_mentions

pytestmark = pytest.mark.slow  # loads MiniLM


@pytest.fixture(scope="module")
def parser() -> Parser:
    return load_parser()


def _phrases(text: str) -> list[str]:
    return [text[a:b] for a, b in noun_phrases(text, find_mentions(text))]


def test_the_noun_phrases_no_known_name_covers() -> None:
    assert _phrases("Put the fruit in the fridge.") == ["fruit"]
    assert _phrases("Grab the watering pail, then walk to the desk.") == ["watering pail"]
    assert _phrases("Pick up the thing you drink from and put it in the sink") == ["thing you drink from"]
    # a known name, a place in the room, a piece, a state or a part is no unknown name
    assert _phrases("Put the small red apple on the left side of the table.") == []
    assert _phrases("Put the heated slice in the corner of the room.") == []
    assert _phrases("Set the mug by the handle of the fridge.") == []


@pytest.mark.parametrize(
    ("phrase", "cls"),
    [("fruit", "Apple"), ("timepiece", "Watch"), ("watering pail", "WateringCan"), ("handset", "CellPhone")],
)
def test_a_phrase_is_matched_to_the_class_it_describes(parser: Parser, phrase: str, cls: str) -> None:
    assert parser.unknown is not None
    hits = parser.unknown.classes_of(phrase)
    assert hits and hits[0][0] == cls


@pytest.mark.parametrize("phrase", ["window", "television", "painting", "floor"])
def test_what_no_task_names_matches_no_class(parser: Parser, phrase: str) -> None:
    assert parser.unknown is not None and parser.unknown.classes_of(phrase) == ()


def test_a_name_the_lexicon_lacks_is_read_as_its_class(parser: Parser) -> None:
    r = parser.parse("Move the watering pail to the shelf.")
    assert (r.params.object_target, r.params.parent_target) == ("WateringCan", "Shelf")
    r = parser.parse("Put the timepiece on the desk.")
    assert (r.params.object_target, r.params.parent_target) == ("Watch", "Desk")


def test_an_unknown_phrase_alone_is_still_refused(parser: Parser) -> None:
    from egoagent.errors import UserError

    with pytest.raises(UserError, match="names no object"):
        parser.parse("sing me a song about the timepiece")


def test_a_class_like_the_one_named_is_kept_for_perception(parser: Parser) -> None:
    # "the sofa" where the room has only an armchair: the reading with the armchair is a hypothesis the agent can
    # revise to once it has seen the armchair and no sofa
    r = parser.parse("Put the pillow on the sofa.")
    assert r.params.parent_target == "Sofa"
    assert any(h.params.parent_target == "ArmChair" for h in r.hypotheses)
    h = GoalHypotheses.from_parse(r)
    rev = h.revise({"Pillow", "ArmChair", "Bed", "Dresser"})
    assert rev is not None and h.current.params.parent_target == "ArmChair"
    assert h.current.params.object_target == "Pillow"


def test_sliced_or_whole_is_kept_when_the_text_is_unsure(parser: Parser) -> None:
    r = parser.parse("Put a tomato in the fridge.")
    assert {r.params.object_sliced} | {h.params.object_sliced for h in r.hypotheses} == {True, False}


def test_the_next_ways_of_filling_the_roles_are_readings(parser: Parser) -> None:
    # which of two named things is moved: the other assignment is a reading too
    r = parser.parse("Put the book and the pen on the desk.")
    objects = {r.params.object_target} | {h.params.object_target for h in r.hypotheses}
    assert {"Book", "Pen"} <= objects
