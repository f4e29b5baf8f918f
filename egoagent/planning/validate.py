"""Check a plan against a domain and problem by simulating it on ground atoms (closed world, sequential semantics)."""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from egoagent.planning.api import Atom
from egoagent.planning.pddl import Domain, SExpr, parse_sexpr, typed_list

Binding = dict[str, str]


_SEP = "\0"  # ground atoms are keys "predicate\0arg\0arg", lower-cased (one string op per atom, not per name)


class _World:
    """A problem's objects and its current state while a plan is simulated."""

    def __init__(self, domain: Domain, objects: dict[str, str], init: Iterable[Atom]) -> None:
        self.domain = domain
        self.objects = {k.lower(): v for k, v in {**domain.constants, **objects}.items()}
        self._by_type: dict[str, list[str]] | None = None
        self._ancestors: dict[str, set[str]] = {}
        self.state: set[str] = {_SEP.join(a).lower() for a in init}

    def fits(self, obj: str, t: str) -> bool:
        """Whether object ``obj`` (lower case) is of type ``t``."""
        kind = self.objects.get(obj)
        if kind is None:
            return False
        anc = self._ancestors.get(kind)
        if anc is None:
            anc = self._ancestors[kind] = set(self.domain.ancestors(kind))
        return t in anc

    @property
    def by_type(self) -> dict[str, list[str]]:
        """Type -> its objects (built on first use: only quantifiers over unbound variables need it)."""
        if self._by_type is None:
            self._by_type = {}
            for o, t in self.objects.items():
                for anc in self.domain.ancestors(t):
                    self._by_type.setdefault(anc, []).append(o)
        return self._by_type

    def parts(self, atom: list[SExpr], b: Binding) -> list[str]:
        return [str(atom[0]).lower(), *[b.get(str(x).lower(), str(x).lower()) for x in atom[1:]]]

    def ground(self, atom: list[SExpr], b: Binding) -> str:
        return _SEP.join(self.parts(atom, b))

    def holds(self, e: SExpr, b: Binding) -> bool:
        if isinstance(e, str) or not e:
            raise ValueError(f"bad formula {e!r}")
        head = str(e[0]).lower()
        if head == "and":
            return all(self.holds(x, b) for x in e[1:])
        if head == "or":
            return any(self.holds(x, b) for x in e[1:])
        if head == "not":
            return not self.holds(e[1], b)
        if head == "imply":
            return (not self.holds(e[1], b)) or self.holds(e[2], b)
        if head in ("exists", "forall"):
            decl = e[1]
            assert isinstance(decl, list)
            vs = [(n.lower(), t) for n, t in typed_list(decl)]
            if head == "exists":
                return next(self._exists(vs, e[2], b), None) is not None
            return all(self.holds(e[2], nb) for nb in self._enumerate(vs, b))
        if head == "=":
            g = self.parts(e, b)
            return g[1] == g[2]
        return self.ground(e, b) in self.state

    def _enumerate(self, vs: list[tuple[str, str]], b: Binding) -> Iterator[Binding]:
        if not vs:
            yield b
            return
        (v, t), rest = vs[0], vs[1:]
        for o in self.by_type.get(t, []):
            yield from self._enumerate(rest, {**b, v: o})

    def _exists(self, vs: list[tuple[str, str]], body: SExpr, b: Binding) -> Iterator[Binding]:
        """Bindings of ``vs`` that satisfy ``body``: positive atoms of a conjunction are joined with the state."""
        types = dict(vs)
        if not types.keys().isdisjoint(b):  # the quantifier's own variables shadow the enclosing ones
            b = {k: v for k, v in b.items() if k not in types}
        lits = body[1:] if isinstance(body, list) and body and str(body[0]).lower() == "and" else [body]
        positives: list[SExpr] = [
            x for x in lits if isinstance(x, list) and x and str(x[0]).lower() not in _CONNECTIVES
        ]
        yield from self._join(positives, lits, types, b)

    def _join(
        self, positives: list[SExpr], lits: list[SExpr], types: dict[str, str], b: Binding
    ) -> Iterator[Binding]:
        open_atoms = [
            a for a in positives if any(str(x).lower() in types and str(x).lower() not in b for x in a[1:])
        ]
        if not open_atoms:
            unbound = [(v, t) for v, t in types.items() if v not in b]
            for nb in self._enumerate(unbound, b):
                if all(self.holds(x, nb) for x in lits):
                    yield nb
            return
        atom = open_atoms[0]
        assert isinstance(atom, list)
        pred = str(atom[0]).lower()
        args = [str(x).lower() for x in atom[1:]]
        prefix = pred + _SEP
        for key in self.state:
            if not key.startswith(prefix):
                continue
            fact = key.split(_SEP)
            if len(fact) != len(args) + 1:
                continue
            nb = dict(b)
            ok = True
            for a, val in zip(args, fact[1:], strict=True):
                if a in types:
                    if a in nb:
                        ok = nb[a] == val
                    elif self.fits(val, types[a]):
                        nb[a] = val
                    else:
                        ok = False
                else:
                    ok = b.get(a, a) == val  # a constant, or a variable bound outside
                if not ok:
                    break
            if ok:
                yield from self._join(positives, lits, types, nb)

    def effects(self, e: SExpr, b: Binding, adds: set, dels: set) -> None:
        if isinstance(e, str) or not e:
            raise ValueError(f"bad effect {e!r}")
        head = str(e[0]).lower()
        if head == "and":
            for x in e[1:]:
                self.effects(x, b, adds, dels)
        elif head == "not":
            dels.add(self.ground(e[1], b))  # type: ignore[arg-type]
        elif head == "forall":
            decl = e[1]
            assert isinstance(decl, list)
            for nb in self._enumerate([(n.lower(), t) for n, t in typed_list(decl)], b):
                self.effects(e[2], nb, adds, dels)
        elif head == "when":
            if self.holds(e[1], b):
                self.effects(e[2], b, adds, dels)
        else:
            adds.add(self.ground(e, b))


_CONNECTIVES = {"and", "or", "not", "imply", "exists", "forall", "="}


def prepare(domain: Domain, objects: dict[str, str], init: Iterable[Atom]) -> _World:
    """A problem's starting point for ``validate_plan``, built ahead of the plan (e.g. while the planner runs).

    One validation uses it up: the plan is simulated on it.
    """
    return _World(domain, objects, init)


def validate_plan(
    domain: Domain,
    objects: dict[str, str],
    init: Iterable[Atom],
    goal: str | SExpr,
    plan: list[Atom],
    start: _World | None = None,
) -> tuple[bool, str]:
    """``(True, "")`` if ``plan`` is applicable from ``init`` and reaches ``goal``, else ``(False, why)``.

    ``start``: the problem's starting point from ``prepare`` on the same domain, objects and initial state.
    """
    w = start if start is not None else _World(domain, objects, init)
    for i, step in enumerate(plan, 1):
        a = domain.action(step[0])
        if a is None:
            return False, f"step {i} {step}: no action {step[0]} in the domain"
        if len(step) - 1 != len(a.parameters):
            return False, f"step {i} {step}: {a.name} takes {len(a.parameters)} arguments"
        b: Binding = {}
        for (p, t), arg in zip(a.parameters, step[1:], strict=True):
            if not w.fits(arg.lower(), t):
                return False, f"step {i} {step}: {arg} is not an object of type {t}"
            b[p.lower()] = arg.lower()
        if not w.holds(a.precondition, b):
            return False, f"step {i} {step}: precondition does not hold"
        adds: set[str] = set()
        dels: set[str] = set()
        w.effects(a.effect, b, adds, dels)
        w.state -= dels
        w.state |= adds
    g = parse_sexpr(goal) if isinstance(goal, str) else goal
    if not w.holds(g, {}):
        return False, "the plan does not reach the goal"
    return True, ""
