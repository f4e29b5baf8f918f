"""A small PDDL reader: s-expressions into a typed domain model (types, constants, predicates, action schemas).

The model is what the rest of the planning layer works on: the exploration extension (``explore.py``), the STRIPS
compilation for pyperplan (``strips.py``), the plan validator (``validate.py``) and the tarski writer (``write.py``).
Names keep the case the file gives them; look-ups are case-insensitive, as PDDL is.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Union

from egoagent.errors import UserError
from egoagent.planning.api import Atom, ProblemSpec

SExpr = Union[str, list["SExpr"]]  # noqa: UP007 - a recursive alias needs Union at runtime

_COMMENT = re.compile(r";[^\n]*")
_TOKEN = re.compile(r"\(|\)|[^\s()]+")


MAX_DEPTH = 100  # how deeply an s-expression may nest (real domains and problems stay under 20)


def parse_sexpr(text: str) -> SExpr:
    """One s-expression from ``text`` (comments dropped); ``ValueError`` if unbalanced or nested too deeply."""
    stack: list[list[SExpr]] = [[]]
    for tok in _TOKEN.findall(_COMMENT.sub(" ", text)):
        if tok == "(":
            if len(stack) > MAX_DEPTH:
                raise ValueError(f"nested more than {MAX_DEPTH} levels deep")
            stack.append([])
        elif tok == ")":
            if len(stack) == 1:
                raise ValueError("unbalanced ')'")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok)
    if len(stack) != 1:
        raise ValueError("missing ')'")
    if len(stack[0]) != 1:
        raise ValueError("expected exactly one top-level expression")
    return stack[0][0]


def typed_list(items: list[SExpr]) -> list[tuple[str, str]]:
    """``?a ?b - t ?c`` -> ``[(?a, t), (?b, t), (?c, object)]``."""
    out: list[tuple[str, str]] = []
    pending: list[str] = []
    i = 0
    while i < len(items):
        tok = items[i]
        if tok == "-":
            if i + 1 >= len(items) or not isinstance(items[i + 1], str):
                raise ValueError("'-' without a type name")
            t = str(items[i + 1])
            out += [(n, t) for n in pending]
            pending = []
            i += 2
            continue
        if not isinstance(tok, str):
            raise ValueError(f"unexpected {tok!r} in a typed list")
        pending.append(tok)
        i += 1
    return out + [(n, "object") for n in pending]


@dataclass
class ActionSchema:
    """An action: typed parameters (with ``?``), precondition and effect as s-expressions."""

    name: str
    parameters: list[tuple[str, str]]
    precondition: SExpr
    effect: SExpr


@dataclass
class Domain:
    """A typed PDDL domain."""

    name: str
    requirements: list[str]
    types: dict[str, str]  # type -> parent ("object" has no entry)
    constants: dict[str, str]  # name -> type
    predicates: dict[str, list[tuple[str, str]]]  # name -> typed parameters
    actions: dict[str, ActionSchema]
    text: str = ""  # the file's text, when read from one
    _lower: dict[str, str] = field(default_factory=dict, repr=False)

    def action(self, name: str) -> ActionSchema | None:
        """The action named ``name`` in any case (planners answer in lower case)."""
        if not self._lower:
            self._lower = {a.lower(): a for a in self.actions}
        real = self._lower.get(name.lower())
        return self.actions.get(real) if real else None

    def ancestors(self, t: str) -> list[str]:
        """``t`` and its super-types up to ``object``."""
        out = [t]
        while t in self.types and self.types[t] != t:
            t = self.types[t]
            out.append(t)
        if out[-1] != "object":
            out.append("object")
        return out

    def copy(self, name: str | None = None) -> Domain:
        return Domain(
            name or self.name,
            list(self.requirements),
            dict(self.types),
            dict(self.constants),
            {k: list(v) for k, v in self.predicates.items()},
            dict(self.actions),
        )


def _sections(tree: SExpr, what: str) -> tuple[str, list[list[SExpr]]]:
    if not (isinstance(tree, list) and len(tree) >= 2 and tree[0] == "define" and isinstance(tree[1], list)):
        raise ValueError(f"not a PDDL {what}: expected (define ({what} NAME) ...)")
    head = tree[1]
    if len(head) != 2 or str(head[0]).lower() != what:
        raise ValueError(f"not a PDDL {what}: expected (define ({what} NAME) ...)")
    return str(head[1]), [s for s in tree[2:] if isinstance(s, list) and s]


def parse_domain(text: str) -> Domain:
    """The domain in ``text``; ``ValueError`` naming what is malformed."""
    name, sections = _sections(parse_sexpr(text), "domain")
    d = Domain(name, [], {}, {}, {}, {}, text=text)
    for sec in sections:
        key = str(sec[0]).lower()
        if key == ":requirements":
            d.requirements = [str(r) for r in sec[1:]]
        elif key == ":types":
            for t, parent in typed_list(sec[1:]):
                if t != "object":
                    d.types[t] = parent
        elif key == ":constants":
            d.constants.update(typed_list(sec[1:]))
        elif key == ":predicates":
            for p in sec[1:]:
                if not isinstance(p, list) or not p or not isinstance(p[0], str):
                    raise ValueError(f"bad predicate declaration {p!r}")
                d.predicates[p[0]] = typed_list(p[1:])
        elif key == ":action":
            d.actions[str(sec[1])] = _parse_action(sec)
        elif key in (":functions", ":derived"):
            if len(sec) > 1:
                raise ValueError(
                    f"{key} is not supported (the planning layer handles STRIPS with ADL conditions)"
                )
        else:
            raise ValueError(f"unknown domain section {key}")
    for parent in list(d.types.values()):
        if parent != "object" and parent not in d.types:
            d.types[parent] = "object"
    return d


def _parse_action(sec: list[SExpr]) -> ActionSchema:
    name = str(sec[1])
    fields: dict[str, SExpr] = {}
    for i in range(2, len(sec) - 1, 2):
        fields[str(sec[i]).lower()] = sec[i + 1]
    params = fields.get(":parameters", [])
    if not isinstance(params, list):
        raise ValueError(f"action {name}: :parameters must be a list")
    return ActionSchema(
        name, typed_list(params), fields.get(":precondition", ["and"]), fields.get(":effect", ["and"])
    )


def parse_problem(text: str) -> tuple[str, ProblemSpec]:
    """``(domain name, ProblemSpec)`` of a problem file; the goal stays PDDL text."""
    name, sections = _sections(parse_sexpr(text), "problem")
    objects: dict[str, str] = {}
    init: set[Atom] = set()
    goal = "(and)"
    domain = ""
    for sec in sections:
        key = str(sec[0]).lower()
        if key == ":domain":
            domain = str(sec[1])
        elif key == ":objects":
            objects.update(typed_list(sec[1:]))
        elif key == ":init":
            for a in sec[1:]:
                if not isinstance(a, list) or not all(isinstance(x, str) for x in a):
                    raise ValueError(f"only ground atoms are supported in :init, got {a!r}")
                init.add(tuple(str(x) for x in a))
        elif key == ":goal":
            goal = to_text(sec[1])
        elif key in (":requirements", ":metric"):
            continue
        else:
            raise ValueError(f"unknown problem section {key}")
    return domain, ProblemSpec(name=name, objects=objects, init=init, goal=goal)


def to_text(e: SExpr) -> str:
    return e if isinstance(e, str) else "(" + " ".join(to_text(x) for x in e) + ")"


@lru_cache(maxsize=16)
def _load(path: str, mtime: float) -> Domain:
    try:
        return parse_domain(Path(path).read_text())
    except ValueError as e:
        raise UserError(
            f"cannot read PDDL domain {path}: {e}", "give a typed STRIPS/ADL domain file"
        ) from None


def _check_file(p: Path, what: str) -> None:
    """A one-line error when ``p`` is not a readable file: missing, or a directory."""
    if p.is_dir():
        raise UserError(f"{what} file {p} is a directory", f"give the path of a PDDL {what} file in it")
    if not p.is_file():
        raise UserError(f"{what} file {p} does not exist", f"give an existing PDDL {what} file")


def load_domain(path: str | Path) -> Domain:
    """The domain in ``path``, parsed once per file version."""
    p = Path(path)
    _check_file(p, "domain")
    return _load(str(p.resolve()), p.stat().st_mtime)


def load_problem(path: str | Path) -> ProblemSpec:
    p = Path(path)
    _check_file(p, "problem")
    try:
        return parse_problem(p.read_text())[1]
    except ValueError as e:
        raise UserError(f"cannot read PDDL problem {p}: {e}") from None
