"""What a goal over every object of a class asks of the world, read from its formula (for staging and the expert).

A ``FormulaGoal`` of the shapes the catalogue's universal task types write is a conjunction of top-level
``forall`` s, each guarded by one class: ``(forall (?o - obj) (imply (objectType ?o EggType) BODY))``. ``requirements``
reads each into a ``Requirement``: every object of the class in/on a receptacle class (``in``), in none
(``not_in``, also "nor held": ``(and (not IN) (not (holds ?o)))``), with a state predicate true (``state``: isHeated, isCooled, isCleaned, isOpen, isToggled) or false
(``not_state``). Anything else (a disjunction, a nested quantifier over two classes) gives None: the simulator's
task generator and expert do not know how to stage or solve it.
"""

from __future__ import annotations

from dataclasses import dataclass

from egoagent.formulas import And, Atom, FormulaGoal, Imply, Not, Quantified

STATE_PREDICATES = ("isHeated", "isCooled", "isCleaned", "isOpen", "isToggled")
TYPE_PREDICATE = {"obj": "objectType", "receptacle": "receptacleType"}


@dataclass(frozen=True)
class Requirement:
    """Every thing of class ``cls`` (a goal kind, ``obj`` or ``receptacle``) must satisfy ``op`` with ``arg``."""

    op: str  # "in", "not_in", "state", "not_state"
    cls: str
    kind: str
    arg: str  # a receptacle class (in, not_in) or a state predicate


def requirements(goal: FormulaGoal) -> list[Requirement] | None:
    """The goal's requirements, one per top-level ``forall``, or None when it is not of that shape."""
    f = goal.formula
    parts = f.parts if isinstance(f, And) else (f,)
    out: list[Requirement] = []
    for part in parts:
        r = _requirement(part)
        if r is None:
            return None
        out.append(r)
    return out


def _requirement(f: object) -> Requirement | None:
    if not (isinstance(f, Quantified) and f.quantifier == "forall" and len(f.variables) == 1):
        return None
    var, kind = f.variables[0]
    body = f.body
    if not (isinstance(body, Imply) and isinstance(body.premise, Atom)):
        return None
    guard = body.premise
    if guard.predicate != TYPE_PREDICATE[kind] or guard.args[0] != var:
        return None
    cls = guard.args[1]
    concl = body.conclusion
    if (
        isinstance(concl, And) and kind == "obj"
    ):  # "none in R, nor in the hand": (and (not IN) (not (holds ?o)))
        rest = [p for p in concl.parts if p != Not(Atom("holds", (var,)))]
        if len(rest) == 1 and len(concl.parts) == 2 and isinstance(rest[0], Not):
            recep = _inside(rest[0].part, var)
            if recep is not None:
                return Requirement("not_in", cls, kind, recep)
        return None
    negated = isinstance(concl, Not)
    inner = concl.part if isinstance(concl, Not) else concl
    if isinstance(inner, Atom) and inner.predicate in STATE_PREDICATES and inner.args == (var,):
        return Requirement("not_state" if negated else "state", cls, kind, inner.predicate)
    recep = _inside(inner, var)
    if recep is not None and kind == "obj":
        return Requirement("not_in" if negated else "in", cls, kind, recep)
    return None


def _inside(f: object, var: str) -> str | None:
    """``(exists (?r - receptacle) (and (receptacleType ?r R) (inReceptacle ?var ?r)))`` -> R."""
    if not (isinstance(f, Quantified) and f.quantifier == "exists" and len(f.variables) == 1):
        return None
    r, kind = f.variables[0]
    if kind != "receptacle" or not isinstance(f.body, And) or len(f.body.parts) != 2:
        return None
    recep = None
    placed = False
    for a in f.body.parts:
        if not isinstance(a, Atom):
            return None
        if a.predicate == "receptacleType" and a.args[0] == r:
            recep = a.args[1]
        elif a.predicate == "inReceptacle" and a.args == (var, r):
            placed = True
        else:
            return None
    return recep if placed else None
