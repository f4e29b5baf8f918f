"""The ALFRED domain package: egoagent's household world (``pddl/alfred.pddl``) for the generic IER loop.

ALFRED's task catalogue is ``egoagent.catalogue``, below the simulator and language that use it too;
``mental_state`` and ``spatial_graph`` are the agent's memory of objects and poses; ``problem`` turns it into planning problems; ``anchors`` ranks what to explore; ``skills`` and ``effects``
carry plan steps out and check them; ``env`` adapts the household simulator to the neutral ``Environment``;
``domain`` puts them together as the ``Domain`` the loop takes. Importing this package loads none of them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from egoagent.config import Config
    from egoagent.domains.alfred.domain import AlfredDomain


def make_domain(config: Config) -> AlfredDomain:
    """The registry's factory (``egoagent.domains``, name "alfred")."""
    from egoagent.domains.alfred.domain import AlfredDomain

    return AlfredDomain(config)
