"""Ground a quantified goal over a problem's objects: a disjunction of existential conjunctions of literals.

What a planner that reads STRIPS only (pyperplan) needs from a goal with ``forall``, ``not``, ``or``, ``imply`` and
nesting: ``ground_goal`` pushes negations in (negation normal form), expands every universal (``forall``, and a
negated ``exists``) over the typed objects, evaluates the atoms of static predicates (no action changes them:
``objectType``, ``receptacleType``, ...) and equalities on the initial state as they become ground, keeps the
existentials as variables (each instance renamed apart, so that they prenex), and multiplies the rest out into
disjuncts (``Disjunct``: the existential variables and a conjunction of literals), each with the objects its
variables can take under its static literals. ``strips.py`` makes one goal action of each. The growth is bounded
before it happens (``MAX_GROUND_BINDINGS``, ``MAX_DISJUNCTS``): past it, ``NotStrips`` names the planner that takes
the goal as it is. ``check_goal`` is the one-line ``UserError`` for a malformed goal, for every planner.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable
from dataclasses import dataclass, field

from egoagent.errors import UserError
from egoagent.planning.api import Atom
from egoagent.planning.pddl import Domain, SExpr, parse_sexpr, typed_list

# The most ground instances of universal bodies one goal may expand to (a forall over objects x receptacles is
# their product), and the most disjuncts its disjunctive normal form may have (each is a goal action of its own).
MAX_GROUND_BINDINGS = 200_000
MAX_DISJUNCTS = 256

_FIX_PLANNER = "fast-downward reads quantified goals as they are (--planner fast-downward)"
_CONNECTIVES = {"and", "or", "not", "imply", "exists", "forall"}


class TooLarge(ValueError):
    """Grounding the goal would grow past a bound (the STRIPS compilation turns it into ``NotStrips``)."""


TRUE: SExpr = ["and"]
FALSE: SExpr = ["or"]


def _is_true(e: SExpr) -> bool:
    return isinstance(e, list) and len(e) == 1 and e[0] == "and"


def _is_false(e: SExpr) -> bool:
    return isinstance(e, list) and len(e) == 1 and e[0] == "or"


@dataclass
class Disjunct:
    """One way to reach the goal: existential variables (name -> type), literals over them and the objects, and
    the objects each variable may take under the disjunct's static literals (all of its type when absent)."""

    params: dict[str, str]
    literals: list[SExpr]
    candidates: dict[str, list[str]] = field(default_factory=dict)


def is_conjunctive(goal: SExpr) -> bool:
    """Whether ``goal`` is an existential conjunction of literals (what the STRIPS compilation always took)."""
    if isinstance(goal, str) or not goal:
        return False
    head = str(goal[0]).lower()
    if head == "and":
        return all(is_conjunctive(x) for x in goal[1:])
    if head == "exists":
        return len(goal) == 3 and is_conjunctive(goal[2])
    if head == "not":
        inner = goal[1] if len(goal) == 2 else None
        return isinstance(inner, list) and bool(inner) and str(inner[0]).lower() not in _CONNECTIVES
    return head not in _CONNECTIVES and head != "when"


def check_goal(domain: Domain, objects: dict[str, str], goal: str | SExpr) -> SExpr:
    """``goal`` parsed and checked against the domain and objects; a one-line ``UserError`` naming what is wrong
    (an unbalanced text, a bad variable list, a quantifier without a body, an unknown predicate, object or type,
    a wrong number of arguments, an argument of the wrong type)."""
    if isinstance(goal, str):
        try:
            e = parse_sexpr(goal)
        except ValueError as exc:
            raise UserError(f"cannot read the goal {goal!r}: {exc}", "give one PDDL formula") from None
    else:
        e = goal
    known = {k.lower(): v for k, v in {**domain.constants, **objects}.items()}
    preds = {p.lower(): (p, sig) for p, sig in domain.predicates.items()}
    types = {"object", *domain.types}
    _check(e, {}, known, preds, types, domain)
    return e


def _text(e: SExpr) -> str:
    return e if isinstance(e, str) else "(" + " ".join(_text(x) for x in e) + ")"


def _check(
    e: SExpr,
    scope: dict[str, str],
    known: dict[str, str],
    preds: dict[str, tuple[str, list[tuple[str, str]]]],
    types: set[str],
    domain: Domain,
) -> None:
    if isinstance(e, str) or not e:
        raise UserError(
            f"bad goal formula {_text(e) or '()'!r}", "a goal is an atom or a connective over formulas"
        )
    head = str(e[0]).lower()
    if isinstance(e[0], list):
        raise UserError(f"bad goal formula {_text(e)!r}: it starts with a list", "start it with a connective")
    if head in ("and", "or"):
        for x in e[1:]:
            _check(x, scope, known, preds, types, domain)
        return
    if head == "not":
        if len(e) != 2:
            raise UserError(f"{_text(e)!r}: not takes one formula, it has {len(e) - 1}")
        _check(e[1], scope, known, preds, types, domain)
        return
    if head == "imply":
        if len(e) != 3:
            raise UserError(f"{_text(e)!r}: imply takes two formulas (if, then), it has {len(e) - 1}")
        for x in e[1:]:
            _check(x, scope, known, preds, types, domain)
        return
    if head in ("exists", "forall"):
        if len(e) != 3:
            raise UserError(
                f"{_text(e)!r}: {head} takes a variable list and one formula, it has {len(e) - 1} parts",
                f"write ({head} (?x - type) FORMULA)",
            )
        decl = e[1]
        bad = UserError(
            f"{_text(e)!r}: bad variable list {_text(decl)!r}",
            "write it as (?x ?y - type ...), every name starting with ?",
        )
        if not isinstance(decl, list) or not decl:
            raise bad
        try:
            vs = typed_list(decl)
        except ValueError:
            raise bad from None
        inner = dict(scope)
        for n, t in vs:
            if not n.startswith("?") or len(n) < 2:
                raise bad
            if t not in types:
                raise UserError(
                    f"{_text(e)!r}: unknown type {t!r} in the variable list",
                    f"use one of the domain's types ({', '.join(sorted(types))})",
                )
            inner[n.lower()] = t
        _check(e[2], inner, known, preds, types, domain)
        return
    args = e[1:]
    for a in args:
        if not isinstance(a, str):
            raise UserError(
                f"bad atom {_text(e)!r}: an argument is a formula", "arguments are objects or ?variables"
            )
    kinds = []
    for a in args:
        assert isinstance(a, str)
        low = a.lower()
        if low.startswith("?"):
            if low not in scope:
                raise UserError(
                    f"variable {a} in {_text(e)!r} is not bound by an enclosing exists or forall",
                    "declare it in a quantifier around the atom",
                )
            kinds.append(scope[low])
        elif low in known:
            kinds.append(known[low])
        else:
            raise UserError(
                f"unknown object {a!r} in the goal {_text(e)!r}", "declare it in the problem's objects"
            )
    if head == "=":
        if len(args) != 2:
            raise UserError(f"{_text(e)!r}: = takes two arguments, it has {len(args)}")
        return
    if head not in preds:
        raise UserError(
            f"unknown predicate {e[0]!r} in the goal {_text(e)!r}",
            "use the domain's predicates and and/or/not/imply/exists/forall",
        )
    name, sig = preds[head]
    if len(args) != len(sig):
        raise UserError(f"{_text(e)!r}: {name} takes {len(sig)} arguments, it has {len(args)}")
    for a, k, (_, want) in zip(args, kinds, sig, strict=True):
        if want not in domain.ancestors(k) and k not in domain.ancestors(want):
            raise UserError(f"{_text(e)!r}: {a} is a {k}, {name} takes a {want} there")


def static_predicates(domain: Domain) -> set[str]:
    """The predicates (lower case) that no action's effect mentions: their atoms are as the initial state says."""
    changed: set[str] = set()

    def visit(e: SExpr) -> None:
        if isinstance(e, str) or not e:
            return
        head = str(e[0]).lower()
        if head in ("and", "not"):
            for x in e[1:]:
                visit(x)
        elif head == "forall":
            visit(e[2])
        elif head == "when":
            visit(e[2])
        else:
            changed.add(head)

    for a in domain.actions.values():
        visit(a.effect)
    return {p.lower() for p in domain.predicates} - changed


class _Grounder:
    def __init__(self, domain: Domain, objects: dict[str, str], init: Iterable[Atom]) -> None:
        self.domain = domain
        self.names = {k.lower(): k for k in {**domain.constants, **objects}}
        self.by_type: dict[str, list[str]] = {}
        for o, t in {**domain.constants, **objects}.items():
            for anc in domain.ancestors(t):
                self.by_type.setdefault(anc, []).append(o)
        self.static = static_predicates(domain)
        self.init = {tuple(x.lower() for x in a) for a in init if a[0].lower() in self.static}
        self.fresh = itertools.count(1)
        self.bindings = 0

    def objects_of(self, t: str) -> list[str]:
        return self.by_type.get(t, [])

    def formula(self, e: SExpr, b: dict[str, str], positive: bool) -> SExpr:
        """``e`` under binding ``b`` (a variable -> an object or a fresh variable), negated unless ``positive``, in
        negation normal form with its universals expanded and its ground static atoms evaluated."""
        assert isinstance(e, list)
        head = str(e[0]).lower()
        if head in ("and", "or"):
            conj = (head == "and") == positive
            return _junction(conj, (self.formula(x, b, positive) for x in e[1:]))
        if head == "not":
            return self.formula(e[1], b, not positive)
        if head == "imply":  # (imply a c) is (or (not a) c)
            return _junction(
                not positive, (self.formula(e[1], b, not positive), self.formula(e[2], b, positive))
            )
        if head in ("exists", "forall"):
            decl = e[1]
            assert isinstance(decl, list)
            vs = [(n.lower(), t) for n, t in typed_list(decl)]
            if (head == "forall") == positive:
                return self.universal(vs, e[2], b, positive)
            return self.existential(vs, e[2], b, positive)
        args = [b.get(str(x).lower(), str(x)) for x in e[1:]]
        ground = not any(a.startswith("?") for a in args)
        if head == "=":
            if ground:
                return TRUE if (args[0].lower() == args[1].lower()) == positive else FALSE
            atom: SExpr = ["=", *args]
        else:
            if ground and head in self.static:
                holds = (head, *(a.lower() for a in args)) in self.init
                return TRUE if holds == positive else FALSE
            atom = [str(e[0]), *[self.names.get(a.lower(), a) for a in args]]
        return atom if positive else ["not", atom]

    def universal(self, vs: list[tuple[str, str]], body: SExpr, b: dict[str, str], positive: bool) -> SExpr:
        domains = [self.objects_of(t) for _, t in vs]
        n = math.prod(len(d) for d in domains)
        self.bindings += n
        if self.bindings > MAX_GROUND_BINDINGS:
            raise TooLarge(
                f"grounding the goal's universal quantifiers over the objects takes over {MAX_GROUND_BINDINGS:,} "
                f"instances; {_FIX_PLANNER}"
            )
        parts: list[SExpr] = []
        for combo in itertools.product(*domains):
            nb = {**b, **{v: o for (v, _), o in zip(vs, combo, strict=True)}}
            part = self.formula(body, nb, positive)
            if _is_false(part):
                return FALSE
            parts.append(part)
        return _junction(True, parts)

    def existential(self, vs: list[tuple[str, str]], body: SExpr, b: dict[str, str], positive: bool) -> SExpr:
        if any(not self.objects_of(t) for _, t in vs):
            return FALSE  # no object of its type: nothing exists
        nb = dict(b)
        decl: list[list[SExpr]] = []
        for v, t in vs:
            name = f"?g{next(self.fresh)}"
            nb[v] = name
            decl.append([name, t])
        inner = self.ranges(self.formula(body, nb, positive), dict(map(tuple, decl)))  # type: ignore[arg-type]
        if _is_false(inner):
            return FALSE
        used = _variables(inner)
        kept: list[SExpr] = [d for d in decl if d[0] in used]
        if not kept:
            return inner
        return ["exists", kept, inner]

    def ranges(self, inner: SExpr, own: dict[str, str]) -> SExpr:
        """``inner`` with each conjunct that is a compound of static atoms over one variable of ``own`` (as in
        (or (receptacleType ?r FridgeType) (receptacleType ?r CabinetType))) replaced by the objects it allows,
        (RANGE ?r o1 o2 ...): multiplied out, it would be one disjunct per alternative."""
        parts = inner[1:] if isinstance(inner, list) and inner and inner[0] == "and" else [inner]
        out: list[SExpr] = []
        changed = False
        for c in parts:
            vs = _variables(c)
            v = next(iter(vs)) if len(vs) == 1 else ""
            if (
                not v
                or v not in own
                or not isinstance(c, list)
                or c[0] not in ("or", "and")
                or not self.static_only(c)
            ):
                out.append(c)
                continue
            objs = [o for o in self.objects_of(own[v]) if self.evaluate(c, {v: o})]
            if not objs:
                return FALSE
            out.append([RANGE, v, *objs])
            changed = True
        return _junction(True, out) if changed else inner

    def static_only(self, e: SExpr) -> bool:
        if isinstance(e, str) or not e:
            return False
        head = str(e[0]).lower()
        if head in ("and", "or", "not"):
            return all(self.static_only(x) for x in e[1:])
        return head == "=" or head in self.static

    def evaluate(self, e: SExpr, b: dict[str, str]) -> bool:
        """A formula of static atoms and equalities (and, or, not) under ``b``, on the initial state."""
        assert isinstance(e, list)
        head = str(e[0]).lower()
        if head == "and":
            return all(self.evaluate(x, b) for x in e[1:])
        if head == "or":
            return any(self.evaluate(x, b) for x in e[1:])
        if head == "not":
            return not self.evaluate(e[1], b)
        args = [b.get(str(x), str(x)).lower() for x in e[1:]]
        if head == "=":
            return args[0] == args[1]
        return (head, *args) in self.init


RANGE = "@range"  # (@range ?v o1 o2 ...): ?v is one of the objects (a disjunct's candidates, never written)


def _variables(e: SExpr) -> set[str]:
    if isinstance(e, str):
        return {e} if e.startswith("?") else set()
    if e and e[0] == "exists":
        return _variables(e[2])
    out: set[str] = set()
    for x in e:
        out |= _variables(x)
    return out


def _junction(conj: bool, parts: Iterable[SExpr]) -> SExpr:
    """``(and parts)`` if ``conj`` else ``(or parts)``, flattened, with TRUE and FALSE folded in."""
    head = "and" if conj else "or"
    out: list[SExpr] = []
    for p in parts:
        if (_is_true(p) and conj) or (_is_false(p) and not conj):
            continue
        if (_is_false(p) and conj) or (_is_true(p) and not conj):
            return FALSE if conj else TRUE
        if isinstance(p, list) and p and p[0] == head:
            out.extend(p[1:])
        else:
            out.append(p)
    if len(out) == 1:
        return out[0]
    return [head, *out]


def _dnf_size(e: SExpr) -> int:
    head = str(e[0]) if isinstance(e, list) and e else ""
    if head == "and":
        return math.prod(_dnf_size(x) for x in e[1:])
    if head == "or":
        return sum(_dnf_size(x) for x in e[1:])
    if head == "exists":
        return _dnf_size(e[2])
    return 1


def _dnf(e: SExpr) -> list[tuple[dict[str, str], list[SExpr]]]:
    assert isinstance(e, list)
    head = str(e[0])
    if head == "and":
        out: list[tuple[dict[str, str], list[SExpr]]] = [({}, [])]
        for x in e[1:]:
            out = [({**p1, **p2}, l1 + l2) for p1, l1 in out for p2, l2 in _dnf(x)]
        return out
    if head == "or":
        return [d for x in e[1:] for d in _dnf(x)]
    if head == "exists":
        decl = e[1]
        assert isinstance(decl, list)
        params = {str(d[0]): str(d[1]) for d in decl}
        return [({**params, **p}, lits) for p, lits in _dnf(e[2])]
    return [({}, [e])]


def ground_goal(
    domain: Domain, objects: dict[str, str], init: Iterable[Atom], goal: str | SExpr
) -> list[Disjunct] | bool:
    """The goal as disjuncts (each an existential conjunction), or True / False when it is decided already by the
    static atoms and the objects (True: the empty plan reaches it; False: nothing does). ``TooLarge`` past the
    bounds, ``UserError`` for a malformed goal."""
    e = check_goal(domain, objects, goal)
    g = _Grounder(domain, objects, init)
    f = g.formula(e, {}, True)
    if _is_true(f):
        return True
    if _is_false(f):
        return False
    size = _dnf_size(f)
    if size > MAX_DISJUNCTS:
        raise TooLarge(
            f"the goal grounds to {size:,} alternatives (disjuncts) over the known objects, over the "
            f"{MAX_DISJUNCTS} a STRIPS planner is given; {_FIX_PLANNER}"
        )
    out: list[Disjunct] = []
    for params, lits in _dnf(f):
        d = _tidy(g, params, lits)
        if d is None:
            continue
        if not d.literals:
            return True
        out.append(d)
    return out if out else False


def _tidy(g: _Grounder, params: dict[str, str], lits: list[SExpr]) -> Disjunct | None:
    """A disjunct without repeated literals, None if it contradicts itself or a variable's static literals have no
    object that fits; a variable with one such object is that object."""
    seen: dict[str, SExpr] = {}
    for lit in lits:
        seen.setdefault(_text(lit), lit)
    for key in seen:
        if key.startswith("(not ") and key[5:-1] in seen:
            return None
    lits = list(seen.values())
    params = dict(params)
    candidates: dict[str, list[str]] = {}
    changed = True
    while changed:
        changed = False
        for v, t in list(params.items()):
            own = [lit for lit in lits if _static_over(g, lit, v)]
            if not own:
                continue
            fits = [
                o for o in candidates.get(v, g.objects_of(t)) if all(_holds(g, lit, {v: o}) for lit in own)
            ]
            if not fits:
                return None
            if len(fits) == 1:
                sub = {v: fits[0]}
                lits = [_subst(lit, sub) for lit in lits]
                del params[v]
                candidates.pop(v, None)
                folded = _fold(g, lits)
                if folded is None:
                    return None
                lits = folded
                changed = True
            else:
                candidates[v] = fits
                lits = [lit for lit in lits if not any(lit is x for x in own)]
    used = set().union(*(_variables(lit) for lit in lits)) if lits else set()
    params = {v: t for v, t in params.items() if v in used}  # the rest exist: their objects are there
    return Disjunct(params, lits, {v: c for v, c in candidates.items() if v in params})


def _static_over(g: _Grounder, lit: SExpr, v: str) -> bool:
    """Whether ``lit`` is a static literal whose only variable is ``v``."""
    atom = lit[1] if isinstance(lit, list) and lit[0] == "not" else lit
    assert isinstance(atom, list)
    head = str(atom[0]).lower()
    if head not in ("=", RANGE) and head not in g.static:
        return False
    vs = {str(x) for x in atom[1:] if str(x).startswith("?")}
    return vs == {v}


def _holds(g: _Grounder, lit: SExpr, b: dict[str, str]) -> bool:
    positive = not (isinstance(lit, list) and lit[0] == "not")
    atom = lit if positive else lit[1]
    assert isinstance(atom, list)
    args = [b.get(str(x), str(x)).lower() for x in atom[1:]]
    if atom[0] == "=":
        value = args[0] == args[1]
    elif atom[0] == RANGE:
        value = args[0] in args[1:]
    else:
        value = (str(atom[0]).lower(), *args) in g.init
    return value == positive


def _subst(e: SExpr, b: dict[str, str]) -> SExpr:
    if isinstance(e, str):
        return b.get(e, e)
    return [_subst(x, b) for x in e]


def _fold(g: _Grounder, lits: list[SExpr]) -> list[SExpr] | None:
    """``lits`` with its ground static literals and equalities evaluated: None if one is false."""
    out = []
    for lit in lits:
        atom = lit[1] if isinstance(lit, list) and lit[0] == "not" else lit
        assert isinstance(atom, list)
        ground = not any(str(x).startswith("?") for x in atom[1:])
        if ground and (atom[0] in ("=", RANGE) or str(atom[0]).lower() in g.static):
            if not _holds(g, lit, {}):
                return None
            continue
        out.append(lit)
    return out
