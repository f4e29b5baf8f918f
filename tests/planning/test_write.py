"""The tarski writer: errors on bad problems, and the languages and texts it reuses between calls."""

from __future__ import annotations

import pytest

from egoagent.errors import UserError
from egoagent.planning import write
from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.explore import explore_problem
from egoagent.planning.pddl import Domain, load_domain, parse_domain
from egoagent.planning.write import write_pddl

from .conftest import fridge_exploration

TINY = """(define (domain tiny) (:requirements :strips :typing) (:types box - object)
  (:predicates ({pred} ?b - box))
  (:action touch :parameters (?b - box) :precondition (and) :effect ({pred} ?b)))"""


def _tiny(pred: str) -> Domain:
    return parse_domain(TINY.format(pred=pred))


def _objects(problem_text: str) -> str:
    return problem_text.split("(:objects", 1)[1].split("(:init", 1)[0]


@pytest.mark.parametrize(
    ("init", "goal", "message"),
    [
        ({("shiny", "b1")}, "(and)", "unknown predicate"),
        ({("open", "b9")}, "(and)", "unknown object"),
        ({("open", "b1", "b1")}, "(and)", "takes 1 arguments"),
        ({("open", "b1")}, "(shiny b1)", "unknown predicate"),
        ({("open", "b1")}, "(open b9)", "unknown object"),
    ],
)
def test_bad_problems_raise_user_errors(init: set[tuple[str, ...]], goal: str, message: str) -> None:
    with pytest.raises(UserError, match=message):
        write_pddl(_tiny("open"), "p", {"b1": "box"}, init, goal)


def test_unknown_type_and_ill_typed_atom_raise_user_errors() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    with pytest.raises(UserError, match="unknown PDDL type 'thing'"):
        write_pddl(d, "p", {"x": "thing"}, set(), "(and)", with_domain=False)
    with pytest.raises(UserError, match="loc_0 is a location, not a obj"):
        write_pddl(d, "p", {"loc_0": "location"}, {("pickupable", "loc_0")}, "(and)", with_domain=False)


def test_a_failed_call_leaves_no_constants_behind() -> None:
    d = _tiny("open")
    with pytest.raises(UserError):
        write_pddl(d, "p", {"b1": "box", "b2": "box"}, {("open", "b9")}, "(and)")
    sk = write._SKELETONS[write._skeleton_key(d)]
    assert sk.lang.constants() == [] and all(not s._domain for s in sk.sorts.values())
    assert "b2" not in write_pddl(d, "p", {"b3": "box"}, set(), "(and)")[1]


def test_domains_with_one_name_and_other_predicates_do_not_share_a_language() -> None:
    a, b = _tiny("open"), _tiny("closed")
    text_a = write_pddl(a, "p", {"b1": "box"}, {("open", "b1")}, "(and)")[0]
    text_b = write_pddl(b, "p", {"b1": "box"}, {("closed", "b1")}, "(and)")[0]
    assert "(open ?x1 - box)" in text_a and "closed" not in text_a
    assert "(closed ?x1 - box)" in text_b and "open" not in text_b
    with pytest.raises(UserError, match="unknown predicate"):
        write_pddl(b, "p", {"b1": "box"}, {("open", "b1")}, "(and)")


def test_a_domain_changed_after_a_call_gets_a_language_of_its_new_predicates() -> None:
    d = _tiny("open")
    write_pddl(d, "p", {"b1": "box"}, {("open", "b1")}, "(and)")
    d.predicates["shiny"] = [("?b", "box")]
    assert "(shiny b1)" in write_pddl(d, "p", {"b1": "box"}, {("shiny", "b1")}, "(and)")[1]


def test_a_problems_objects_do_not_leak_into_the_next_call() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    first = write_pddl(d, "p1", {"apple_7": "obj", "loc_0": "location"}, {("atLocation", "loc_0")}, "(and)")
    second = write_pddl(d, "p2", {"loc_0": "location"}, {("atLocation", "loc_0")}, "(and)")
    assert "apple_7" in _objects(first[1]) and "apple_7" not in second[0] + second[1]
    with pytest.raises(UserError, match="unknown object"):
        write_pddl(d, "p3", {"loc_0": "location"}, {("pickupable", "apple_7")}, "(and)", with_domain=False)


def test_reused_language_writes_the_text_of_a_fresh_one() -> None:
    d = load_domain(DEFAULT_DOMAIN)
    spec = fridge_exploration()
    ed, ep, _ = explore_problem(d, spec)
    write._SKELETONS.clear()
    cold = write_pddl(ed, ep.name, ep.objects, ep.init, ep.goal, base=d)
    warm = write_pddl(ed, ep.name, ep.objects, ep.init, ep.goal, base=d)
    assert cold == warm
    assert "loc_2 - location" in warm[0] and "loc_2" not in _objects(warm[1])


def test_a_language_in_use_is_not_shared() -> None:
    """A call made while another holds the domain's language (another thread) builds one of its own."""
    d = _tiny("open")
    with write._language(d, {"held": "box"}) as outer:
        text = write_pddl(d, "p", {"b1": "box"}, {("open", "b1")}, "(and)")[1]
        assert "held" not in text and [c.symbol for c in outer.lang.constants()] == ["held"]
    assert "held" not in write_pddl(d, "p", {"b1": "box"}, set(), "(and)")[1]


def test_an_action_written_before_is_checked_again_against_the_calls_constants() -> None:
    """An action's text is reused only where the constants it names exist with the same types."""
    text = TINY.format(pred="open").replace("(:action touch", "(:constants lid - box) (:action touch")
    with_lid = parse_domain(text.replace(":effect (open ?b)", ":effect (and (open ?b) (open lid))"))
    first = write_pddl(with_lid, "p", {"b1": "box"}, set(), "(and)")[0]
    assert "(open lid)" in first
    assert write_pddl(with_lid, "p", {"b2": "box"}, set(), "(and)")[0] == first
    without = with_lid.copy()
    without.constants.clear()
    with pytest.raises(UserError, match="unknown object or variable 'lid'"):
        write_pddl(without, "p", {"b1": "box"}, set(), "(and)")


_WRITE_ONE = """
import sys
from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.explore import explore_problem
from egoagent.planning.pddl import load_domain
from egoagent.planning.write import write_pddl
from tests.planning.conftest import fridge_exploration

spec = fridge_exploration()
domain, problem, _ = explore_problem(load_domain(DEFAULT_DOMAIN), spec)
sys.stdout.write(write_pddl(domain, problem.name, problem.objects, problem.init, problem.goal)[1])
"""


def test_the_problem_text_is_the_same_whatever_the_processs_hash_seed() -> None:
    """tarski keeps the initial state in sets, whose order Python's per-process hash seed decides; the text (and
    so the planner's choice among equally short plans) must not change from one process to the next."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    texts = {
        subprocess.run(
            [sys.executable, "-c", _WRITE_ONE],
            cwd=root,
            env={**os.environ, "PYTHONHASHSEED": seed, "PYTHONPATH": str(root)},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in ("1", "2", "3")
    }
    assert len(texts) == 1 and "(:init" in next(iter(texts))
