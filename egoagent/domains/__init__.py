"""Domain packages: what one world gives the generic egocentric-planning loop, one package per world.

A domain package ``egoagent/domains/<name>/`` holds everything that names things of its world, behind the
protocols of ``egoagent/agent/domain.py``:

- its PDDL domain file (``pddl/<name>.pddl``) and the goal model of its tasks (ALFRED's task catalogue, BabyAI's
  mission parser), with goals as ordered stages;
- its mental state (built from observations only) and the problem building from it (objects, facts, locations);
- its exploration anchors and their ranking, its skills (plan step -> primitive actions) and effect checks;
- an environment adapter to the ``Environment`` protocol (``reset``/``step`` returning ``Feedback``), made by
  ``env.py``'s ``make_env(config)``, and
- a ``make_domain(config) -> Domain`` factory in the package's ``__init__``.

Adding a third environment touches neither the loop nor the other domains: write ``egoagent/domains/<name>/``
with the pieces above, then register the domain here (``DOMAINS.register(DomainSpec(name, "egoagent.domains.<name>:make_domain"))``)
and its environment in ``egoagent/envs.py`` with one ``register(EnvSpec(...))`` naming its factory, its domain and
its perception modes. ``egoagent run --env <name>`` and ``egoagent eval --env <name>`` then find it.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from egoagent.registry import Registry

if TYPE_CHECKING:
    from egoagent.agent.domain import Domain
    from egoagent.config import Config


@dataclass(frozen=True)
class DomainSpec:
    """A registered domain: its name and its package's ``make_domain`` ("module:function", imported when asked
    for, so one domain's dependencies never load for another)."""

    name: str
    entry_point: str
    description: str = ""


DOMAINS: Registry[DomainSpec] = Registry("domain")
DOMAINS.register(DomainSpec("alfred", "egoagent.domains.alfred:make_domain", "ALFRED's household world"))
DOMAINS.register(DomainSpec("babyai", "egoagent.domains.babyai:make_domain", "BabyAI's grid worlds"))


def make_domain(name: str, config: Config) -> Domain:
    """The domain object of ``name`` for this configuration; ``UserError`` listing the known ones."""
    return DOMAINS.make(name, config)
