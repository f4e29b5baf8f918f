"""Fixtures for the simulator tests: a hand-placed kitchen episode on FloorPlan1 and helpers to walk it."""

from __future__ import annotations

import pytest

from egoagent.sim.api import Action, TaskSpec
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.expert import nav_path
from egoagent.task_params import TaskParams

COUNTER = "CounterTop|+00.69|+00.95|-02.48"
CABINET = "Cabinet|+00.68|+00.50|-02.20"
FRIDGE = "Fridge|-02.10|+00.00|+01.09"
MICROWAVE = "Microwave|-00.24|+01.69|-02.53"
SINK = "Sink|-01.90|+00.97|-01.50|SinkBasin"
APPLE = "Apple|+00.70|+01.00|-02.40"
MUG = "Mug|+00.68|+00.55|-02.20"
KNIFE = "Knife|+00.60|+01.00|-02.45"
PLATE = "Plate|+00.75|+01.00|-02.50"


def kitchen_task(goal: str = "", start: tuple[float, float, int, int] = (0.75, -1.75, 180, 30)) -> TaskSpec:
    world = {
        "objects": [
            {"id": APPLE, "class": "Apple", "parent": COUNTER},
            {"id": MUG, "class": "Mug", "parent": CABINET, "state": {"is_dirty": True}},
            {"id": KNIFE, "class": "Knife", "parent": COUNTER},
            {"id": PLATE, "class": "Plate", "parent": COUNTER},
        ],
    }
    return TaskSpec(
        task_id="t",
        task_type="custom",
        floor_plan="FloorPlan1",
        seed=0,
        params=TaskParams(),
        goal=goal,
        start_pose=start,
        world=world,
    )


def walk_to(env: HouseholdEnv, rid: str) -> None:
    """Walk to the data's interaction pose of receptacle ``rid``."""
    assert env.world is not None
    target = env.world.geo.by_id[rid].pose
    for a in nav_path(env.world.geo, env.world.pose, target):
        _, _, info = env.step(Action(a))
        assert info.success, info.error


@pytest.fixture
def env() -> HouseholdEnv:
    e = HouseholdEnv()
    e.reset(kitchen_task())
    return e


def snapshot(env: HouseholdEnv) -> tuple:
    """Everything a step may change: pose, held object, and each thing's place and state."""
    w = env.world
    assert w is not None
    return (
        w.pose,
        w.held,
        tuple((t.id, t.parent, tuple(sorted(t.state().items()))) for t in w.things.values()),
    )
