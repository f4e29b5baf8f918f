"""Gymnasium registration: importing this module registers ``egoagent/Household-v0``, the household simulator as a
``gymnasium.Env`` (``egoagent.sim.gym_env.HouseholdGymEnv``, imported only when the id is made)::

    import gymnasium
    import egoagent.gym  # noqa: F401

    env = gymnasium.make("egoagent/Household-v0", scene="FloorPlan1", task_type="pick_and_place_simple")

``gymnasium.make("egoagent.gym:egoagent/Household-v0", ...)`` imports this module by itself. ``import egoagent``
alone does not import Gymnasium (it stays cheap), but registers the id when Gymnasium is already imported.
"""

from __future__ import annotations

ENV_ID = "egoagent/Household-v0"
ENTRY_POINT = "egoagent.sim.gym_env:HouseholdGymEnv"


def register() -> None:
    """Register ``egoagent/Household-v0`` with Gymnasium (again: nothing happens)."""
    import gymnasium

    if ENV_ID not in gymnasium.registry:
        gymnasium.register(id=ENV_ID, entry_point=ENTRY_POINT)


register()

__all__ = ["ENTRY_POINT", "ENV_ID", "register"]
