"""Things made by name: one small registry mechanism for environments, domains, perception modes and planners.

A ``Registry`` maps a name to a spec (a frozen dataclass with at least ``name`` and ``entry_point``); the entry
point is a ``"module:function"`` string imported only when the thing is made, so registering costs nothing and one
world's dependencies never load for another. ``spec(name)`` returns the registration, ``make(name, ...)`` calls its
entry point, ``known()`` lists the names; an unknown name is a one-line ``UserError`` that lists the known ones.

The registries: ``egoagent.envs.ENVS`` (environments: each spec names its domain and the perception modes it
supports), ``egoagent.domains.DOMAINS``, ``egoagent.perception.modes.MODES`` and
``egoagent.planning.planners.PLANNERS`` (whose unknown names fall back to unified-planning's own engines).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator
from typing import Any, Generic, Protocol, TypeVar

from egoagent.errors import UserError


class Spec(Protocol):
    """What every registration has: its name and the ``"module:function"`` that makes the thing."""

    @property
    def name(self) -> str: ...

    @property
    def entry_point(self) -> str: ...


S = TypeVar("S", bound=Spec)


def load(entry_point: str) -> Callable[..., Any]:
    """The callable a ``"module:function"`` string names (the module imported now)."""
    module, _, attr = entry_point.partition(":")
    if not module or not attr:
        raise ValueError(f"entry point {entry_point!r} is not 'module:function'")
    obj: Any = importlib.import_module(module)
    for part in attr.split("."):
        obj = getattr(obj, part)
    return obj


class Registry(Generic[S]):
    """Specs of one kind of thing by name (``kind``: "environment", "perception mode", ...).

    ``fallback(name)``, when given, is asked for a spec of a name not registered (None: still unknown), and
    ``more()`` for the names it knows, which unknown-name errors list after the registered ones (the planners:
    unified-planning's installed engines); ``where`` says how a user names one ("--env or env.name"). An
    unknown-name error lists the registered names, then ``also`` when given (a line that stands for the fallback's
    names, which may be slow to list), else the fallback's names."""

    def __init__(
        self,
        kind: str,
        *,
        where: str = "",
        fallback: Callable[[str], S | None] | None = None,
        more: Callable[[], list[str]] | None = None,
        also: str = "",
    ) -> None:
        self.kind = kind
        self.where = where
        self._specs: dict[str, S] = {}
        self._fallback = fallback
        self._more = more
        self.also = also

    def register(self, spec: S) -> S:
        """Add (or replace) a registration; returns it."""
        self._specs[spec.name] = spec
        return spec

    def unregister(self, name: str) -> None:
        """Remove a registration (tests that add a world for a while)."""
        self._specs.pop(name, None)

    def known(self) -> list[str]:
        """The registered names, in the order they were registered."""
        return list(self._specs)

    def available(self) -> list[str]:
        """The registered names, then the ones the fallback knows (this may import what the fallback needs)."""
        extra = self._more() if self._more is not None else []
        return self.known() + [n for n in extra if n not in self._specs]

    def __contains__(self, name: object) -> bool:
        return name in self._specs

    def __iter__(self) -> Iterator[S]:
        return iter(self._specs[n] for n in self.known())

    def get(self, name: str) -> S | None:
        """The registration of ``name``, or the fallback's, or None."""
        s = self._specs.get(name)
        if s is None and self._fallback is not None:
            s = self._fallback(name)
        return s

    def spec(self, name: str) -> S:
        """The registration of ``name``; a one-line ``UserError`` listing the known names for an unknown one."""
        s = self.get(name)
        if s is None:
            where = f" ({self.where})" if self.where else ""
            names = ", ".join(self.known()) + f", {self.also}" if self.also else ", ".join(self.available())
            raise UserError(f"unknown {self.kind} {_short(name)}", f"known {self.kind}s: {names}{where}")
        return s

    def make(self, name: str, *args: Any, **kwargs: Any) -> Any:
        """The thing ``name`` stands for: its entry point called with these arguments."""
        return load(self.spec(name).entry_point)(*args, **kwargs)


def _short(name: object) -> str:
    r = repr(name)
    return r if len(r) <= 80 else r[:77] + "..."
