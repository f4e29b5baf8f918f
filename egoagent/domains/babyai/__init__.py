"""BabyAI (Farama minigrid's ``BabyAI-*-v0`` levels) as a domain of the generic egocentric-planning loop.

Mission parser (``mission.py``), mental state from the egocentric view (``state.py``), progress on ordered
missions as the verifier judges it (``progress.py``), regions and problem building (``problem.py``, over
``pddl/babyai.pddl``), exploration anchors (``anchors.py``), path search (``navigate.py``), skills (``skills.py``),
the Gymnasium adapter (``env.py``) and the ``Domain`` object (``domain.py``).
"""

from __future__ import annotations

from typing import Any


def make_domain(config: Any = None) -> Any:
    from egoagent.domains.babyai.domain import BabyAIDomain

    return BabyAIDomain(config)
