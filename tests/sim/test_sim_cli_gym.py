"""The scenes/tasks commands and the Gymnasium wrapper."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import pytest

from egoagent.cli import main
from egoagent.sim.gym_env import HouseholdGymEnv
from egoagent.sim.tasks import sample_task


def test_scenes_commands(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["scenes", "list"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 120 and out[0].startswith("FloorPlan1 ")
    png = tmp_path / "map.png"
    assert main(["scenes", "show", "FloorPlan1", "--png", str(png)]) == 0
    assert "Fridge|-02.10|+00.00|+01.09" in capsys.readouterr().out and png.stat().st_size > 0
    assert main(["scenes", "show", "FloorPlan7000"]) == 2
    assert "FloorPlan201-230" in capsys.readouterr().err


def test_tasks_sample_command(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["tasks", "sample", "--type", "pick_and_place_simple", "--scene", "FloorPlan401", "--seed", "2"])
        == 0
    )
    doc = json.loads(capsys.readouterr().out)
    assert doc["floor_plan"] == "FloorPlan401" and doc["expert_path_length"] > 0
    assert (
        main(["tasks", "sample", "--type", "pick_cool_then_place_in_recep", "--scene", "FloorPlan401"]) == 2
    )
    assert "Kitchen" in capsys.readouterr().err


def test_gym_wrapper_runs_an_episode() -> None:
    env = HouseholdGymEnv(
        lambda rng: sample_task("FloorPlan1", "pick_and_place_simple", int(rng.integers(3)))
    )
    assert isinstance(env, gym.Env)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs) and "observation" in info
    for _ in range(30):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and -1.0 <= reward <= 1.0
        if terminated or truncated:
            break
    assert info["step_info"].goal_total == 1


def test_gymnasium_makes_the_household_by_id_and_its_checker_passes() -> None:
    import warnings

    from gymnasium.utils.env_checker import check_env

    import egoagent.gym

    env = gym.make(egoagent.gym.ENV_ID, scene="FloorPlan1", task_type="pick_and_place_simple")
    assert isinstance(env.unwrapped, HouseholdGymEnv)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, skip_render_check=True)
    assert not [str(w.message) for w in caught if "gymnasium" in w.filename], "check_env warned"
    obs, info = env.reset(seed=3)
    again, _ = env.reset(seed=3)
    assert info["task"].floor_plan == "FloorPlan1" and info["task"].task_type == "pick_and_place_simple"
    assert all((obs[k] == again[k]).all() for k in ("pose", "objects"))  # a seed gives the same episode
    # the "module:id" form imports the registering module itself; the default draws any type the scene has
    any_type = gym.make("egoagent.gym:egoagent/Household-v0", scene=["FloorPlan1", "FloorPlan301"])
    _, info = any_type.reset(seed=0)
    assert info["task"].floor_plan in ("FloorPlan1", "FloorPlan301")


def test_the_gymnasium_id_refuses_a_scene_it_does_not_have() -> None:
    import egoagent.gym  # noqa: F401
    from egoagent.errors import UserError

    with pytest.raises(UserError, match="unknown scene 'FloorPlan999'"):
        gym.make("egoagent/Household-v0", scene="FloorPlan999")
