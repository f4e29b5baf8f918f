"""egoagent's modules import one another without a circle, and no floor imports one above it.

Read from the source with ``ast``: every import counts, also one inside a function or under ``TYPE_CHECKING`` (a
lazy import still ties the modules together). A room is a top-level package or module of egoagent (``sim``,
``language``, ``catalogue``, ...); the rules say which rooms each one must never import.
"""

from __future__ import annotations

import ast
from pathlib import Path

import egoagent

ROOT = Path(egoagent.__file__).resolve().parent

# room -> the rooms it must never import: those that stand above it (data flows environment -> perception -> mental
# state -> PDDL -> planner -> skills -> environment; the goal catalogue and the goal model lie below all who use them).
ABOVE_THE_SIMULATOR = {
    "domains",
    "agent",
    "perception",
    "language",
    "evaluation",
    "config",
    "envs",
    "cli",
    "bench",
}
NEVER: dict[str, set[str]] = {
    "sim": ABOVE_THE_SIMULATOR,
    "language": {"domains", "agent", "sim", "perception", "evaluation", "envs", "cli", "bench"},
    "catalogue": ABOVE_THE_SIMULATOR | {"sim", "planning"},
    "goals": ABOVE_THE_SIMULATOR | {"sim", "catalogue", "formulas"},
    "formulas": ABOVE_THE_SIMULATOR | {"sim", "catalogue"},
    "planning": ABOVE_THE_SIMULATOR | {"sim", "catalogue", "goals", "formulas"},
    "agent": {"domains", "sim", "perception", "language", "evaluation", "cli", "bench"},
    "errors": {p.stem for p in ROOT.iterdir() if p.stem not in ("errors", "__init__", "__pycache__")},
}
# The one module that breaks a rule today, and why: agent/episode.py runs an episode by environment id, so it makes
# the environment and its domain through the registries (egoagent.envs, egoagent.domains). It is the composition
# root, and belongs above the domains with the public API; until it moves, it alone may import them.
EXEMPT: dict[str, set[str]] = {"egoagent.agent.episode": {"domains"}}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules() -> dict[str, Path]:
    return {module_name(p): p for p in sorted(ROOT.rglob("*.py"))}


def imports(path: Path, known: set[str]) -> set[str]:
    """The egoagent modules ``path`` imports (``from egoagent.sim import vocab`` is egoagent.sim.vocab)."""
    me = module_name(path)
    package = me if path.name == "__init__.py" else me.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = package.split(".")[: len(package.split(".")) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            names = [f"{base}.{a.name}" if f"{base}.{a.name}" in known else base for a in node.names]
        else:
            continue
        for name in names:
            while name and name not in known:  # egoagent.sim.render.Renderer -> egoagent.sim.render
                name = name.rpartition(".")[0]
            if name.startswith("egoagent.") and name != me:
                out.add(name)
    return out


def graph() -> dict[str, set[str]]:
    mods = modules()
    return {m: imports(p, set(mods)) for m, p in mods.items()}


def circles(g: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return found


def room(module: str) -> str:
    return module.split(".")[1] if "." in module else ""


def upward(g: dict[str, set[str]]) -> list[str]:
    """Each import that breaks a rule of ``NEVER``, as "importer -> imported"."""
    bad = []
    for m, targets in sorted(g.items()):
        for t in sorted(targets):
            if room(t) in NEVER.get(room(m), set()) - EXEMPT.get(m, set()):
                bad.append(f"{m} -> {t}")
    return bad


def test_the_checker_finds_circles_and_upward_imports() -> None:
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}, "e": {"e2"}, "e2": set()}
    assert circles(g) == [["a", "b", "c"]]
    assert upward({"egoagent.sim.tasks": {"egoagent.domains.alfred", "egoagent.goals"}}) == [
        "egoagent.sim.tasks -> egoagent.domains.alfred"
    ]


def test_the_parse_sees_the_package() -> None:
    g = graph()
    assert {
        "egoagent.sim.render",
        "egoagent.sim.render.raster",
        "egoagent.catalogue",
        "egoagent.language.parser",
    } <= set(g)
    assert "egoagent.catalogue" in g["egoagent.sim.tasks"]  # from egoagent.catalogue import ...
    assert "egoagent.sim.vocab" in g["egoagent.sim.tasks"]  # from egoagent.sim import vocab
    assert "egoagent.sim.render" in g["egoagent.sim.env"]  # from egoagent.sim.render import Renderer
    assert "egoagent.sim.render.raster" in g["egoagent.sim.render.renderer"]
    assert "egoagent.language.parser" in g["egoagent.domains.alfred.goal_revision"]  # a lazy import counts


def test_no_import_circle() -> None:
    assert circles(graph()) == []


def test_no_floor_imports_one_above_it() -> None:
    assert upward(graph()) == []


def test_the_exemptions_are_still_needed() -> None:
    """An exemption that no import uses any more is stale: remove it."""
    g = graph()
    for m, rooms in EXEMPT.items():
        assert rooms <= {room(t) for t in g.get(m, set())}, m
