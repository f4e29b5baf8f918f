"""The planning package has no import circle, and the planner process's bottom layer imports nothing above it.

Every import counts, also one inside a function (a lazy import still ties the modules together).
"""

from __future__ import annotations

import ast
from pathlib import Path

import egoagent.planning

PACKAGE = "egoagent.planning"
ROOT = Path(egoagent.planning.__file__).resolve().parent


def _imports(path: Path) -> set[str]:
    """The modules of the package that ``path`` imports (by their last name)."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:  # relative: from . import x, from .x import y
                mod = ".".join([PACKAGE, mod]) if mod else PACKAGE
            names = [mod] + [f"{mod}.{a.name}" for a in node.names]
        else:
            continue
        for n in names:
            if n.startswith(PACKAGE + "."):
                first = n[len(PACKAGE) + 1 :].split(".")[0]
                if (ROOT / f"{first}.py").exists() or (ROOT / first).is_dir():
                    out.add(first)
    out.discard(path.stem)
    return out


def graph() -> dict[str, set[str]]:
    return {p.stem: _imports(p) for p in sorted(ROOT.glob("*.py")) if p.stem != "__init__"}


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """Every import circle found by a depth-first search (each reported once, from its first module)."""
    found: list[list[str]] = []
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for n in sorted(g.get(m, ())):
            if state.get(n) == 1:
                found.append(stack[stack.index(n) :] + [n])
            elif n not in state:
                visit(n)
        stack.pop()
        state[m] = 2

    for m in sorted(g):
        if m not in state:
            visit(m)
    return found


def test_the_checker_finds_a_circle() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c", "a"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_the_planning_package_has_no_import_circle() -> None:
    g = graph()
    assert {"engines", "server", "client", "up_path", "dispatch"} <= set(g)  # the parse saw the package
    assert "client" in g["engines"] and "searches" in g["server"]
    assert cycles(g) == []


def test_the_planner_process_layers() -> None:
    """fd_codes, protocol and scratch (temporary directories) are the bottom; the client and the server sit on
    them and never on each other."""
    g = graph()
    assert g["fd_codes"] == set() and g["protocol"] == set() and g["scratch"] == set()
    assert g["client"] <= {"protocol", "scratch"}
    assert not g["server"] & {"client", "engines", "dispatch"}
    for worker_side in ("translate", "searches", "up_path", "pyperplan_run"):
        assert not g[worker_side] & {"client", "engines", "dispatch", "server"}, worker_side
