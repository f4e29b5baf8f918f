"""A task's placement (TaskSpec.world) is checked before a world is built on it: a damaged one is one line naming
the problem (exit 2 at the CLI), never a KeyError in World or an endless walk up a parent cycle."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from egoagent.cli import main
from egoagent.errors import UserError
from egoagent.sim import placement, world
from egoagent.sim.api import TaskSpec
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.tasks import sample_task

TASK = json.loads(sample_task("FloorPlan1", "pick_heat_then_place_in_recep", 0).model_dump_json())


def _objects(w: dict[str, Any]) -> list[dict[str, Any]]:
    return w["objects"]


def _cycle(w: dict[str, Any]) -> None:
    a, b = _objects(w)[:2]
    a["parent"], b["parent"] = b["id"], a["id"]


def _held_inside(w: dict[str, Any]) -> None:
    w["held"] = _objects(w)[0]["id"]


DAMAGE: dict[str, tuple[Callable[[dict[str, Any]], Any], str]] = {
    "unknown parent": (lambda w: _objects(w)[0].update(parent="Nowhere|+0|+0|+0"), "parent 'Nowhere"),
    "parent cycle": (_cycle, "cycle"),
    "own parent": (lambda w: _objects(w)[0].update(parent=_objects(w)[0]["id"]), "cycle"),
    "unknown class": (lambda w: _objects(w)[0].update({"class": "Unicorn"}), "unknown class 'Unicorn'"),
    "class of a wrong type": (lambda w: _objects(w)[0].update({"class": 7}), "class is 7"),
    "objects not a list": (lambda w: w.update(objects={"a": 1}), '"objects" is a dict'),
    "object not an object": (lambda w: _objects(w).append("Apple"), "is a str, not an object"),
    "missing id": (lambda w: _objects(w)[0].pop("id"), "id is None"),
    "id twice": (lambda w: _objects(w).append(dict(_objects(w)[0])), "given twice"),
    "state of a wrong type": (lambda w: _objects(w)[0].update(state={"is_hot": "yes"}), "not true or false"),
    "unknown state": (lambda w: _objects(w)[0].update(state={"is_wet": True}), "unknown state 'is_wet'"),
    "unknown fixture host": (
        lambda w: w["fixtures"][0].update(host="Sink|x"),
        "not a receptacle of FloorPlan1",
    ),
    "unknown fixture class": (lambda w: w["fixtures"][0].update({"class": "Apple"}), "fixture 0's class"),
    "open names nothing": (lambda w: w.update(open=["Fridge|nope"]), '"open" names'),
    "held names nothing": (lambda w: w.update(held="Apple|nope"), '"held" names'),
    "held and placed": (_held_inside, "also has a parent"),
    "no parent, not held": (lambda w: _objects(w)[0].update(parent=None), "no parent and is not held"),
    "unknown key": (lambda w: w.update(weather="rain"), "unknown key 'weather'"),
}


def _damaged(name: str) -> dict[str, Any]:
    doc = copy.deepcopy(TASK)
    DAMAGE[name][0](doc["world"])
    return doc


@pytest.mark.parametrize("name", sorted(DAMAGE))
def test_a_damaged_placement_is_one_line_naming_it(name: str) -> None:
    task = TaskSpec.model_validate(_damaged(name))
    with pytest.raises(UserError) as e:
        HouseholdEnv().reset(task)  # where the simulator builds its world
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith("the task's world (placement): ") and DAMAGE[name][1] in msg, (
        msg
    )
    assert "egoagent tasks sample" in msg


def test_the_generators_placements_pass() -> None:
    for kind, seed in (
        ("pick_heat_then_place_in_recep", 0),
        ("pick_two_obj_and_place", 3),
        ("look_at_obj_in_light", 1),
    ):
        t = sample_task("FloorPlan301" if kind == "look_at_obj_in_light" else "FloorPlan1", kind, seed)
        HouseholdEnv().reset(t)
    # A held object with something inside it (a carried bowl holding an apple) is a placement, not a cycle.
    doc = copy.deepcopy(TASK)
    bowl = next(o for o in _objects(doc["world"]) if o["class"] == "Bowl")
    apple = next(o for o in _objects(doc["world"]) if o["class"] == "Apple")
    bowl["parent"], doc["world"]["held"], apple["parent"] = None, bowl["id"], bowl["id"]
    HouseholdEnv().reset(TaskSpec.model_validate(doc))


def test_the_checker_knows_the_worlds_state_keys() -> None:
    assert placement.STATE_KEYS == world.STATE_KEYS


@pytest.mark.parametrize("name", ("parent cycle", "unknown parent", "objects not a list"))
def test_egoagent_run_refuses_a_damaged_task_file_with_exit_2(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "task.json"
    f.write_text(json.dumps(_damaged(name)))
    assert main(["run", "--task", str(f), "--max-steps", "1", "--trace", str(tmp_path / "t.json")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        len(err) == 1
        and err[0].startswith(f"error: task file {f}: the task's world")
        and DAMAGE[name][1] in err[0]
    )
    assert not (tmp_path / "t.json").exists()
