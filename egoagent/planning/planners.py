"""Planners by name: the project's planners registered in ``PLANNERS`` (an ``egoagent.registry.Registry``), and
unified-planning's installed OneshotPlanner engines behind it (``up:NAME``, or an installed engine's bare name).

Looking up one of the project's names imports nothing (no unified-planning), so ``egoagent run`` refuses a bad
planner name before any work; only a name the registry does not hold asks UP's factory. A ``PlannerSpec``'s
``engine`` is the UP engine ``dispatch.plan`` solves with (the project's text engines of ``engines.py``, or
``egoagent-up`` with ``params={"engine": NAME}`` for UP's own path), ``strips`` whether it needs STRIPS input,
``params`` the engine's options (a search configuration that is not a planner of its own, blind-bfs), and
``entry_point`` the engine's class.
"""

from __future__ import annotations

import ast
import functools
import importlib.util
import re
from dataclasses import dataclass, field
from pathlib import Path

from egoagent.registry import Registry

FD_ENGINE = "egoagent-fast-downward"
PYPERPLAN_ENGINE = "egoagent-pyperplan"
UP_ENGINE = "egoagent-up"  # UP's own path; its ``engine`` option names the installed engine


@dataclass(frozen=True)
class PlannerSpec:
    """A planner name and what ``dispatch.plan`` runs for it (see the module docstring)."""

    name: str
    entry_point: str
    engine: str
    strips: bool = False
    params: dict[str, str] = field(default_factory=dict, hash=False)
    description: str = ""

    @property
    def path(self) -> str:
        """ "text" for the project's text engines, "up" for UP's own path."""
        return "up" if self.engine == UP_ENGINE else "text"


def _up_planners() -> list[str]:
    """UP's installed OneshotPlanner engines (the project's own left out): imports unified-planning."""
    import unified_planning as up

    factory = up.environment.get_environment().factory
    out = []
    for n in factory.engines:
        if "egoagent-" in n:
            continue
        try:
            if factory.engine(n).is_oneshot_planner():
                out.append(n)
        except Exception:  # noqa: BLE001 - an engine that fails to load is not installed
            continue
    return out


def _up_names() -> list[str]:
    names = _up_planners()
    return [n for n in names if n not in PLANNERS] + [f"up:{n}" for n in names]


@functools.cache
def _up_table() -> tuple[frozenset[str], frozenset[str]] | None:
    """The engine and meta-engine names UP's factory knows of, read from its source without importing it
    (importing UP's engines takes seconds: a bare name that cannot be one of them is refused without that);
    None when the table cannot be read (then UP itself is asked)."""
    try:
        spec = importlib.util.find_spec("unified_planning")  # a top-level name: found, not imported
        if spec is None or spec.origin is None:
            return None
        tree = ast.parse((Path(spec.origin).parent / "engines" / "factory.py").read_text())
        tables: dict[str, frozenset[str]] = {}
        for node in tree.body:
            if (
                isinstance(node, ast.Assign)
                and len(node.targets) == 1
                and isinstance(node.targets[0], ast.Name)
            ):
                if node.targets[0].id in ("DEFAULT_ENGINES", "DEFAULT_META_ENGINES"):
                    tables[node.targets[0].id] = frozenset(ast.literal_eval(node.value))
        return tables["DEFAULT_ENGINES"], tables["DEFAULT_META_ENGINES"]
    except (OSError, SyntaxError, ValueError, KeyError, ImportError):
        return None


def _may_be_up_engine(name: str) -> bool:
    """Whether UP's factory could know ``name`` (an engine, or ``meta[engine]``), without importing UP."""
    table = _up_table()
    if table is None:
        return True
    engines_, metas = table
    m = re.fullmatch(r"([\w-]+)\[(.+)\]", name)
    return name in engines_ or (m is not None and m.group(1) in metas and m.group(2) in engines_)


def _from_up(name: str) -> PlannerSpec | None:
    """``up:NAME`` or an installed UP engine's name, through UP's own path; None if UP has no such engine. A bare
    name UP cannot know is refused without importing UP."""
    explicit = name.startswith("up:")
    real = name[3:] if explicit else name
    if not real or not (explicit or _may_be_up_engine(real)) or real not in _up_planners():
        return None
    return PlannerSpec(
        name,
        "egoagent.planning.engines:UpText",
        UP_ENGINE,
        params={"engine": real},
        description="UP's own path",
    )


PLANNERS: Registry[PlannerSpec] = Registry(
    "planner",
    fallback=_from_up,
    more=_up_names,
    also="and up:NAME for any installed unified-planning planner; `egoagent planners` lists them",
)
PLANNERS.register(
    PlannerSpec(
        "fast-downward",
        "egoagent.planning.engines:FastDownwardText",
        FD_ENGINE,
        description="Fast Downward, lama-first",
    )
)
PLANNERS.register(
    PlannerSpec(
        "pyperplan",
        "egoagent.planning.engines:PyperplanText",
        PYPERPLAN_ENGINE,
        strips=True,
        description="pyperplan, greedy best-first search with h^FF",
    )
)
# The paper's "w/o symbolic planning" ablation: breadth-first search with no heuristic (Fast Downward's search
# binary with a blind A*, which on unit costs expands states in breadth-first order).
PLANNERS.register(
    PlannerSpec(
        "blind-bfs",
        "egoagent.planning.engines:FastDownwardText",
        FD_ENGINE,
        params={"search": "astar(blind())"},
        description="blind breadth-first search (the w/o symbolic planning ablation)",
    )
)


def check_planner(name: str) -> str:
    """``name`` if it names a planner, else a one-line ``UserError`` listing them (UP is imported only for a name
    the registry does not hold)."""
    PLANNERS.spec(name)
    return name
