"""The agent core is generic: nothing in egoagent/agent/ imports a simulator, a domain package or ALFRED's words,
and the modules of the seam (agent, domains, envs, goals) import no module that imports them back."""

from __future__ import annotations

import ast
from pathlib import Path

from egoagent.sim import vocab
from egoagent.sim.api import ACTIONS

ROOT = Path(__file__).resolve().parents[2]
AGENT = ROOT / "egoagent" / "agent"
# Packages the generic core may not import: simulators, domain packages, ALFRED's language vocabulary.
FORBIDDEN = (
    "egoagent.sim",
    "egoagent.domains.",
    "egoagent.language",
    "egoagent.evaluation",
    "egoagent.bench",
)
ALFRED_WORDS = set(ACTIONS) | set(vocab.OBJECT_CLASSES) | set(vocab.RECEPTACLE_CLASSES) | {"floor_plan"}


def _imports(tree: ast.AST, *, top_level_only: bool = False) -> set[str]:
    out: set[str] = set()
    nodes = ast.iter_child_nodes(tree) if top_level_only else ast.walk(tree)
    for node in nodes:
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
            out.update(f"{node.module}.{a.name}" for a in node.names)
    return out


def _code_strings(tree: ast.AST) -> set[str]:
    """String constants and names of the code, docstrings left out (they may give examples)."""
    docs = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            body = getattr(node, "body", [])
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docs.add(id(body[0].value))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            out.add(node.value)
        elif isinstance(node, ast.Name):
            out.add(node.id)
        elif isinstance(node, ast.Attribute):
            out.add(node.attr)
    return out


def test_the_agent_core_imports_no_simulator_domain_or_vocabulary() -> None:
    files = sorted(AGENT.glob("*.py"))
    assert {f.name for f in files} >= {"ier.py", "domain.py", "episode.py"}
    for f in files:
        tree = ast.parse(f.read_text())
        registry = {
            "egoagent.domains.make_domain",
            "egoagent.domains.DOMAINS",
            "egoagent.domains.DomainSpec",
        }  # by name, loads no domain
        bad = sorted(
            m
            for m in _imports(tree)
            if (m.startswith(FORBIDDEN) and m not in registry) or m == "egoagent.goals"
        )
        assert not bad, f"{f.name} imports {bad}"
        words = sorted(_code_strings(tree) & ALFRED_WORDS)
        assert not words, f"{f.name} names ALFRED's {words}"


def _module_of(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def test_no_import_circle_through_the_seam() -> None:
    """Module-level imports only (what runs when a module loads), TYPE_CHECKING blocks aside."""
    mods: dict[str, Path] = {_module_of(p): p for p in (ROOT / "egoagent").rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in mods.items():
        tree = ast.parse(path.read_text())
        deps: set[str] = set()
        for node in tree.body:
            if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
                continue
            deps |= {m for m in _imports(ast.Module([node], []), top_level_only=True) if m in mods}
        graph[name] = deps - {name}
    seam = [
        m
        for m in graph
        if m.startswith(("egoagent.agent", "egoagent.domains", "egoagent.envs", "egoagent.goals"))
    ]

    def reaches(start: str, target: str) -> bool:
        seen, todo = set(), list(graph[start])
        while todo:
            m = todo.pop()
            if m == target:
                return True
            if m not in seen:
                seen.add(m)
                todo.extend(graph.get(m, ()))
        return False

    circles = sorted(m for m in seam if reaches(m, m))
    assert not circles, f"import circles through {circles}"
