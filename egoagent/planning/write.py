"""Write a domain model and a problem as PDDL text with tarski (no grounding: only the true atoms are written).

A domain's tarski language (its sorts and predicates) is built once and reused: each call adds its constants to
it and takes them out again when the text is written (``_language``).
"""

from __future__ import annotations

import re
import threading
from collections.abc import Iterable, Iterator
from contextlib import contextmanager

import tarski.fstrips as fs
import tarski.model
from tarski.io import fstrips as tio
from tarski.io.fstrips import FstripsWriter
from tarski.syntax import Constant, Formula, Variable, exists, forall, land, lor, neg, symref
from tarski.theories import Theory

from egoagent.errors import UserError
from egoagent.planning.api import Atom
from egoagent.planning.pddl import ActionSchema, Domain, SExpr, parse_sexpr

ActionKey = tuple[str, str, str, str]  # name and the reprs of parameters, precondition, effect
SkeletonKey = tuple[
    str, tuple[tuple[str, str], ...], tuple[str, ...], tuple[tuple[tuple[str, str], ...], ...]
]


def _skeleton_key(domain: Domain) -> SkeletonKey:
    """What a domain's language is made of: its name, types and predicates with their parameters (in order)."""
    preds = domain.predicates
    return domain.name, tuple(domain.types.items()), tuple(preds), tuple(map(tuple, preds.values()))


class _Skeleton:
    """A domain's tarski language with its sorts and predicates and no constants; one call at a time uses it."""

    def __init__(self, domain: Domain) -> None:
        self.lang = fs.language(domain.name, theories=[Theory.EQUALITY])
        self.sorts = {"object": self.lang.Object}
        for t in _topological(domain.types):
            self.sorts[t] = self.lang.sort(t, self.sorts[domain.types[t]])
        self.preds = {
            p.lower(): self.lang.predicate(p, *[self.sort(t) for _, t in params])
            for p, params in domain.predicates.items()
        }
        # the types each type fits (tarski's own subtype relation, asked once)
        self.fits = {
            t: {u for u, su in self.sorts.items() if self.lang.is_subtype(s, su)}
            for t, s in self.sorts.items()
        }
        # a predicate (lower case) -> its tarski signature and its parameters' type names
        self.heads = {low: (p.signature, tuple(s.name for s in p.sort)) for low, p in self.preds.items()}
        self.lock = threading.Lock()
        # what tarski wrote for an action over this language, and the constants (with types) the action names
        self.action_texts: dict[ActionKey, tuple[str, tuple[tuple[str, str], ...]]] = {}
        self.section_texts: dict[str, str] = {}  # what tarski wrote for the :types and :predicates sections

    def sort(self, t: str):  # noqa: ANN201 - a tarski Sort
        """The sort of PDDL type ``t``; ``UserError`` for an undeclared type."""
        try:
            return self.sorts[t]
        except KeyError:
            raise UserError(
                f"unknown PDDL type {t!r}", f"declare it in the domain's :types ({', '.join(self.sorts)})"
            ) from None

    def clear(self) -> None:
        """Take every constant out of the language again (tarski has no call for it: its own tables)."""
        lang = self.lang
        for name in lang._constants:  # noqa: SLF001
            lang._global_index.pop(name, None)  # noqa: SLF001
        lang._constants.clear()  # noqa: SLF001
        for s in self.sorts.values():
            s._domain.clear()  # noqa: SLF001


_SKELETONS: dict[SkeletonKey, _Skeleton] = {}
_MAX_SKELETONS = 16
_MAX_ACTION_TEXTS = 4096  # per language


@contextmanager
def _language(domain: Domain, objects: dict[str, str]) -> Iterator[_Builder]:
    """A builder over ``domain``'s cached language with its constants and ``objects`` added for the call."""
    key = _skeleton_key(domain)
    sk = _SKELETONS.get(key)
    if sk is None:
        sk = _Skeleton(domain)
        if len(_SKELETONS) >= _MAX_SKELETONS:
            _SKELETONS.pop(next(iter(_SKELETONS)))
        _SKELETONS[key] = sk
    if not sk.lock.acquire(blocking=False):  # in use (another thread): a language of the call's own
        sk = _Skeleton(domain)
        sk.lock.acquire()
    try:
        yield _Builder(sk, domain, objects)
    finally:
        sk.clear()
        sk.lock.release()


class _Builder:
    """Turns s-expressions into tarski formulas and effects over one language with the call's constants."""

    def __init__(self, skeleton: _Skeleton, domain: Domain, objects: dict[str, str]) -> None:
        self.lang = skeleton.lang
        self.preds = skeleton.preds
        self.fits = skeleton.fits
        self.skeleton = skeleton
        self.named: set[str] = set()  # the constants the formulas built so far name (lower case)
        self.consts: dict[str, Constant] = {}
        self.kinds: dict[str, str] = {}  # constant (lower case) -> its type
        for name, t in {**domain.constants, **objects}.items():
            if name.lower() in self.consts:
                continue
            self.consts[name.lower()] = self.lang.constant(name, skeleton.sort(t))
            self.kinds[name.lower()] = t
        self.domain_constants = [self.consts[c.lower()] for c in domain.constants]

    def term(self, tok: str, scope: dict[str, Variable]):  # noqa: ANN201 - a tarski Term
        low = tok.lower()
        if low in scope:
            return scope[low]
        if low in self.consts:
            self.named.add(low)
            return self.consts[low]
        raise _unknown_term(tok)

    def atom(self, e: list[SExpr], scope: dict[str, Variable]) -> Formula:
        head = str(e[0])
        args = [self.term(str(a), scope) for a in e[1:]]
        if head == "=":
            return args[0] == args[1]
        pred = self.preds.get(head.lower())
        if pred is None:
            raise UserError(f"unknown predicate {head!r} in a PDDL formula", "use the domain's predicates")
        return pred(*args)

    def action_text(self, prob: fs.Problem, a: ActionSchema) -> str:
        """tarski's text of action ``a``; the same action is written once per language, and its text reused in
        the calls where the constants it names have the types they had when it was written."""
        key = (a.name, repr(a.parameters), repr(a.precondition), repr(a.effect))
        hit = self.skeleton.action_texts.get(key)
        if hit is not None and all(self.kinds.get(n) == t for n, t in hit[1]):
            return hit[0]
        self.named = set()
        params, scope = self.variables(_decl(a.parameters), {})
        act = prob.action(a.name, params, self.formula(a.precondition, scope), self.effects(a.effect, scope))
        text = FstripsWriter.get_action(act)
        texts = self.skeleton.action_texts
        if len(texts) >= _MAX_ACTION_TEXTS:
            texts.pop(next(iter(texts)))
        texts[key] = (text, tuple((n, self.kinds[n]) for n in self.named))
        return text

    def init(self, model: tarski.model.Model, atoms: Iterable[Atom]) -> None:
        """Put ``atoms`` into ``model``'s extensions, checked here (predicate, arity, objects and their types)."""
        heads = self.skeleton.heads
        refs = {low: (symref(c), self.fits[self.kinds[low]]) for low, c in self.consts.items()}
        ext = model.predicate_extensions
        for atom in atoms:
            head = heads.get(atom[0].lower())
            if head is None:
                raise UserError(
                    f"initial atom {atom} uses an unknown predicate", "use the domain's predicates"
                )
            signature, params = head
            if len(atom) - 1 != len(params):
                raise UserError(f"initial atom {atom}: {signature[0]} takes {len(params)} arguments")
            point = []
            for x, want in zip(atom[1:], params, strict=True):
                ref = refs.get(x.lower())
                if ref is None:
                    raise _unknown_term(x)
                if want not in ref[1]:
                    raise UserError(f"initial atom {atom}: {x} is a {self.kinds[x.lower()]}, not a {want}")
                point.append(ref[0])
            ext.setdefault(signature, set()).add(tuple(point))

    def variables(
        self, decl: SExpr, scope: dict[str, Variable]
    ) -> tuple[list[Variable], dict[str, Variable]]:
        from egoagent.planning.pddl import typed_list

        if not isinstance(decl, list):
            raise UserError(f"bad variable list {decl!r}")
        try:
            names = typed_list(decl)
        except ValueError as e:
            raise UserError(f"bad variable list {decl!r}: {e}") from None
        taken = {v.symbol.lower() for v in scope.values()}
        vs = []
        inner = dict(scope)
        for n, t in names:
            symbol = n.lstrip("?")
            k = 1
            while (
                symbol.lower() in taken
            ):  # a variable of an enclosing quantifier has the name: rename this one
                k += 1
                symbol = f"{n.lstrip('?')}{k}"
            taken.add(symbol.lower())
            v = self.lang.variable(symbol, self.skeleton.sort(t))
            vs.append(v)
            inner["?" + n.lstrip("?").lower()] = v
        return vs, inner

    def formula(self, e: SExpr, scope: dict[str, Variable]) -> Formula:
        if isinstance(e, str) or not e:
            raise UserError(f"bad PDDL formula {e!r}")
        head = str(e[0]).lower()
        if head == "and":
            parts = [self.formula(x, scope) for x in e[1:]]
            return land(*parts, flat=True) if len(parts) > 1 else (parts[0] if parts else land())
        if head == "or":
            parts = [self.formula(x, scope) for x in e[1:]]
            return lor(*parts, flat=True) if len(parts) > 1 else parts[0]
        if head == "not":
            return neg(self.formula(e[1], scope))
        if head in ("exists", "forall"):
            vs, inner = self.variables(e[1], scope)
            body = self.formula(e[2], inner)
            return exists(*vs, body) if head == "exists" else forall(*vs, body)
        if head == "imply":
            return lor(neg(self.formula(e[1], scope)), self.formula(e[2], scope))
        return self.atom(e, scope)

    def effects(self, e: SExpr, scope: dict[str, Variable]) -> list:
        if isinstance(e, str) or not e:
            raise UserError(f"bad PDDL effect {e!r}")
        head = str(e[0]).lower()
        if head == "and":
            return [x for sub in e[1:] for x in self.effects(sub, scope)]
        if head == "not":
            return [fs.DelEffect(self.atom(e[1], scope))]  # type: ignore[arg-type]
        if head == "forall":
            vs, inner = self.variables(e[1], scope)
            return [fs.UniversalEffect(vs, self.effects(e[2], inner))]
        if head == "when":
            cond = self.formula(e[1], scope)
            out = []
            for eff in self.effects(e[2], scope):
                eff.condition = cond
                out.append(eff)
            return out
        return [fs.AddEffect(self.atom(e, scope))]


def _unknown_term(tok: str) -> UserError:
    return UserError(
        f"unknown object or variable {tok!r} in a PDDL formula", "declare it in the problem's objects"
    )


def _topological(types: dict[str, str]) -> list[str]:
    done: list[str] = []
    seen: set[str] = set()

    def visit(t: str, depth: int = 0) -> None:
        if t in seen or t == "object" or depth > 50:
            return
        visit(types.get(t, "object"), depth + 1)
        seen.add(t)
        done.append(t)

    for t in types:
        visit(t)
    return done


def write_pddl(
    domain: Domain,
    problem_name: str,
    objects: dict[str, str],
    init: Iterable[Atom],
    goal: str | SExpr,
    *,
    with_domain: bool = True,
    base: Domain | None = None,
) -> tuple[str, str]:
    """``(domain text, problem text)`` written by tarski; the domain text is empty with ``with_domain=False``.

    ``base``: a domain that ``domain`` extends (an exploration domain's original); the actions they share are
    not written again, their text is the one tarski wrote for ``base``.
    """
    shared = _action_texts(base) if with_domain and base is not None and _extends(domain, base) else {}
    with _language(domain, objects) as b:
        prob = fs.create_fstrips_problem(b.lang, problem_name, domain.name)
        texts: list[str] = []
        if with_domain:
            for a in domain.actions.values():
                if a.name in shared and base is not None and base.actions.get(a.name) is a:
                    texts.append(shared[a.name])
                    continue
                texts.append(b.action_text(prob, a))
        b.init(prob.init, init)
        g = parse_sexpr(goal) if isinstance(goal, str) else goal
        prob.goal = b.formula(g, {})
        w = _Writer(prob, texts, b.skeleton.section_texts)
        dom_text = ""
        if with_domain:
            reqs = [*(domain.requirements or [":strips", ":typing"]), *goal_requirements(domain, g)]
            dom_text = _tidy(_requirements(w.print_domain(b.domain_constants), reqs))
        return dom_text, w.print_instance(b.domain_constants)


class _Writer(FstripsWriter):
    """tarski's writer with the actions' text given (some written by it for an earlier domain or call), and the
    :types and :predicates sections written once per language (``sections``, filled on first use)."""

    def __init__(self, problem: fs.Problem, action_texts: list[str], sections: dict[str, str]) -> None:
        super().__init__(problem)
        self.action_texts = action_texts
        self.sections = sections

    def get_actions(self) -> str:
        return "\n".join(self.action_texts)

    def print_instance(self, constant_objects: list[Constant] | None = None) -> str:
        """tarski's instance text with the initial state in sorted order: tarski prints it in the order of its
        sets, which Python's per-process hash seed decides, so the same problem would read differently (and a
        planner's choice among equal plans change) from one process to the next."""
        constants = {symref(c) for c in constant_objects} if constant_objects else set()
        atoms = sorted(
            f"({sig[0]} {tio.print_term_ref_list(point)})"
            for sig, ext in self.problem.init.predicate_extensions.items()
            for point in ext
        )
        return tio.load_tpl("fstrips_instance.tpl").format(
            header_info="",
            domain_name=self.problem.domain_name,
            problem_name=self.problem.name,
            objects=tio.print_objects(
                [c for c in self.problem.language.constants() if symref(c) not in constants]
            ),
            init=tio.linebreaks(atoms, indentation=2, indent_first=False),
            goal=tio.print_goal(self.problem),
            constraints=tio.print_problem_constraints(self.problem),
            domain_bounds=tio.print_domain_bounds(self.problem),
            metric=tio.print_problem_metric(self.problem),
        )

    def get_types(self) -> str:
        if "types" not in self.sections:
            self.sections["types"] = super().get_types()
        return self.sections["types"]

    def get_predicates(self) -> str:
        if "predicates" not in self.sections:
            self.sections["predicates"] = super().get_predicates()
        return self.sections["predicates"]


def _extends(domain: Domain, base: Domain) -> bool:
    """Whether ``domain`` has ``base``'s types, and its predicates and constants with the same signatures."""
    return (
        domain.types == base.types
        and all(domain.predicates.get(p) == sig for p, sig in base.predicates.items())
        and all(domain.constants.get(c) == t for c, t in base.constants.items())
    )


_ACTION_TEXT: dict[int, tuple[Domain, dict[str, str]]] = {}


def _action_texts(domain: Domain) -> dict[str, str]:
    """The tarski-written text of each action of a domain that does not change between calls (written once)."""
    hit = _ACTION_TEXT.get(id(domain))
    if hit is None or hit[0] is not domain:
        with _language(domain, {}) as b:
            prob = fs.create_fstrips_problem(b.lang, "any", domain.name)
            texts = {}
            for a in domain.actions.values():
                params, scope = b.variables(_decl(a.parameters), {})
                act = prob.action(
                    a.name, params, b.formula(a.precondition, scope), b.effects(a.effect, scope)
                )
                texts[a.name] = FstripsWriter.get_action(act)
        hit = _ACTION_TEXT[id(domain)] = (domain, texts)
    return hit[1]


_EMPTY_SECTION = re.compile(r"\(:(functions|constants)\s*\)")
_BARE_OBJECT = re.compile(r"\n[ \t]*object[ \t]*\n(?=[ \t]*\))")


def _tidy(text: str) -> str:
    """Drop what tarski always writes and pyperplan rejects: empty sections, a bare ``object`` type line."""
    return _BARE_OBJECT.sub("\n", _EMPTY_SECTION.sub("", text))


def _decl(params: list[tuple[str, str]]) -> list[SExpr]:
    out: list[SExpr] = []
    for n, t in params:
        out += [n, "-", t]
    return out


# What each connective of a goal needs declared, and the requirements that include others.
_NEEDS = {
    "forall": ":universal-preconditions",
    "exists": ":existential-preconditions",
    "or": ":disjunctive-preconditions",
    "imply": ":disjunctive-preconditions",
    "not": ":negative-preconditions",
    "=": ":equality",
}
_INCLUDES = {
    ":adl": {
        ":strips",
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":equality",
        ":quantified-preconditions",
        ":existential-preconditions",
        ":universal-preconditions",
        ":conditional-effects",
    },
    ":quantified-preconditions": {":existential-preconditions", ":universal-preconditions"},
}


def goal_requirements(domain: Domain, goal: SExpr) -> list[str]:
    """The requirements ``goal`` uses that ``domain``'s :requirements do not declare (in a stable order)."""
    used: set[str] = set()
    stack = [goal]
    while stack:
        e = stack.pop()
        if isinstance(e, str) or not e:
            continue
        head = str(e[0]).lower()
        if head in _NEEDS:
            used.add(_NEEDS[head])
        if head in ("and", "or", "not", "imply"):
            stack.extend(e[1:])
        elif head in ("exists", "forall") and len(e) > 2:
            stack.append(e[2])
    declared = {r.lower() for r in domain.requirements}
    for r in list(declared):
        declared |= _INCLUDES.get(r, set())
    return [r for r in dict.fromkeys(_NEEDS.values()) if r in used and r not in declared]


def with_goal_requirements(text: str, domain: Domain, goal: str | SExpr) -> str:
    """A domain text with the requirements ``goal`` uses added to its :requirements line (``text`` if none)."""
    extra = goal_requirements(domain, parse_sexpr(goal) if isinstance(goal, str) else goal)
    if not extra:
        return text
    start = text.find("(:requirements")
    end = text.find(")", start)
    if start < 0 or end < 0:
        return text
    return text[:end] + " " + " ".join(extra) + text[end:]


def _requirements(text: str, reqs: list[str]) -> str:
    """tarski writes only :typing/:equality; keep the domain's own requirement list (other readers need it)."""
    start = text.find("(:requirements")
    end = text.find(")", start)
    if start < 0 or end < 0:
        return text
    return text[:start] + "(:requirements " + " ".join(reqs) + text[end:]


_DOMAIN_TEXT: dict[int, tuple[Domain, str]] = {}


def domain_text(domain: Domain) -> str:
    """The tarski-written text of a domain that does not change between calls (written once per domain)."""
    hit = _DOMAIN_TEXT.get(id(domain))
    if hit is None or hit[0] is not domain:
        text = write_pddl(domain, "any", {}, (), "(and)")[0]
        hit = _DOMAIN_TEXT[id(domain)] = (domain, text)
    return hit[1]
