"""Benchmark: simulator primitive steps per second over random valid actions across 10 floor plans (one core).

Run ``python -m egoagent.bench.sim``. Actions are drawn uniformly from the navigation actions and, with the same
total weight, interactions on a random visible object; an episode that hits ALFRED's limits is reset.
"""

from __future__ import annotations

import random
import time

from egoagent.bench.common import emit
from egoagent.sim.api import INTERACT_ACTIONS, NAV_ACTIONS, Action
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.tasks import sample_task

SCENES = (
    ("FloorPlan1", "pick_heat_then_place_in_recep"),
    ("FloorPlan5", "pick_clean_then_place_in_recep"),
    ("FloorPlan12", "pick_two_obj_and_place"),
    ("FloorPlan201", "look_at_obj_in_light"),
    ("FloorPlan210", "pick_and_place_with_movable_recep"),
    ("FloorPlan301", "pick_and_place_simple"),
    ("FloorPlan315", "look_at_obj_in_light"),
    ("FloorPlan401", "pick_clean_then_place_in_recep"),
    ("FloorPlan420", "pick_and_place_simple"),
    ("FloorPlan25", "pick_cool_then_place_in_recep"),
)
STEPS = 10_000


def main() -> None:
    rng = random.Random(0)
    tasks = [sample_task(s, t, 0) for s, t in SCENES]
    env = HouseholdEnv()
    per_scene = STEPS // len(tasks)
    elapsed = 0.0
    steps = failures = resets = 0
    for task in tasks:
        obs = env.reset(task)
        t0 = time.perf_counter()
        for _ in range(per_scene):
            if obs.done:
                obs = env.reset(task)
                resets += 1
            if rng.random() < 0.5 or not obs.objects:
                act = Action(rng.choice(NAV_ACTIONS))
            else:
                act = Action(rng.choice(INTERACT_ACTIONS), rng.choice(obs.objects).object_id)
            obs, _, info = env.step(act)
            steps += 1
            failures += not info.success
        elapsed += time.perf_counter() - t0
    rate = steps / elapsed
    print(f"{steps} steps over {len(tasks)} scenes in {elapsed:.2f} s: {rate:.0f} steps/s")
    print(f"failed actions {failures}, episode resets {resets}; floor 2000 steps/s")
    emit(
        "sim",
        {
            "steps_per_s": round(rate, 1),
            "steps": steps,
            "scenes": len(tasks),
            "failed_actions": failures,
            "floor_steps_per_s": 2000,
        },
    )


if __name__ == "__main__":
    main()
