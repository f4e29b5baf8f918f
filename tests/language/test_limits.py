"""Parsing is linear in the text: a description over the length limit is refused before any work is done on it,
and the search over readings fills each role from a bounded number of names however many the text has.

No test here is timed: the refusal is checked with an encoder that fails if it is ever used, and the search is
checked by counting the readings it scores.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from egoagent.errors import UserError
from egoagent.language import parser as P
from egoagent.language.config import LanguageConfig
from egoagent.language.generate import PARSED_TYPES, ROLES
from egoagent.language.model import Heads, mention_features
from egoagent.language.vocab import find_mentions


class _NoEncoder:
    """An encoder that must not be reached."""

    def features(self, *a: object, **k: object) -> None:
        raise AssertionError("the encoder ran on a description that should have been refused")


def _parser() -> P.Parser:
    return P.Parser(_NoEncoder(), Heads(len(PARSED_TYPES), len(ROLES)), LanguageConfig())  # type: ignore[arg-type]


def test_a_4000_character_description_is_refused_before_encoding() -> None:
    text = ("Put the mug from the counter in the sink next to the apple. " * 70)[:4000]
    with pytest.raises(UserError, match=f"4000 characters long, over the limit of {P.MAX_CHARS}") as e:
        _parser().parse(text)
    assert "\n" not in str(e.value)


def test_empty_and_blank_descriptions_are_refused() -> None:
    for text in ("", "   \n"):
        with pytest.raises(UserError, match="empty"):
            _parser().parse(text)


def test_the_limit_is_in_the_cli(capsys: pytest.CaptureFixture[str]) -> None:
    from egoagent.cli import main

    assert main(["parse", "x" * (P.MAX_CHARS + 1)]) == 2
    err = capsys.readouterr().err.strip()
    assert "over the limit" in err and len(err.splitlines()) == 1


def _count_scored(n_names: int, monkeypatch: pytest.MonkeyPatch) -> int:
    """How many assignments of names to roles the search scores for a text naming ``3 * n_names`` things."""
    text = " and ".join(["the pencil in the mug on the desk by the fridge"] * n_names)
    ms = find_mentions(text)
    calls = 0
    real = itertools.product

    def counting_product(*pools: object) -> object:
        nonlocal calls
        for combo in real(*pools):  # type: ignore[call-overload]
            calls += 1
            yield combo

    monkeypatch.setattr(P.itertools, "product", counting_product)
    p_role = np.random.default_rng(0).random((len(ms), len(ROLES)))
    for task in ("pick_and_place_simple", "pick_and_place_with_movable_recep", "pick_two_diff_obj_and_place"):
        assert P.Parser._assignments(task, ms, p_role)
    monkeypatch.undo()
    return calls


def test_reading_search_does_not_grow_with_the_names(monkeypatch: pytest.MonkeyPatch) -> None:
    few, many = _count_scored(8, monkeypatch), _count_scored(60, monkeypatch)
    bound = P._ROLE_CANDIDATES**2 + 2 * P._ROLE_CANDIDATES**3  # two roles, then three roles twice
    assert few == many == bound  # the same bounded search with 32 names and with 240


def test_name_features_look_back_a_bounded_window() -> None:
    # a state verb far before a name still counts (found once for the text), and the features agree with a short text
    short = "heat the apple and put it in the fridge"
    long = "heat " + "very " * 150 + "the apple and put it in the fridge"
    a = mention_features(short, find_mentions(short))
    b = mention_features(long, find_mentions(long))
    assert a.shape == b.shape and np.allclose(a[:, 10:], b[:, 10:])
