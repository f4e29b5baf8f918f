"""The ALFRED domain behind the loop's protocol: registry, exploration defaults and overrides, anchors, the
environment adapter's feedback and diagnosis, a missed move taught to the mental state, faults in the trace."""

from __future__ import annotations

import random

import pytest

from egoagent.agent.domain import Anchor, Environment, OrderedGoal
from egoagent.agent.episode import run_episode
from egoagent.agent.trace import validation_errors
from egoagent.config import load_config
from egoagent.domains import make_domain
from egoagent.domains.alfred.domain import EXPLORATION, AlfredDomain
from egoagent.domains.alfred.env import AlfredEnv, make_env
from egoagent.envs import known, spec
from egoagent.errors import UserError
from egoagent.goals import Goal
from egoagent.sim.api import Action
from egoagent.sim.env import HouseholdEnv
from tests.sim.conftest import kitchen_task

MUG_IN_SINK = (
    "(exists (?o - obj ?r - receptacle) (and (objectType ?o MugType) (receptacleType ?r SinkBasinType) "
    "(inReceptacle ?o ?r)))"
)


def test_the_registries_make_alfred_and_name_the_known_ones() -> None:
    cfg = load_config(None, [])
    assert cfg.env.name == "alfred" and spec("alfred").domain == "alfred"
    assert isinstance(make_domain("alfred", cfg), AlfredDomain)
    assert isinstance(make_env(cfg), Environment)
    with pytest.raises(UserError, match="known environments: alfred, babyai"):
        spec("atari")
    with pytest.raises(UserError, match="known domains"):
        make_domain("atari", cfg)
    with pytest.raises(UserError, match="env.name"):
        load_config(None, ["env.name=atari"])
    assert known() == ["alfred", "babyai"]


def test_exploration_defaults_are_the_domains_unless_configured() -> None:
    d = AlfredDomain(load_config(None, []))
    assert d.exploration == EXPLORATION
    assert d.exploration.anchor_types == ("location", "receptacle")
    d2 = AlfredDomain(load_config(None, ["agent.anchor_types=[location]", "agent.irreversible_actions=[]"]))
    assert d2.exploration.anchor_types == ("location",) and d2.exploration.irreversible_actions == ()
    assert d2.exploration.exploration_actions == EXPLORATION.exploration_actions


def test_anchors_and_feedback_on_the_real_simulator() -> None:
    cfg = load_config(None, [])
    d = AlfredDomain(cfg)
    env = AlfredEnv(HouseholdEnv(cfg.sim))
    task = kitchen_task(MUG_IN_SINK)
    obs, fb = env.reset(task)
    assert fb.step == 0 and fb.success and not fb.done and (fb.goal_met, fb.goal_total) == (0, 1)
    ms = d.new_mental_state()
    ms.update(obs)
    for probe in d.initial_actions(ms, random.Random(0)):
        obs, fb = env.step(probe.action)
        ms.update(obs)
    assert fb.step == ms.step > 0
    goal = d.goal(task, obs, None)
    assert isinstance(goal, OrderedGoal) and len(goal.stages) == 1 and goal.text == MUG_IN_SINK
    anchors = d.anchors(ms, goal.stages[0], frozenset())
    assert anchors and all(isinstance(a, Anchor) for a in anchors)
    assert len({a.kind for a in anchors}) == 1 and len(anchors) <= cfg.agent.max_anchors
    # An anchor set aside is not offered again.
    again = d.anchors(ms, goal.stages[0], frozenset(a.key for a in anchors))
    assert not {a.key for a in again} & {a.key for a in anchors}
    # The mug is in a closed cabinet: "not found" is diagnosed as hidden in a closed receptacle.
    assert env.diagnose("object_not_found", goal) == "object_in_closed_receptacle"
    assert env.diagnose("collision", goal) == "collision"
    assert env.diagnose("object_not_found", OrderedGoal((Goal.from_pddl(_apple_held()),), "")) == (
        "object_not_found"
    )
    assert env.record() == {}


def _apple_held() -> str:
    return "(exists (?o - obj) (and (objectType ?o AppleType) (holds ?o)))"


def test_a_blocked_move_is_marked_in_the_spatial_graph() -> None:
    cfg = load_config(None, [])
    d = AlfredDomain(cfg)
    env = AlfredEnv(HouseholdEnv(cfg.sim))
    obs, _ = env.reset(kitchen_task(_apple_held()))
    ms = d.new_mental_state()
    ms.update(obs)
    for _ in range(12):  # walk ahead into whatever stops the agent
        obs, fb = env.step(Action("MoveAhead"))
        before = ms.pose
        ms.update(obs)
        if not fb.success:
            break
    assert not fb.success and ms.pose == before and ms.graph.blocked


@pytest.mark.slow
def test_faults_on_are_recorded_in_a_valid_trace() -> None:
    cfg = load_config(None, ["sim.faults.enabled=true", "sim.faults.rate=0.2"])
    doc = run_episode(kitchen_task(_apple_held()), cfg)
    assert doc["faults"]["rate"] == 0.2 and sum(doc["faults"]["counts"].values()) > 0
    assert doc["result"]["faults"] == doc["faults"]["counts"]
    assert validation_errors(doc) == []


@pytest.mark.parametrize(
    ("action", "mode"),
    [
        (Action("PickupObject", object_id="NoSuchThing|0|0|0"), "interaction_failed"),
        (Action("MoveAhead"), "collision"),
    ],
)
def test_the_failure_limit_is_named_by_what_failed(action: Action, mode: str) -> None:
    """ALFRED's 10-failure limit is reported as what the failed actions were (interactions refused, moves
    blocked), so a failure table shows them under their own modes; the step limit stays the step limit."""
    cfg = load_config(None, ["sim.max_failures=3"])
    env = AlfredEnv(HouseholdEnv(cfg.sim))
    env.reset(kitchen_task(MUG_IN_SINK))
    goal = OrderedGoal((Goal.from_pddl(MUG_IN_SINK),), MUG_IN_SINK)
    fb = None
    for _ in range(200):  # a move succeeds until the agent faces a wall; a pick-up of nothing fails at once
        _, fb = env.step(action)
        if fb.done:
            break
    assert fb is not None and fb.done and fb.failures == 3
    assert env.diagnose("step_or_failure_limit", goal) == mode
    env.reset(kitchen_task(MUG_IN_SINK))  # no failure: the limit is not the failure limit
    assert env.diagnose("step_or_failure_limit", goal) == "step_or_failure_limit"


def test_a_start_whose_views_show_no_way_out_tries_a_step_in_each_heading() -> None:
    """Seen through frames, a start whose neighbouring cells every view took for an obstacle (a bed's box drawn over
    the edge of the next cell, seen from above) knows no move: no anchor is reachable, and "no pen on the night
    table" was believed after the look-around (universal/132, premature success in 17 steps). The start look-around
    then tries a step ahead, turning after each refused one, until the graph knows a way to a cell not stood on."""
    from egoagent.domains.alfred.domain import _step_out
    from egoagent.domains.alfred.mental_state import MentalState
    from egoagent.sim.api import Observation, Pose

    ms = MentalState()
    here = Pose(1.75, -0.25, 270, 60)
    far = ((0.75, -0.25), (0.75, 0.0))  # free floor seen across the room, no known way to it
    ms.update(Observation(pose=here, held_object=None, objects=(), navigable=far))
    probes = _step_out(ms)
    assert next(probes).action == Action("MoveAhead")
    ms.update(Observation(pose=here, held_object=None, objects=(), last_action="MoveAhead", success=False))
    assert next(probes).action == Action("RotateRight")  # refused: the next heading
    turned = Pose(1.75, -0.25, 0, 60)
    ms.update(Observation(pose=turned, held_object=None, objects=(), last_action="RotateRight"))
    assert next(probes).action == Action("MoveAhead")
    stepped = Pose(1.75, 0.0, 0, 60)  # it stepped out, and sees the way on
    ms.update(
        Observation(
            pose=stepped,
            held_object=None,
            objects=(),
            last_action="MoveAhead",
            navigable=((1.5, 0.0), (1.25, 0.0)),
        )
    )
    assert list(probes) == []
    # a start that knows a way to a cell not yet stood on tries nothing
    ms2 = MentalState()
    ms2.update(Observation(pose=here, held_object=None, objects=(), navigable=((1.5, -0.25),)))
    assert list(_step_out(ms2)) == []
