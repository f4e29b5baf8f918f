"""Small deterministic stand-ins for the simulator's task generator and the agent, for the evaluation tests."""

from __future__ import annotations

import os
import time
from pathlib import Path

from egoagent.evaluation.episodes import EpisodeSpec
from egoagent.sim.api import TaskSpec
from egoagent.task_params import TaskParams


def fake_task(spec: EpisodeSpec) -> TaskSpec:
    return TaskSpec(
        task_id=spec.task_id,
        task_type=spec.task_type,
        floor_plan=spec.floor_plan,
        seed=spec.seed,
        params=spec.params,
        goal=spec.goal_pddl(),
        start_pose=(0.0, 0.0, 0, 0),
        expert_path_length=10,
        description=spec.description,
    )


def fake_episode(task: TaskSpec, config: object, *, goal_text: str | None = None) -> dict:
    """Succeeds on even seeds with path length 5 * seed; raises on seeds divisible by 7; logs each run if asked."""
    log = os.environ.get("EVAL_FAKE_LOG")
    if log:
        with open(log, "a") as f:
            f.write(task.task_id + "\n")
    delay = float(os.environ.get("EVAL_FAKE_DELAY", "0"))
    if delay:
        time.sleep(delay)
    if task.seed % 7 == 0:
        raise RuntimeError(f"boom in episode {task.task_id}")
    ok = task.seed % 2 == 0
    return {
        "schema_version": "test",
        "task": task.model_dump(mode="json"),
        "config": {},
        "seed": task.seed,
        "iterations": [],
        "steps": [],
        "result": {
            "success": ok,
            "goal_conditions": {"met": 2 if ok else 1, "total": 2},
            "path_length": 5 * task.seed,
            "expert_path_length": task.expert_path_length,
            "failures": 0,
            "failure_mode": None if ok else "object_not_found",
            "times": {"simulator": 0.0, "planning": 0.0, "agent": 0.0, "total": 0.0},
        },
    }


def episodes(n: int) -> list[EpisodeSpec]:
    types = ("pick_and_place_simple", "pick_heat_then_place_in_recep")
    return [
        EpisodeSpec(
            episode_id=f"fake/{i}",
            task_id=f"fake-{i}",
            task_type=types[i % 2],
            floor_plan="FloorPlan1",
            seed=i + 1,
            params=TaskParams(object_target="Apple", parent_target="CounterTop"),
            description="put an apple on the counter",
        )
        for i in range(n)
    ]


HERE = Path(__file__).resolve().parent
