"""Relevance pruning for ALFRED problems: drop objects, receptacles and locations that cannot matter to the goal.

Fast Downward's translator grounds every (location, object, receptacle) triple it can reach, so its time grows with
objects that no plan for the goal touches. An object stays if the goal can be about it (its item type is a goal
constant, or the goal names it), if the hand holds it, if it holds a kept object, or if it is a tool the goal needs
(a slicer for isSliced, a movable receptacle for inReceptacleObject). A receptacle stays if the goal can be about
it, it holds a kept object, it is the appliance a goal condition needs (heater, cooler, cleaner), or it is where a
held object can be put. A location stays if the agent is there, it is an exploration anchor, or a kept receptacle
or object is there. The rest, and every atom that mentions them, are dropped. Only for the ALFRED domain (its
predicates); other domains pass through unchanged.

A goal that is not an existential conjunction (forall, or, imply, a negated compound) keeps more: every object of
a universally quantified variable's type unless the variable is guarded by its class (the body is true for any
object not of ``objectType``/``receptacleType`` C, as in "every egg ..."), and every receptacle that can take a kept
object when the goal negates where an object is (a goal such as "no apple in the sink" needs somewhere to put the
apple).
"""

from __future__ import annotations

import re
from collections import defaultdict

from egoagent.planning.api import Atom, ProblemSpec
from egoagent.planning.ground import is_conjunctive
from egoagent.planning.pddl import Domain, SExpr, parse_sexpr, typed_list

_TOKEN = re.compile(r"[^\s()]+")
_NEEDS = {"isHeated": "heater", "isCooled": "cooler", "isCleaned": "cleaner"}


def prune(domain: Domain, spec: ProblemSpec) -> ProblemSpec:
    """``spec`` without the objects that cannot matter to its goal (ALFRED domain only)."""
    if domain.name.lower() != "alfred":
        return spec
    goal_tokens = set(_TOKEN.findall(spec.goal)) if spec.explore is None else set()
    by_pred: defaultdict[str, list[Atom]] = defaultdict(list)
    for a in spec.init:
        by_pred[a[0]].append(a)
    held = {a[1] for a in by_pred.get("holds", [])}
    keep = {o for o in spec.objects if o in goal_tokens}
    for pred in ("objectType", "receptacleType"):
        keep |= {a[1] for a in by_pred.get(pred, []) if a[2] in goal_tokens}
    keep |= held
    if "isSliced" in goal_tokens:
        keep |= {a[1] for a in by_pred.get("slicer", [])}
    if "inReceptacleObject" in goal_tokens:
        keep |= {a[1] for a in by_pred.get("isReceptacleObject", [])}
    for cond, role in _NEEDS.items():
        if cond in goal_tokens:
            keep |= {a[1] for a in by_pred.get(role, [])}
    if held:  # somewhere to put down what is in hand
        keep |= {a[1] for a in by_pred.get("canContain", []) if a[2] in held}
    if spec.explore is not None:
        keep |= set(spec.explore.anchors)
    quantified = spec.explore is None and not _conjunctive(spec.goal)
    if quantified:
        for t in _unguarded_types(parse_sexpr(spec.goal)):
            keep |= {o for o, ot in spec.objects.items() if t in domain.ancestors(ot)}
    changed = True
    while changed:  # containers of kept objects, and the objects' own containers
        before = len(keep)
        keep |= {a[2] for a in by_pred.get("inReceptacle", []) if a[1] in keep}
        keep |= {a[2] for a in by_pred.get("inReceptacleObject", []) if a[1] in keep}
        changed = len(keep) != before
    if quantified and not _negated(parse_sexpr(spec.goal)).isdisjoint(_PLACEMENTS):
        keep |= {
            a[1] for a in by_pred.get("canContain", []) if a[2] in keep
        }  # somewhere to put what is moved
    keep |= {a[1] for a in by_pred.get("atLocation", [])}
    keep |= {a[2] for a in by_pred.get("receptacleAtLocation", []) if a[1] in keep}
    keep |= {a[2] for a in by_pred.get("objectAtLocation", []) if a[1] in keep}
    for pred in ("objectType", "receptacleType"):  # the item types of what is kept
        keep |= {a[2] for a in by_pred.get(pred, []) if a[1] in keep}
    objects = {o: t for o, t in spec.objects.items() if o in keep}
    dropped = spec.objects.keys() - keep
    if dropped.isdisjoint(
        by_pred
    ):  # no dropped object is named like a predicate: test whole atoms (no slices)
        init = {a for a in spec.init if dropped.isdisjoint(a)}
    else:
        init = {a for a in spec.init if dropped.isdisjoint(a[1:])}
    return ProblemSpec(spec.name, objects, init, spec.goal, spec.explore)


def _conjunctive(goal: str) -> bool:
    try:
        return is_conjunctive(parse_sexpr(goal))
    except ValueError:
        return True  # the writer reports it


_GUARDS = ("objecttype", "receptacletype")
_PLACEMENTS = {
    "inreceptacle",
    "inreceptacleobject",
    "holds",
    "holdsany",
    "isinreceptacle",
    "objectatlocation",
}


def _polar_parts(e: SExpr, positive: bool) -> list[tuple[SExpr, bool]] | None:
    """The sub-formulas of a connective or quantifier ``e`` with the polarity each is read in (the antecedent of an
    imply counts as one negation); None for an atom."""
    head = str(e[0]).lower()
    if head in ("and", "or"):
        return [(x, positive) for x in e[1:]]
    if head == "not" and len(e) == 2:
        return [(e[1], not positive)]
    if head == "imply" and len(e) == 3:
        return [(e[1], not positive), (e[2], positive)]
    if head in ("exists", "forall") and len(e) == 3:
        return [(e[2], positive)]
    return None


def _negated(e: SExpr, positive: bool = True) -> set[str]:
    """The predicates (lower case) that occur negated in ``e`` (under an odd number of negations, counting the
    antecedent of an imply as one)."""
    if isinstance(e, str) or not e:
        return set()
    parts = _polar_parts(e, positive)
    if parts is None:
        return set() if positive else {str(e[0]).lower()}
    return set().union(*(_negated(x, p) for x, p in parts))


def _unguarded_types(e: SExpr, positive: bool = True) -> set[str]:
    """The types of the goal's universally quantified variables (forall, or a negated exists) that no class
    guards: the body is not known to be true for an object outside some class."""
    if isinstance(e, str) or not e:
        return set()
    parts = _polar_parts(e, positive)
    if parts is None:
        return set()
    head = str(e[0]).lower()
    variables = e[1] if head in ("exists", "forall") else []
    if not isinstance(variables, list):
        return set()
    out = set().union(*(_unguarded_types(x, p) for x, p in parts))
    if variables and (head == "forall") == positive:
        guarded = _guarded(e[2], positive)
        out |= {t for v, t in typed_list(variables) if v.lower() not in guarded}
    return out


def _guarded(e: SExpr, positive: bool) -> set[str]:
    """The variables that a top-level disjunct (not (objectType ?v C)) or (not (receptacleType ?v C)) of ``e``
    guards (through nested universals, whose bodies' disjuncts are the enclosing body's)."""
    if isinstance(e, str) or not e:
        return set()
    head = str(e[0]).lower()
    if (head == "or" and positive) or (head == "and" and not positive):
        return set().union(*(_guarded(x, positive) for x in e[1:])) if len(e) > 1 else set()
    if head == "not" and len(e) == 2:
        return _guarded(e[1], not positive)
    if head == "imply" and len(e) == 3 and positive:
        return _guarded(e[1], False) | _guarded(e[2], True)
    if head in ("exists", "forall") and len(e) == 3 and (head == "forall") == positive:
        return _guarded(e[2], positive)
    if not positive and head in _GUARDS and len(e) == 3 and not str(e[2]).startswith("?"):
        return {str(e[1]).lower()}
    return set()
