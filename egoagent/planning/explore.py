"""Algorithm 1's exploration problem, built generically for any domain: ExploreAct copies per action and anchor.

For each exploration action a (with the parameter that takes the anchor) and each unvisited anchor o whose type
fits that parameter, ExploreAct(a, o) is a copy of a with the parameter bound to o, (unvisited o) added to its
precondition and (explored), (not (unvisited o)) to its effect. The goal becomes (and (explored) (not (holdsAny)))
(the hand condition only where the domain declares ``holdsAny``, and the problem asks for it: ``hand_empty``).
Anchors become domain constants.
"""

from __future__ import annotations

from dataclasses import dataclass

from egoagent.errors import UserError
from egoagent.planning.api import ExploreSpec, ProblemSpec
from egoagent.planning.pddl import ActionSchema, Domain, SExpr

UNVISITED = "unvisited"
EXPLORED = "explored"
HAND = "holdsAny"
SEP = "__explore__"


@dataclass(frozen=True)
class ExploreCopy:
    """Where an ExploreAct copy came from: the action, the anchor's parameter position, the anchor."""

    action: str
    position: int
    anchor: str


def substitute(e: SExpr, var: str, value: str) -> SExpr:
    if isinstance(e, str):
        return value if e.lower() == var.lower() else e
    return [substitute(x, var, value) for x in e]


def _conj(e: SExpr) -> list[SExpr]:
    if isinstance(e, list) and e and isinstance(e[0], str) and e[0].lower() == "and":
        return list(e[1:])
    return [e]


def explore_problem(domain: Domain, spec: ProblemSpec) -> tuple[Domain, ProblemSpec, dict[str, ExploreCopy]]:
    """The exploration domain and problem for ``spec.explore``, and how to map ExploreAct copies back."""
    ex: ExploreSpec | None = spec.explore
    if ex is None:
        raise ValueError("explore_problem needs spec.explore")
    d = domain.copy(domain.name)
    d.predicates.setdefault(UNVISITED, [("?x", "object")])
    d.predicates.setdefault(EXPLORED, [])
    for name in ex.exclude_actions:
        d.actions.pop(name, None)
    missing = [o for o in ex.anchors if o not in spec.objects]
    if missing:
        raise UserError(f"exploration anchors {missing} are not objects of problem {spec.name}")
    copies: dict[str, ExploreCopy] = {}
    for aname, param in ex.actions.items():
        a = domain.action(aname)
        if a is None:
            raise UserError(
                f"exploration action {aname!r} is not in domain {domain.name}",
                f"use one of {', '.join(domain.actions)}",
            )
        names = [p.lower() for p, _ in a.parameters]
        if param.lower() not in names:
            raise UserError(f"action {a.name} has no parameter {param}", f"use one of {', '.join(names)}")
        pos = names.index(param.lower())
        ptype = a.parameters[pos][1]
        for o in ex.anchors:
            if ptype not in domain.ancestors(spec.objects[o]):
                continue
            cname = f"{a.name}{SEP}{o}"
            pre = _conj(substitute(a.precondition, param, o)) + [[UNVISITED, o]]
            eff = _conj(substitute(a.effect, param, o)) + [[EXPLORED], ["not", [UNVISITED, o]]]
            params = [p for i, p in enumerate(a.parameters) if i != pos]
            d.actions[cname] = ActionSchema(cname, params, ["and", *pre], ["and", *eff])
            copies[cname.lower()] = ExploreCopy(a.name, pos, o)
    if not copies:
        raise UserError(
            f"no exploration action fits the anchors of problem {spec.name}",
            "check the exploration actions' anchor parameters against the anchors' types",
        )
    for o in ex.anchors:
        d.constants[o] = spec.objects[o]
    return d, explore_task(d, spec), copies


def explore_task(explore_domain: Domain, spec: ProblemSpec) -> ProblemSpec:
    """The exploration problem of ``spec`` over an exploration domain already built for its anchors.

    A spec that differs only in objects other than the anchors (a pruned one) shares the domain.
    """
    ex = spec.explore
    if ex is None:
        raise ValueError("explore_task needs spec.explore")
    hand = HAND in explore_domain.predicates and ex.hand_empty
    goal = f"(and ({EXPLORED}) (not ({HAND})))" if hand else f"({EXPLORED})"
    init = set(spec.init) | {(UNVISITED, o) for o in ex.anchors}
    objects = {k: v for k, v in spec.objects.items() if k not in ex.anchors}
    return ProblemSpec(spec.name, objects, init, goal, None)


def map_back(step: tuple[str, ...], copies: dict[str, ExploreCopy]) -> tuple[str, ...]:
    """An ExploreAct step as the original action with the anchor put back at its parameter position."""
    c = copies.get(step[0].lower())
    if c is None:
        return step
    args = list(step[1:])
    args.insert(c.position, c.anchor)
    return (c.action, *args)
