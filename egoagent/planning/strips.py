"""Compile a typed ADL-lite problem to STRIPS with typing (what pyperplan reads), on the domain-model level.

Three compilations, each the textbook one: the existential goal becomes a goal action whose parameters are the
goal's variables (its constants become domain constants); a negative literal (not (p x)) becomes (not-p x), kept
complementary by every effect on p and initialised from the closed world; (not (= ?a ?b)) and (= ?a ?b) become
static (neq-T1-T2 ?a ?b) / (eq-T1-T2 ?a ?b) over the parameters' types. Disjunctions are not compiled (the agent's
goals are conjunctions); they raise ``NotStrips``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable

from egoagent.planning.api import Atom
from egoagent.planning.pddl import ActionSchema, Domain, SExpr, parse_sexpr, typed_list

GOAL_ACTION = "reach-goal"
GOAL_FACT = "goal-reached"


# The most initial facts the closed-world and equality compilations may add (they grow as the product of the
# objects of the predicate's types: (neq-location-location ?a ?b) over 2,000 locations is 4 million facts).
MAX_COMPILED_FACTS = 100_000


class NotStrips(ValueError):
    """The problem uses something this compilation does not handle (a disjunction, a universal condition)."""


def _flat_literals(e: SExpr, params: list[tuple[str, str]]) -> list[SExpr]:
    """A condition as a list of literals; existential variables (in positive conjunctions) join ``params``."""
    if isinstance(e, str) or not e:
        raise NotStrips(f"bad condition {e!r}")
    head = str(e[0]).lower()
    if head == "and":
        return [lit for x in e[1:] for lit in _flat_literals(x, params)]
    if head == "exists":
        decl = e[1]
        if not isinstance(decl, list):
            raise NotStrips("bad exists")
        params.extend(typed_list(decl))
        return _flat_literals(e[2], params)
    if head == "not":
        inner = e[1]
        if (
            isinstance(inner, list)
            and inner
            and str(inner[0]).lower() in ("and", "or", "exists", "forall", "not")
        ):
            raise NotStrips(f"negated compound condition {e!r} is not STRIPS")
        return [e]
    if head in ("or", "forall", "imply", "when"):
        raise NotStrips(f"{head} conditions are not compiled to STRIPS")
    return [e]


def _effect_literals(e: SExpr) -> list[SExpr]:
    if isinstance(e, str) or not e:
        raise NotStrips(f"bad effect {e!r}")
    head = str(e[0]).lower()
    if head == "and":
        return [x for sub in e[1:] for x in _effect_literals(sub)]
    if head in ("forall", "when"):
        raise NotStrips(f"{head} effects are not compiled to STRIPS")
    return [e]


def to_strips(
    domain: Domain, objects: dict[str, str], init: Iterable[Atom], goal: str | SExpr
) -> tuple[Domain, dict[str, str], set[Atom], SExpr]:
    """The STRIPS domain, objects, init and goal; the plan's ``reach-goal`` step is to be dropped."""
    d = domain.copy()
    d.requirements = [":strips", ":typing"]
    init_set = set(init)
    all_objects = {**domain.constants, **objects}
    goal_params: list[tuple[str, str]] = []
    goal_lits = _flat_literals(parse_sexpr(goal) if isinstance(goal, str) else goal, goal_params)
    d.actions[GOAL_ACTION] = ActionSchema(GOAL_ACTION, goal_params, ["and", *goal_lits], [GOAL_FACT])
    d.predicates[GOAL_FACT] = []
    variables = {n.lower() for n, _ in goal_params}
    for lit in goal_lits:
        for tok in _atom_of(lit)[1:]:
            if isinstance(tok, str) and not tok.startswith("?") and tok.lower() not in variables:
                if tok not in all_objects:
                    raise NotStrips(f"goal names unknown object {tok}")
                d.constants[tok] = all_objects[tok]

    negated: set[str] = set()
    equalities: dict[str, tuple[bool, str, str]] = {}
    new_actions: dict[str, ActionSchema] = {}
    for a in d.actions.values():
        params = list(a.parameters)
        lits = _flat_literals(a.precondition, params)
        ptype = {n.lower(): t for n, t in params}
        pre: list[SExpr] = []
        for lit in lits:
            atom = _atom_of(lit)
            positive = lit is atom
            if str(atom[0]) == "=":
                t1, t2 = (ptype.get(str(x).lower(), all_objects.get(str(x), "object")) for x in atom[1:3])
                name = f"{'eq' if positive else 'neq'}-{t1}-{t2}"
                equalities[name] = (positive, t1, t2)
                pre.append([name, *atom[1:]])
            elif positive:
                pre.append(atom)
            else:
                negated.add(str(atom[0]))
                pre.append([f"not-{atom[0]}", *atom[1:]])
        new_actions[a.name] = ActionSchema(
            a.name, params, ["and", *pre], ["and", *_effect_literals(a.effect)]
        )
    for a in new_actions.values():
        eff: list[SExpr] = []
        for lit in _effect_literals(a.effect):
            atom = _atom_of(lit)
            eff.append(lit)
            if str(atom[0]) in negated:
                comp = [f"not-{atom[0]}", *atom[1:]]
                eff.append(comp if lit is not atom else ["not", comp])
        a.effect = ["and", *eff]
    d.actions = new_actions

    by_type = _objects_by_type(d, all_objects)
    added = sum(
        math.prod(len(by_type.get(t, [])) for _, t in sig)
        for sig in [d.predicates[p] for p in negated]
        + [[("?a", t1), ("?b", t2)] for _, t1, t2 in equalities.values()]
    )
    if added > MAX_COMPILED_FACTS:  # a bound known before any is made: writing 4 million took over 40 s
        raise NotStrips(
            f"compiling it to STRIPS would add about {added:,} initial facts (over {MAX_COMPILED_FACTS:,}); "
            "fast-downward reads the problem as it is"
        )
    for p in negated:
        sig = d.predicates[p]
        d.predicates[f"not-{p}"] = sig
        true = {tuple(x.lower() for x in t[1:]) for t in init_set if t[0] == p}
        for combo in itertools.product(*[by_type.get(t, []) for _, t in sig]):
            if tuple(x.lower() for x in combo) not in true:
                init_set.add((f"not-{p}", *combo))
    for name, (positive, t1, t2) in equalities.items():
        d.predicates[name] = [("?a", t1), ("?b", t2)]
        for x, y in itertools.product(by_type.get(t1, []), by_type.get(t2, [])):
            if (x == y) == positive:
                init_set.add((name, x, y))
    problem_objects = {k: v for k, v in objects.items() if k not in d.constants}
    return d, problem_objects, init_set, [GOAL_FACT]


def _atom_of(lit: SExpr) -> list[SExpr]:
    if isinstance(lit, list) and lit and str(lit[0]).lower() == "not" and isinstance(lit[1], list):
        return lit[1]
    if not isinstance(lit, list):
        raise NotStrips(f"bad literal {lit!r}")
    return lit


def _objects_by_type(domain: Domain, objects: dict[str, str]) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for o, t in objects.items():
        for anc in domain.ancestors(t):
            out.setdefault(anc, []).append(o)
    return out
