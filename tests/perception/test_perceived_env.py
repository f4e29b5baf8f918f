"""The simulator seen through gt-frames perception: observations name tracks (never simulator ids), actions on a
track go as its mask, and a track out of the frame gets bad_interact_mask (the refusal's kind alone), a failure that
counts."""

from __future__ import annotations

import pytest

from egoagent.perception.perceived_env import Believed, PerceivedEnv
from egoagent.sim.api import Action
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import APPLE, kitchen_task


def started() -> tuple[PerceivedEnv, HouseholdEnv]:
    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    return env, sim


def test_observations_carry_tracks_not_simulator_ids() -> None:
    env, sim = started()
    obs = env.reset(kitchen_task())
    assert sim.world is not None
    ids = {v.object_id for v in obs.objects}
    assert "Apple_1" in ids and "CounterTop_1" in ids
    assert not ids & set(sim.world.things)  # no simulator id reaches the agent
    apple = obs.visible("Apple_1")
    assert apple is not None and apple.parent_id == "CounterTop_1" and apple.distance <= 1.5
    assert all(v.distance <= 1.5 for v in obs.objects)
    assert obs.navigable == () or all(isinstance(c, tuple) for c in obs.navigable)


def test_an_action_on_a_track_acts_through_its_mask() -> None:
    env, sim = started()
    env.reset(kitchen_task())
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert info.success and obs.held_object == "Apple_1"
    assert sim.world is not None and sim.world.held == APPLE
    obs, _, info = env.step(Action("PutObject", "CounterTop_1"))
    assert info.success and obs.held_object is None and sim.world.held is None


def test_a_track_out_of_the_frame_is_a_bad_mask_that_counts() -> None:
    env, sim = started()
    env.reset(kitchen_task())
    for _ in range(2):  # turn away: the apple leaves the frame
        obs, _, _ = env.step(Action("RotateLeft"))
    assert obs.visible("Apple_1") is None
    failures = sim.failures
    obs, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert not info.success and info.error == "bad_interact_mask" and sim.failures == failures + 1
    assert "Bad interact mask" in info.sim_error and obs.error == "bad_interact_mask"
    obs, _, info = env.step(Action("PickupObject", "NoSuchTrack_9"))
    assert not info.success and sim.failures == failures + 2


def test_an_unknown_perception_mode_is_one_line_and_exit_2(capsys) -> None:  # noqa: ANN001
    from egoagent.cli import main

    assert main(["config", "--set", "agent.perception=learnt"]) == 2
    err = capsys.readouterr().err.strip()
    assert "agent.perception" in err and "oracle, gt-frames" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize(
    "command", [["run", "--task", "smoke/1"], ["eval", "--suite", "smoke", "--limit", "1"]]
)
def test_the_perception_option_refuses_an_unknown_mode(command: list[str], capsys, tmp_path) -> None:  # noqa: ANN001
    from egoagent.cli import main

    assert main([*command, "--perception", "pixels"]) == 2
    err = capsys.readouterr().err.strip()
    assert "unknown perception mode 'pixels'" in err and len(err.splitlines()) == 1


def test_the_fault_injectors_missed_detections_reach_gt_frames() -> None:
    from egoagent.sim.config import FaultConfig
    from egoagent.sim.faults import FaultyEnv

    sim = HouseholdEnv(render=True)
    config = FaultConfig(enabled=True, rate=1.0, modes=["detection_missed"])
    faulty = FaultyEnv(sim, config, 1.5, drop_views=False)
    env = PerceivedEnv(faulty)
    env.reset(kitchen_task())
    clean = PerceivedEnv(HouseholdEnv(render=True))
    clean.reset(kitchen_task())
    assert env.missed > 0  # at rate 1 a detection at distance d is missed with probability d / 1.5
    events = [e for e in faulty.events if e.mode == "detection_missed"]
    # Only the frames' detections are missed (and counted), never the simulator's views besides them.
    assert events and faulty.counts()["detection_missed"] == env.missed
    assert (
        len(env.tracker.tracks) == len(clean.tracker.tracks) - env.missed
    )  # each miss is a thing not tracked


def test_gt_frames_episodes_miss_detections_once_not_also_the_simulators_views() -> None:
    from egoagent.config import load_config
    from egoagent.domains.alfred.env import make_env
    from egoagent.sim.faults import FaultyEnv

    cfg = load_config(None, ["agent.perception=gt-frames", "sim.faults.enabled=true"])
    perceived = make_env(cfg).sim
    assert isinstance(perceived, PerceivedEnv) and isinstance(perceived.env, FaultyEnv)
    assert perceived.env.drop_views is False
    oracle = make_env(load_config(None, ["sim.faults.enabled=true"])).sim
    assert isinstance(oracle, FaultyEnv) and oracle.drop_views is True


class _Blind:
    """gt-frames perception that stops seeing one class when told to (what is put down lies out of view)."""

    mode = "gt-frames"

    def __init__(self) -> None:
        from egoagent.perception.gt_frames import GtFramesPerception

        self.inner, self.hide = GtFramesPerception(), ""

    def perceive(self, obs):  # noqa: ANN001, ANN201
        p = self.inner.perceive(obs)
        p.detections = [d for d in p.detections if d.cls != self.hide]
        return p


def test_what_the_agent_put_down_unseen_is_where_it_put_it() -> None:
    sim = HouseholdEnv(render=True)
    blind = _Blind()
    env = PerceivedEnv(sim, blind)
    env.reset(kitchen_task())
    env.step(Action("PickupObject", "Apple_1"))
    blind.hide = "Apple"
    obs, _, info = env.step(Action("PutObject", "CounterTop_1"))
    apple = obs.visible("Apple_1")
    assert info.success and apple is not None and apple.parent_id == "CounterTop_1"
    obs, _, _ = env.step(Action("RotateLeft"))
    assert obs.visible("Apple_1") is None  # reported once, where it was put; the mental state keeps it


def test_what_the_agent_heated_out_of_sight_is_told_hot_where_it_put_it() -> None:
    """An apple put into the microwave that no view shows again (a sliver of the microwave between cabinets): the
    agent closes it and turns it on, and that observation tells it the apple, in the microwave, is hot (else the
    mental state kept it cold, and "heat every apple" stayed false after every apple was heated)."""
    sim = HouseholdEnv(render=True)
    blind = _Blind()
    env = PerceivedEnv(sim, blind)
    env.reset(kitchen_task())
    _, _, info = env.step(Action("PickupObject", "Apple_1"))
    assert info.success
    for a in ["RotateRight"] + ["MoveAhead"] * 4 + ["RotateLeft", "LookUp", "LookUp"]:  # before the microwave
        _, _, info = env.step(Action(a))
        assert info.success, a
    blind.hide = "Apple"
    for a in ("OpenObject", "PutObject", "CloseObject"):
        _, _, info = env.step(Action(a, "Microwave_1"))
        assert info.success, a
    obs, _, info = env.step(Action("ToggleObjectOn", "Microwave_1"))
    apple = obs.visible("Apple_1")
    assert info.success and apple is not None and apple.parent_id == "Microwave_1" and apple.state.is_hot
    assert apple.bbox == (0, 0, 0, 0)  # not in the frame: nothing to act on it by
    assert sim.world is not None and sim.world.things[APPLE].is_hot  # and so it is
    obs, _, _ = env.step(Action("ToggleObjectOff", "Microwave_1"))
    assert obs.visible("Apple_1") is None  # told once; the mental state keeps it


def test_what_the_agent_did_to_a_put_thing_is_believed_of_neither_when_unsure_which_it_is() -> None:
    """Two like things at a container, one of them the one the agent washed and put there, and no telling which
    (the tracker's ``ambiguous`` pairs): neither is believed washed; what both are believed (cool) stays."""
    env, _ = started()
    env.reset(kitchen_task())
    env.believed["Egg_1"] = Believed(is_clean=True, is_cool=True)
    env.believed["Egg_2"] = Believed(is_cool=True)
    env.tracker.ambiguous = [("Egg_1", "Egg_2")]
    env._unsure_which_put()
    for t in ("Egg_1", "Egg_2"):
        assert not env.believed[t].is_clean and env.believed[t].is_cool
