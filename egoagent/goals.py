"""Goals: a conjunction of conditions over existentially quantified, typed objects (the paper's Listing 2).

One model serves every stage that talks about a goal: the simulator checks it (success and ALFRED's goal-condition
fraction), the planning layer writes it as a PDDL goal, and the language module produces it from a description.

A goal is a list of typed variables (``?o`` is some ``Potato``) and conditions over them, in the vocabulary of
``pddl/alfred.pddl`` (``PREDICATES`` are its goal predicates, with their signatures there; a test keeps the two
in step). ``Goal.from_pddl`` reads a goal written by hand. Goals with ``forall``, ``not``, ``or`` or ``imply`` are
``egoagent.formulas.FormulaGoal``; ``formulas.read_goal`` reads either kind. Which goals a task asks for is a domain's catalogue,
not this model's: ALFRED's task types and ``alfred_goal`` are in ``egoagent.catalogue``.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

from egoagent.errors import UserError
from egoagent.planning.pddl import parse_sexpr

Kind = Literal["obj", "receptacle"]

# Goal predicates and the kinds of their arguments. ``near`` means "the agent stands where it can interact with the
# object"; it is not a domain predicate but is written out as (atLocation ?l) and (objectAtLocation ?x ?l).
PREDICATES: dict[str, tuple[Kind, ...]] = {
    "inReceptacle": ("obj", "receptacle"),
    "inReceptacleObject": ("obj", "obj"),
    "holds": ("obj",),
    "isHeated": ("obj",),
    "isCooled": ("obj",),
    "isCleaned": ("obj",),
    "isSliced": ("obj",),
    "isToggled": ("obj",),
    "isOpen": ("receptacle",),
    "near": ("obj",),
}


@dataclass(frozen=True)
class Var:
    """An existentially quantified goal variable: some object of ALFRED class ``type`` (e.g. ``Potato``)."""

    name: str
    kind: Kind
    type: str


@dataclass(frozen=True)
class Condition:
    """One goal condition, ``predicate`` applied to variable names (without the leading ``?``)."""

    predicate: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"({self.predicate} {' '.join('?' + a for a in self.args)})"


@dataclass(frozen=True)
class Goal:
    """Exists ``variables`` such that all ``conditions`` hold and the ``distinct`` pairs differ."""

    variables: tuple[Var, ...]
    conditions: tuple[Condition, ...]
    distinct: tuple[tuple[str, str], ...] = field(default=())

    def __post_init__(self) -> None:
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise UserError(f"goal declares a variable twice: {names}")
        kinds = {v.name: v.kind for v in self.variables}
        for c in self.conditions:
            if c.predicate not in PREDICATES:
                raise UserError(
                    f"unknown goal predicate {c.predicate!r}", f"use one of {', '.join(sorted(PREDICATES))}"
                )
            want = PREDICATES[c.predicate]
            if len(c.args) != len(want):
                raise UserError(f"goal condition {c} takes {len(want)} argument(s)")
            for a, k in zip(c.args, want, strict=True):
                if a not in kinds:
                    raise UserError(f"goal condition {c} uses undeclared variable ?{a}")
                if kinds[a] != k:
                    raise UserError(f"goal condition {c}: ?{a} must be of kind {k}, not {kinds[a]}")
        for a, b in self.distinct:
            if a not in kinds or b not in kinds:
                raise UserError(f"goal distinctness (?{a}, ?{b}) names an undeclared variable")

    @property
    def types(self) -> set[str]:
        """The ALFRED classes the goal mentions."""
        return {v.type for v in self.variables}

    @property
    def predicates(self) -> set[str]:
        """The goal predicates its conditions use."""
        return {c.predicate for c in self.conditions}

    def hiding_classes(self) -> frozenset[str]:
        """An existential conjunction: no object not yet seen can make it false (``egoagent.formulas``)."""
        return frozenset()

    def var(self, name: str) -> Var:
        return next(v for v in self.variables if v.name == name)

    # -- PDDL -------------------------------------------------------------------------------------------------
    def to_pddl(self) -> str:
        """The goal as a PDDL formula over ``pddl/alfred.pddl`` (item types are constants named ``<Class>Type``)."""
        params = [f"?{v.name} - {v.kind}" for v in self.variables]
        atoms: list[str] = []
        for v in self.variables:
            rel = "objectType" if v.kind == "obj" else "receptacleType"
            atoms.append(f"({rel} ?{v.name} {type_constant(v.type)})")
        for i, c in enumerate(self.conditions):
            if c.predicate == "near":
                loc = f"?near_loc{i}"
                params.append(f"{loc} - location")
                atoms.append(f"(atLocation {loc})")
                atoms.append(f"(objectAtLocation ?{c.args[0]} {loc})")
            else:
                atoms.append(str(c))
        atoms += [f"(not (= ?{a} ?{b}))" for a, b in self.distinct]
        return f"(exists ({' '.join(params)}) (and {' '.join(atoms)}))"

    @classmethod
    def from_pddl(cls, text: str) -> Goal:
        """Read ``(exists (?o - obj ?r - receptacle) (and (objectType ?o PotatoType) ... ))``."""
        try:
            tree: Any = parse_sexpr(text)
        except ValueError as e:
            raise UserError(
                f"cannot read PDDL goal: {e}", "write (exists (?o - obj ...) (and ...))"
            ) from None
        if not (isinstance(tree, list) and tree and tree[0] == "exists" and len(tree) == 3):
            raise UserError("a PDDL goal must be (exists (VARIABLES) (and CONDITIONS))")
        decl, body = tree[1], tree[2]
        if not isinstance(decl, list):
            raise UserError("the variable list of the PDDL goal must be parenthesised")
        kinds: dict[str, str] = {}
        pending: list[str] = []
        it = iter(decl)
        for tok in it:
            if tok == "-":
                kind = next(it, None)
                for name in pending:
                    kinds[name] = str(kind)
                pending = []
            elif isinstance(tok, str) and tok.startswith("?"):
                pending.append(tok[1:])
            else:
                raise UserError(f"unexpected {tok!r} in the goal's variable list")
        if pending:
            raise UserError(f"goal variables without a type: {pending}")
        atoms = body[1:] if isinstance(body, list) and body and body[0] == "and" else [body]
        types: dict[str, str] = {}
        conds: list[Condition] = []
        distinct: list[tuple[str, str]] = []
        near_locs: dict[str, str] = {}
        at_locs: set[str] = set()
        for atom in atoms:
            if not isinstance(atom, list) or not atom:
                raise UserError(f"cannot read goal condition {atom!r}")
            head = atom[0]
            if head == "not" and isinstance(atom[1], list) and atom[1][0] == "=":
                distinct.append((atom[1][1][1:], atom[1][2][1:]))
            elif head in ("objectType", "receptacleType"):
                types[atom[1][1:]] = from_type_constant(atom[2])
            elif head == "atLocation":
                at_locs.add(atom[1][1:])
            elif head == "objectAtLocation":
                near_locs[atom[2][1:]] = atom[1][1:]
            elif head in PREDICATES:
                conds.append(Condition(head, tuple(a[1:] for a in atom[1:])))
            else:
                raise UserError(
                    f"unknown goal predicate {head!r}",
                    f"use objectType, receptacleType, atLocation, objectAtLocation or {', '.join(sorted(PREDICATES))}",
                )
        for loc, obj in near_locs.items():
            if loc in at_locs:
                conds.append(Condition("near", (obj,)))
        variables = []
        for name, kind in kinds.items():
            if kind == "location":
                continue
            if kind not in ("obj", "receptacle"):
                raise UserError(f"goal variable ?{name} has type {kind!r}", "use obj, receptacle or location")
            if name not in types:
                raise UserError(f"goal variable ?{name} has no objectType/receptacleType condition")
            variables.append(Var(name, kind, types[name]))  # type: ignore[arg-type]
        return cls(tuple(variables), tuple(conds), tuple(distinct))

    # -- checking -------------------------------------------------------------------------------------------------
    def evaluate(
        self,
        candidates: Mapping[str, Sequence[str]],
        truth: Callable[[str, tuple[str, ...]], bool],
        kind_of: Callable[[str], Kind] | None = None,
    ) -> tuple[int, int]:
        """Best (conditions met, conditions total) over all bindings of the variables.

        ``candidates`` maps an ALFRED class to the ids of the objects of that class; ``truth(predicate, ids)`` says
        whether a condition holds of concrete objects. Success is met == total; ALFRED's GC is met / total.
        ``kind_of`` (a class's kind) is what ``FormulaGoal.evaluate`` may need; a conjunction does not.
        """
        total = len(self.conditions)
        domains = [list(candidates.get(v.type, ())) for v in self.variables]
        if any(not d for d in domains):
            return 0, total
        best = 0
        for binding in _bindings(self.variables, domains, self.distinct):
            met = sum(1 for c in self.conditions if truth(c.predicate, tuple(binding[a] for a in c.args)))
            if met > best:
                best = met
                if best == total:
                    break
        return best, total


def _bindings(
    variables: Sequence[Var], domains: Sequence[Sequence[str]], distinct: Iterable[tuple[str, str]]
) -> Iterable[dict[str, str]]:
    pairs = list(distinct)
    for combo in itertools.product(*domains):
        b = {v.name: o for v, o in zip(variables, combo, strict=True)}
        if all(b[x] != b[y] for x, y in pairs):
            yield b


def type_constant(alfred_class: str) -> str:
    """The PDDL item-type constant of an ALFRED class: ``Potato`` -> ``PotatoType`` (the paper's naming)."""
    return f"{alfred_class}Type"


def from_type_constant(name: str) -> str:
    return name[: -len("Type")] if name.endswith("Type") else name
