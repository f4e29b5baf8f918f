"""BabyAI episodes end to end through the generic loop (``env.name=babyai``), with both planners: each level family
on fixed seeds; a locked door whose key is in a box; a door blocked by an object; ordered missions done in order.
Success is the environment's own (a positive reward at termination)."""

from __future__ import annotations

import pytest

from egoagent.agent.episode import episode_domain, make_planner, run_episode
from egoagent.agent.ier import EgocentricAgent
from egoagent.agent.trace import validation_errors
from egoagent.config import load_config
from egoagent.domains.babyai.env import make_task
from egoagent.domains.babyai.progress import replay
from egoagent.envs import make_env

PLANNERS = ["fast-downward", "pyperplan"]


def episode(level: str, seed: int, planner: str) -> dict:
    cfg = load_config(None, ["env.name=babyai", f"planner.name={planner}"])
    doc = run_episode(make_task(level, seed), cfg)
    assert validation_errors(doc) == []
    return doc


def solved(doc: dict) -> bool:
    r = doc["result"]
    return r["success"] and r["reward"] > 0 and r["goal_conditions"] == {"met": 1, "total": 1}


@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize(
    "level,seed", [("GoToObj", 0), ("GoToLocal", 2), ("PickupLoc", 1), ("PutNextLocal", 0)]
)
def test_single_room_levels(level, seed, planner):
    doc = episode(level, seed, planner)
    assert solved(doc), doc["result"]["reason"]
    assert doc["result"]["path_length"] <= 30


@pytest.mark.slow
@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize(
    "level,seed",
    [
        ("GoToObjMaze", 1),
        ("GoTo", 2),
        ("Pickup", 0),
        ("Open", 3),
        ("Unlock", 1),
        ("PutNextS6N3", 0),
        ("Synth", 4),
        ("SynthLoc", 3),
        ("GoToImpUnlock", 0),
    ],
)
def test_level_families(level, seed, planner):
    doc = episode(level, seed, planner)
    assert solved(doc), doc["result"]["reason"]


@pytest.mark.slow
@pytest.mark.parametrize("planner", PLANNERS)
def test_locked_door_with_its_key_in_a_box(planner):
    """KeyInBox: the only key of the door's colour is inside a box; the planner opens the box (an anchor), takes
    the key that comes out and unlocks the door (the BabyAI bot does not solve this level)."""
    doc = episode("KeyInBox", 0, planner)
    assert solved(doc)
    plans = [s for it in doc["iterations"] for s in it["plan"]]
    assert any(s.startswith("openBox") for s in plans)
    assert any(s.startswith("unlockDoor") for s in plans)


@pytest.mark.slow
@pytest.mark.parametrize("planner", PLANNERS)
def test_blocked_door(planner):
    """BlockedUnlockPickup: a ball stands in front of the locked door; it is moved aside (unblock, drop), the key
    fetched, the door unlocked and the box behind it picked up."""
    doc = episode("BlockedUnlockPickup", 0, planner)
    assert solved(doc)
    plans = [s.split()[0] for it in doc["iterations"] for s in it["plan"]]
    for a in ("unblock", "drop", "pickup", "unlockDoor"):
        assert a in plans
    assert plans.index("unblock") < plans.index("unlockDoor")


@pytest.mark.slow
@pytest.mark.parametrize("planner", PLANNERS)
@pytest.mark.parametrize("level,seed", [("GoToSeq", 0), ("SynthSeq", 4), ("BossLevel", 7)])
def test_ordered_missions_done_in_order(level, seed, planner):
    """'A, then B' / 'A after you B': the agent's own progress (mirroring the verifier) completes the first stage
    strictly before the second, every goal plan is for the stage then current, and the environment (whose
    verifier fails a wrong order) gives the reward."""
    cfg = load_config(None, ["env.name=babyai", f"planner.name={planner}"])
    domain = episode_domain(cfg)
    agent = EgocentricAgent(make_env("babyai", cfg), domain, make_planner(cfg, domain), cfg)
    out = agent.run(make_task(level, seed))
    assert out.last.goal_met == 1 and out.last.reward > 0
    assert out.goal is not None and len(out.goal.stages) == 2
    ms, mission = agent.ms, out.goal.stages[0].mission
    done_at = {}
    events = list(ms.events)
    for n in range(len(events) + 1):
        ms.events = events[:n]
        done_at.setdefault(replay(ms, mission)[0], n)
    ms.events = events
    assert done_at[0] == 0 and 0 < done_at[1] < done_at[2] == len(events)
    stages = [it["stage"] for it in out.iterations]
    assert stages == sorted(stages) and stages[-1] == 1
    assert out.stages_done == 2 and out.success  # the stage the environment's ending step achieved counts too
