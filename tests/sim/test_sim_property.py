"""Property: random action sequences never corrupt the world, and a failed action changes nothing."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from egoagent.sim.api import ACTIONS, NAV_ACTIONS, Action
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.tasks import sample_task
from tests.sim.conftest import snapshot

TASK = sample_task("FloorPlan1", "pick_heat_then_place_in_recep", 0)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(ACTIONS), st.integers(0, 10_000)), min_size=1, max_size=120))
def test_random_actions_keep_the_world_consistent(seq: list[tuple[str, int]]) -> None:
    env = HouseholdEnv()
    obs = env.reset(TASK)
    all_ids = sorted(env.world.things)
    for name, k in seq:
        if name in NAV_ACTIONS:
            act = Action(name)
        elif obs.objects and k % 4:
            act = Action(name, obs.objects[k % len(obs.objects)].object_id)
        else:
            act = Action(name, all_ids[k % len(all_ids)])
        before = snapshot(env)
        obs, _, info = env.step(act)
        env.world.check()
        if not info.success:
            assert snapshot(env) == before
        if obs.held_object is not None:
            held = env.world.things[obs.held_object]
            assert held.parent is None and all(
                obs.held_object not in kids for kids in env.world.children.values()
            )
