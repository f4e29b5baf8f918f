"""Quantified goals: ``forall``, ``exists``, ``not``, ``or`` and ``imply``, nested, over the goal predicates.

``egoagent.goals.Goal`` is the common case, an existential conjunction ("an apple that is cooled and in the
fridge"). A ``FormulaGoal`` is any other goal formula over the same vocabulary ("every egg in the fridge", "no
apple in the sink", "every cabinet closed"). Both offer what the rest of the project asks of a goal: ``to_pddl``,
the ALFRED classes it names (``types``), the predicates it uses (``predicates``), ``evaluate`` (success and the
goal-condition fraction) and ``hiding_classes``: the classes of which an object never seen could make the goal
false. A universally quantified variable (``forall`` read positively, ``exists`` under a ``not``) ranges over every
object, seen or not; the agent can believe such a goal only when nowhere is left where a matching object could
hide. ``read_goal`` reads either kind from PDDL text.

The goal-condition fraction of a formula counts its top-level conjuncts; a top-level ``forall`` counts one
condition per object its guard matches (``(forall (?o - obj) (imply (objectType ?o EggType) ...))``: one per egg),
and one, met, when none matches.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Union

from egoagent.errors import UserError
from egoagent.goals import PREDICATES, Goal, Kind, from_type_constant, type_constant
from egoagent.planning.pddl import parse_sexpr

TYPE_PREDICATES: dict[str, Kind] = {"objectType": "obj", "receptacleType": "receptacle"}
KINDS: tuple[Kind, ...] = ("obj", "receptacle")
FORMULA_PREDICATES = {p: k for p, k in PREDICATES.items() if p != "near"}  # near is the conjunctions' alone
MAX_BINDINGS = 200_000  # bindings one evaluation may enumerate (a bound, not a figure any goal here reaches)


# -- the formula ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Atom:
    """``(predicate arg ...)``: arguments are variable names (without ``?``) or, for a type predicate's second
    argument, an ALFRED class (``Egg`` for ``EggType``); ``=`` compares two variables."""

    predicate: str
    args: tuple[str, ...]


@dataclass(frozen=True)
class And:
    parts: tuple[Formula, ...]


@dataclass(frozen=True)
class Or:
    parts: tuple[Formula, ...]


@dataclass(frozen=True)
class Not:
    part: Formula


@dataclass(frozen=True)
class Imply:
    premise: Formula
    conclusion: Formula


@dataclass(frozen=True)
class Quantified:
    """``(exists ...)`` or ``(forall ...)`` over typed variables ``(name, kind)``."""

    quantifier: str  # "exists" or "forall"
    variables: tuple[tuple[str, Kind], ...]
    body: Formula


Formula = Union[Atom, And, Or, Not, Imply, Quantified]  # noqa: UP007 - a recursive alias needs Union at runtime


# -- reading and writing --------------------------------------------------------------------------------------
def _err(problem: str) -> UserError:
    return UserError(
        f"cannot read the PDDL goal: {problem}",
        "write and/or/not/imply/exists/forall over the goal predicates, e.g. "
        "(forall (?o - obj) (imply (objectType ?o EggType) (isCooled ?o)))",
    )


def _variables(decl: Any, head: str) -> tuple[tuple[str, Kind], ...]:
    if not isinstance(decl, list) or not decl:
        raise _err(f"({head} ...) needs a parenthesised, non-empty variable list")
    out: list[tuple[str, Kind]] = []
    pending: list[str] = []
    it = iter(decl)
    for tok in it:
        if tok == "-":
            kind = next(it, None)
            if kind not in KINDS:
                raise _err(f"variables of {head} must be of type obj or receptacle, not {kind!r}")
            if not pending:
                raise _err(f"a type in the variable list of {head} names no variable")
            out += [(n, kind) for n in pending]  # type: ignore[misc]
            pending = []
        elif isinstance(tok, str) and tok.startswith("?") and len(tok) > 1:
            pending.append(tok[1:])
        else:
            raise _err(f"unexpected {tok!r} in the variable list of {head}")
    if pending:
        raise _err(f"variables without a type in {head}: {', '.join('?' + p for p in pending)}")
    return tuple(out)


def _read(e: Any, scope: Mapping[str, Kind]) -> Formula:
    if isinstance(e, str) or not e:
        raise _err(f"expected a parenthesised formula, got {e!r}")
    head = e[0]
    if not isinstance(head, str):
        raise _err(f"a formula starts with a name, not {head!r}")
    h = head.lower()
    if h in ("and", "or"):
        parts = tuple(_read(x, scope) for x in e[1:])
        if not parts:
            raise _err(f"({h}) needs at least one part")
        return And(parts) if h == "and" else Or(parts)
    if h == "not":
        if len(e) != 2:
            raise _err("(not ...) takes exactly one formula")
        return Not(_read(e[1], scope))
    if h == "imply":
        if len(e) != 3:
            raise _err("(imply ...) takes exactly two formulas")
        return Imply(_read(e[1], scope), _read(e[2], scope))
    if h in ("exists", "forall"):
        if len(e) != 3:
            raise _err(f"({h} (VARIABLES) BODY) takes a variable list and one body")
        vs = _variables(e[1], h)
        inner = {**scope, **dict(vs)}
        return Quantified(h, vs, _read(e[2], inner))
    return _atom(e, scope)


def _atom(e: list[Any], scope: Mapping[str, Kind]) -> Atom:
    head = str(e[0])
    args = e[1:]
    if any(not isinstance(a, str) for a in args):
        raise _err(f"the arguments of ({head} ...) must be names")
    if head == "=":
        if len(args) != 2:
            raise _err("(= ...) takes two variables")
        pair = (_var(args[0], scope, head), _var(args[1], scope, head))
        if scope[pair[0]] != scope[pair[1]]:
            raise _err(f"(= ?{pair[0]} ?{pair[1]}) compares variables of different kinds")
        return Atom("=", pair)
    if head in TYPE_PREDICATES:
        if len(args) != 2:
            raise _err(f"({head} ?x <Class>Type) takes two arguments")
        v = _var(args[0], scope, head)
        if scope[v] != TYPE_PREDICATES[head]:
            raise _err(f"({head} ?{v} ...): ?{v} is of type {scope[v]}, not {TYPE_PREDICATES[head]}")
        if not args[1].endswith("Type") or len(args[1]) <= 4:
            raise _err(f"({head} ?{v} {args[1]}): the class is written <Class>Type, e.g. EggType")
        return Atom(head, (v, from_type_constant(args[1])))
    if head not in FORMULA_PREDICATES:
        known = sorted([*TYPE_PREDICATES, *FORMULA_PREDICATES, "="])
        raise _err(f"unknown goal predicate {head!r} (known: {', '.join(known)})")
    want = FORMULA_PREDICATES[head]
    if len(args) != len(want):
        raise _err(f"({head} ...) takes {len(want)} argument(s), not {len(args)}")
    names = tuple(_var(a, scope, head) for a in args)
    for n, k in zip(names, want, strict=True):
        if scope[n] != k:
            raise _err(f"({head} ...): ?{n} must be of type {k}, not {scope[n]}")
    return Atom(head, names)


def _var(tok: str, scope: Mapping[str, Kind], head: str) -> str:
    if not tok.startswith("?"):
        raise _err(f"({head} ... {tok} ...): arguments are variables (?x); objects are named by their class")
    name = tok[1:]
    if name not in scope:
        raise _err(f"({head} ... {tok} ...) uses an undeclared variable")
    return name


def write(f: Formula) -> str:
    """The formula as PDDL over ``pddl/alfred.pddl``."""
    if isinstance(f, Atom):
        if f.predicate in TYPE_PREDICATES:
            return f"({f.predicate} ?{f.args[0]} {type_constant(f.args[1])})"
        return f"({f.predicate} {' '.join('?' + a for a in f.args)})"
    if isinstance(f, And | Or):
        return f"({'and' if isinstance(f, And) else 'or'} {' '.join(write(p) for p in f.parts)})"
    if isinstance(f, Not):
        return f"(not {write(f.part)})"
    if isinstance(f, Imply):
        return f"(imply {write(f.premise)} {write(f.conclusion)})"
    decl = " ".join(f"?{n} - {k}" for n, k in f.variables)
    return f"({f.quantifier} ({decl}) {write(f.body)})"


def subformulas(f: Formula) -> Iterator[Formula]:
    yield f
    if isinstance(f, And | Or):
        for p in f.parts:
            yield from subformulas(p)
    elif isinstance(f, Not):
        yield from subformulas(f.part)
    elif isinstance(f, Imply):
        yield from subformulas(f.premise)
        yield from subformulas(f.conclusion)
    elif isinstance(f, Quantified):
        yield from subformulas(f.body)


# -- guards: which classes a quantified variable ranges over -----------------------------------------------------
def _guard(body: Formula, var: str, quantifier: str) -> frozenset[str] | None:
    """The classes ``var`` must have for ``body`` to matter: for ``exists``, type atoms the body requires; for
    ``forall``, type atoms the premise of its implication requires (outside them the implication holds vacuously).
    None: no guard (every object of the variable's kind)."""
    if quantifier == "forall":
        if not isinstance(body, Imply):
            return None
        body = body.premise
    return _required_types(body, var)


def _required_types(f: Formula, var: str) -> frozenset[str] | None:
    if isinstance(f, Atom):
        return frozenset({f.args[1]}) if f.predicate in TYPE_PREDICATES and f.args[0] == var else None
    if isinstance(f, And):
        found = [g for g in (_required_types(p, var) for p in f.parts) if g is not None]
        return frozenset.intersection(*found) if found else None
    if isinstance(f, Or):
        options = [_required_types(p, var) for p in f.parts]
        out: set[str] = set()
        for g in options:
            if g is None:
                return None
            out |= g
        return frozenset(out)
    if isinstance(f, Quantified) and var not in dict(f.variables):
        return _required_types(f.body, var) if f.quantifier == "exists" else None
    return None


# -- the goal -------------------------------------------------------------------------------------------------
Truth = Callable[[str, tuple[str, ...]], bool]


@dataclass(frozen=True)
class FormulaGoal:
    """A goal formula with quantifiers, negation or disjunction (anything but an existential conjunction)."""

    formula: Formula

    def __post_init__(self) -> None:
        free = _free(self.formula)
        if free:
            raise _err(f"the goal has free variables: {', '.join('?' + v for v in sorted(free))}")

    @classmethod
    def from_pddl(cls, text: str) -> FormulaGoal:
        try:
            tree = parse_sexpr(text)
        except ValueError as e:
            raise _err(str(e)) from None
        return cls(_read(tree, {}))

    def to_pddl(self) -> str:
        return write(self.formula)

    @property
    def types(self) -> set[str]:
        """The ALFRED classes the goal names."""
        return {
            f.args[1]
            for f in subformulas(self.formula)
            if isinstance(f, Atom) and f.predicate in TYPE_PREDICATES
        }

    @property
    def predicates(self) -> set[str]:
        """The goal predicates it uses (not the type predicates)."""
        return {
            f.predicate
            for f in subformulas(self.formula)
            if isinstance(f, Atom) and f.predicate in PREDICATES
        }

    def hiding_classes(self) -> frozenset[str] | None:
        """The classes of which an object not yet seen could make the goal false: those of its universally
        quantified variables (``forall`` read positively, ``exists`` under a negation). Empty: seeing more can
        never make it false. None: a universal variable with no class guard (any object could)."""
        out: set[str] = set()
        for q, var, body in _universals(self.formula, True):
            g = _guard(body, var, q)
            if g is None:
                return None
            out |= g
        return frozenset(out)

    def evaluate(
        self,
        candidates: Mapping[str, Sequence[str]],
        truth: Truth,
        kind_of: Callable[[str], Kind] | None = None,
    ) -> tuple[int, int]:
        """(conditions met, conditions total): see the module docstring. ``candidates`` maps each class to the ids
        of its objects (every class there is, for universals), ``kind_of`` says whether a class is a receptacle."""
        world = _World(candidates, truth, kind_of)
        met = total = 0
        parts = self.formula.parts if isinstance(self.formula, And) else (self.formula,)
        for part in parts:
            if isinstance(part, Quantified) and part.quantifier == "forall":
                n = 0
                for b in world.bindings(part.variables, part.body, "forall", {}):
                    body = part.body
                    if isinstance(body, Imply):
                        if not world.holds(body.premise, b):
                            continue
                        body = body.conclusion
                    n += 1
                    met += world.holds(body, b)
                total += max(n, 1)
                met += n == 0
            else:
                total += 1
                met += world.holds(part, {})
        return met, total

    def holds(
        self,
        candidates: Mapping[str, Sequence[str]],
        truth: Truth,
        kind_of: Callable[[str], Kind] | None = None,
    ) -> bool:
        return _World(candidates, truth, kind_of).holds(self.formula, {})


def _free(f: Formula, bound: frozenset[str] = frozenset()) -> set[str]:
    if isinstance(f, Atom):
        vs = f.args[:1] if f.predicate in TYPE_PREDICATES else f.args
        return {v for v in vs if v not in bound}
    if isinstance(f, And | Or):
        return set().union(*(_free(p, bound) for p in f.parts))
    if isinstance(f, Not):
        return _free(f.part, bound)
    if isinstance(f, Imply):
        return _free(f.premise, bound) | _free(f.conclusion, bound)
    return _free(f.body, bound | {n for n, _ in f.variables})


def _universals(f: Formula, positive: bool) -> Iterator[tuple[str, str, Formula]]:
    """(quantifier, variable, body) of every variable that ranges universally (polarity tracked)."""
    if isinstance(f, And | Or):
        for p in f.parts:
            yield from _universals(p, positive)
    elif isinstance(f, Not):
        yield from _universals(f.part, not positive)
    elif isinstance(f, Imply):
        yield from _universals(f.premise, not positive)
        yield from _universals(f.conclusion, positive)
    elif isinstance(f, Quantified):
        if (f.quantifier == "forall") == positive:
            for n, _ in f.variables:
                yield f.quantifier, n, f.body
        yield from _universals(f.body, positive)


class _World:
    """Objects by class and a truth function: what a formula is evaluated in."""

    def __init__(
        self, candidates: Mapping[str, Sequence[str]], truth: Truth, kind_of: Callable[[str], Kind] | None
    ) -> None:
        self.truth = truth
        self.cls_of: dict[str, str] = {}
        self.by_kind: dict[str, list[str]] = {k: [] for k in KINDS}
        self.by_class = {c: list(ids) for c, ids in candidates.items()}
        self.kind_of_class: dict[str, Kind] = {}
        for c, ids in candidates.items():
            for i in ids:
                self.cls_of[i] = c
            if kind_of is not None:
                k = kind_of(c)
                self.kind_of_class[c] = k
                self.by_kind[k].extend(ids)
        self.kinds_known = kind_of is not None
        self.count = 0

    def domain(self, var: str, kind: Kind, body: Formula, q: str) -> list[str]:
        g = _guard(body, var, q)
        if g is not None:
            return [i for c in sorted(g) for i in self.by_class.get(c, ()) if self._kind_fits(c, kind)]
        if not self.kinds_known:
            raise ValueError(f"?{var} ranges over every {kind}: evaluating it needs each class's kind")
        return self.by_kind[kind]

    def _kind_fits(self, c: str, kind: Kind) -> bool:
        return self.kind_of_class.get(c, kind) == kind

    def bindings(
        self, variables: Sequence[tuple[str, Kind]], body: Formula, q: str, b: Mapping[str, str]
    ) -> Iterable[dict[str, str]]:
        domains = [self.domain(n, k, body, q) for n, k in variables]
        for combo in itertools.product(*domains):
            self.count += 1
            if self.count > MAX_BINDINGS:
                raise UserError(
                    f"the goal needs more than {MAX_BINDINGS:,} bindings to evaluate",
                    "guard each quantified variable by its class (objectType ?o EggType)",
                )
            yield {**b, **{n: o for (n, _), o in zip(variables, combo, strict=True)}}

    def holds(self, f: Formula, b: Mapping[str, str]) -> bool:
        if isinstance(f, Atom):
            if f.predicate in TYPE_PREDICATES:
                return self.cls_of.get(b[f.args[0]]) == f.args[1]
            ids = tuple(b[a] for a in f.args)
            if f.predicate == "=":
                return ids[0] == ids[1]
            return self.truth(f.predicate, ids)
        if isinstance(f, And):
            return all(self.holds(p, b) for p in f.parts)
        if isinstance(f, Or):
            return any(self.holds(p, b) for p in f.parts)
        if isinstance(f, Not):
            return not self.holds(f.part, b)
        if isinstance(f, Imply):
            return not self.holds(f.premise, b) or self.holds(f.conclusion, b)
        found = (self.holds(f.body, x) for x in self.bindings(f.variables, f.body, f.quantifier, b))
        return any(found) if f.quantifier == "exists" else all(found)


# -- reading either kind of goal ------------------------------------------------------------------------------
AnyGoal = Union[Goal, FormulaGoal]  # noqa: UP007


def read_goal(text: str) -> AnyGoal:
    """A goal from PDDL text: a ``Goal`` when it is an existential conjunction, else a ``FormulaGoal``."""
    try:
        tree: Any = parse_sexpr(text)
    except ValueError as e:
        raise _err(str(e)) from None
    if _is_conjunction(tree):
        return Goal.from_pddl(text)
    return FormulaGoal(_read(tree, {}))


def _is_conjunction(tree: Any) -> bool:
    """``(exists (VARS) (and ATOMS))`` with atoms (and ``(not (= ...))``) only: the ``Goal`` model's shape."""
    if not (isinstance(tree, list) and len(tree) == 3 and tree[0] == "exists"):
        return False
    body = tree[2]
    atoms = body[1:] if isinstance(body, list) and body and body[0] == "and" else [body]
    for a in atoms:
        if not isinstance(a, list) or not a or not isinstance(a[0], str):
            return False
        if a[0] == "not":
            if not (len(a) == 2 and isinstance(a[1], list) and a[1] and a[1][0] == "="):
                return False
        elif a[0] in ("or", "and", "imply", "forall", "exists"):
            return False
    return True
