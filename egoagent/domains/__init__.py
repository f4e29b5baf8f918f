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
with the pieces above, then register its environment in ``egoagent/envs.py`` with one ``register(EnvSpec(...))``
naming its factory and its domain. ``egoagent run --env <name>`` and ``egoagent eval --env <name>`` then find it.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from egoagent.errors import UserError

if TYPE_CHECKING:
    from egoagent.agent.domain import Domain
    from egoagent.config import Config

# Domain name -> its package (imported only when asked for, so one domain's dependencies never load for another).
DOMAINS: dict[str, str] = {"alfred": "egoagent.domains.alfred", "babyai": "egoagent.domains.babyai"}


def make_domain(name: str, config: Config) -> Domain:
    """The domain object of ``name`` for this configuration; ``UserError`` listing the known ones."""
    if name not in DOMAINS:
        raise UserError(f"unknown domain {name!r}", f"known domains: {', '.join(sorted(DOMAINS))}")
    module = importlib.import_module(DOMAINS[name])
    return module.make_domain(config)
