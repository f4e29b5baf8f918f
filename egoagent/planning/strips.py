"""Compile a typed ADL-lite problem to STRIPS with typing (what pyperplan reads), on the domain-model level.

Three compilations, each the textbook one: the existential goal becomes a goal action whose parameters are the
goal's variables (its constants become domain constants); a negative literal (not (p x)) becomes (not-p x), kept
complementary by every effect on p and initialised from the closed world; (not (= ?a ?b)) and (= ?a ?b) become
static (neq-T1-T2 ?a ?b) / (eq-T1-T2 ?a ?b) over the parameters' types. A goal that is not an existential
conjunction (forall, or, imply, a negated compound) is grounded over the problem's objects first (``ground.py``):
one goal action per disjunct, each adding the goal fact; a variable that its static literals allow several objects
for ranges over a unary static predicate of those objects (pyperplan grounds an action over the objects its unary
statics allow). A disjunct whose variables fall into independent groups (every egg in some cabinet: one cabinet
variable per egg) is reached in a goal phase instead of by one action over their product: an action per group
records it and ends the phase in which the domain's actions may run (they need (goal-acting)), so that every group
is checked in the same final state. Conditions in action preconditions stay conjunctive: a disjunction there
raises ``NotStrips``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable

from egoagent.planning.api import Atom
from egoagent.planning.ground import Disjunct, TooLarge, ground_goal, is_conjunctive
from egoagent.planning.pddl import ActionSchema, Domain, SExpr, parse_sexpr, typed_list

GOAL_ACTION = "reach-goal"
GOAL_FACT = "goal-reached"
ACTING = "goal-acting"  # true until a goal phase begins: every domain action needs it then


def is_goal_step(name: str) -> bool:
    """Whether a plan step is one of the compilation's goal actions (dropped from the plan)."""
    low = name.lower()
    return low == GOAL_ACTION or low.startswith(GOAL_ACTION + "-")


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
    g = parse_sexpr(goal) if isinstance(goal, str) else goal
    if is_conjunctive(g):
        goal_params: list[tuple[str, str]] = []
        goal_lits = _flat_literals(g, goal_params)
        d.actions[GOAL_ACTION] = ActionSchema(GOAL_ACTION, goal_params, ["and", *goal_lits], [GOAL_FACT])
        goal_actions = [d.actions[GOAL_ACTION]]
    else:
        try:
            grounded = ground_goal(domain, objects, init_set, g)
        except TooLarge as e:
            raise NotStrips(str(e)) from None
        goal_actions = _goal_actions(d, grounded, init_set)
    d.predicates[GOAL_FACT] = []
    for ga in goal_actions:
        variables = {n.lower() for n, _ in ga.parameters}
        for lit in _flat_literals(ga.precondition, []):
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


def _goal_actions(d: Domain, grounded: list[Disjunct] | bool, init: set[Atom]) -> list[ActionSchema]:
    """Goal actions for a grounded goal, added to ``d`` (with their predicates, and their facts to ``init``): none
    when the goal is false, one without a precondition when it is true (the plan is empty)."""
    if grounded is True:
        grounded = [Disjunct({}, [])]
    if grounded is False:
        return []
    domain_actions = list(d.actions.values())
    out: list[ActionSchema] = []
    counter = itertools.count(1)
    staged = False

    def objects_of(v: str, t: str, objs: list[str]) -> SExpr:
        pred = f"goal-objects-{next(counter)}"
        d.predicates[pred] = [("?x", t)]
        init.update((pred, o) for o in objs)
        return [pred, v]

    for i, dj in enumerate(grounded):
        name = GOAL_ACTION if i == 0 else f"{GOAL_ACTION}-{i + 1}"
        ranges = {v: objects_of(v, dj.params[v], objs) for v, objs in dj.candidates.items()}
        groups, ground = _groups(dj)
        if len(groups) <= 1:
            params = list(dj.params.items())
            pre = ["and", *dj.literals, *ranges.values()]
            out.append(ActionSchema(name, params, pre, [GOAL_FACT]))
            continue
        staged = True
        parts: list[SExpr] = []
        for j, (vs, lits) in enumerate(groups, 1):
            fact = f"goal-part-{i + 1}-{j}"
            d.predicates[fact] = []
            parts.append([fact])
            pre = ["and", *lits, *[ranges[v] for v in vs if v in ranges]]
            params = [(v, dj.params[v]) for v in vs]
            out.append(ActionSchema(f"{name}-part-{j}", params, pre, ["and", [fact], ["not", [ACTING]]]))
        out.append(ActionSchema(name, [], ["and", *ground, *parts], [GOAL_FACT]))
    if staged:
        d.predicates[ACTING] = []
        init.add((ACTING,))
        for a in domain_actions:
            d.actions[a.name] = ActionSchema(
                a.name, a.parameters, ["and", [ACTING], a.precondition], a.effect
            )
    for a in out:
        d.actions[a.name] = a
    return out


def _groups(dj: Disjunct) -> tuple[list[tuple[list[str], list[SExpr]]], list[SExpr]]:
    """A disjunct's literals in groups that share variables (with the groups' variables), and its ground ones."""
    parent = {v: v for v in dj.params}

    def find(v: str) -> str:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    def variables(lit: SExpr) -> list[str]:
        return [str(x) for x in _atom_of(lit)[1:] if str(x) in parent]

    for lit in dj.literals:
        vs = variables(lit)
        for v in vs[1:]:
            parent[find(v)] = find(vs[0])
    groups: dict[str, tuple[list[str], list[SExpr]]] = {}
    for v in dj.params:
        groups.setdefault(find(v), ([], []))[0].append(v)
    ground: list[SExpr] = []
    for lit in dj.literals:
        vs = variables(lit)
        if vs:
            groups[find(vs[0])][1].append(lit)
        else:
            ground.append(lit)
    return list(groups.values()), ground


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
