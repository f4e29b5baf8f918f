"""Data-wide checks: 1,000 sampled tasks across every type and scene are solved by the expert, replayed."""

from __future__ import annotations

import itertools
import random

import pytest

from egoagent.catalogue import TASK_TYPES
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.expert import solve
from egoagent.sim.scenes import list_scenes
from egoagent.sim.tasks import sample_task, supported_task_types

N_TASKS = 1000


@pytest.mark.slow
def test_thousand_sampled_tasks_are_solvable() -> None:
    pairs = [(s, t) for s in list_scenes() for t in supported_task_types(s)]
    assert {t for _, t in pairs} == set(TASK_TYPES)
    random.Random(0).shuffle(pairs)
    env = HouseholdEnv()
    for i, (scene, task_type) in enumerate(itertools.islice(itertools.cycle(pairs), N_TASKS)):
        task = sample_task(scene, task_type, i)
        plan = solve(task)
        assert plan is not None and len(plan) == task.expert_path_length, (scene, task_type, i)
        env.reset(task)
        for a in plan:
            env.step(a)
        met, total = env.goal_progress()
        assert met == total, (scene, task_type, i)
