"""Channel tests: in the frame modes the agent learns only what its camera shows, its odometry and the kind of each
refusal. Everything the agent's side receives in an episode is recorded (the observations the mental state reads,
the feedback's error, every refusal, the task brief the domain gets, the perception's detections) and checked by
``leaks``, which fails on

- a simulator id (``CounterTop|+00.69|+00.95|-02.48``) anywhere;
- a class name that is not among the agent's own detections (or the goal it was given);
- a ground-truth frame the mode has none of (depth or instances in ``learned``, the simulator's id table or stable
  instance labels in ``gt-frames``), or a class for an instance the frame does not show;
- a refusal that is not one of the kinds of ``egoagent.sim.refusals``;
- an attribute of the simulator read through the perception wrapper (only ``reset`` and ``step`` may be).

``test_the_checker_catches_a_planted_leak`` plants one leak of each kind in a clean record and shows that the
checker fails on it.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest

from egoagent.agent.domain import TaskBrief
from egoagent.perception.perceived_env import PerceivedEnv
from egoagent.perception.views import GtFrame, RgbFrame, RgbWithGt, relabel
from egoagent.sim import vocab
from egoagent.sim.api import Action, Observation
from egoagent.sim.env import HouseholdEnv
from egoagent.sim.refusals import Refusal
from egoagent.sim.render import Frames
from tests.sim.conftest import kitchen_task

SIM_ID = re.compile(r"[A-Za-z]+\|[+-]\d+\.\d+\|[+-]\d+\.\d+\|[+-]\d+\.\d+")
CLASSES = frozenset(vocab.OBJECT_CLASSES) | vocab.RECEPTACLE_CLASSES | vocab.PIECES | vocab.LAMPS | {"Faucet"}
KINDS = frozenset(k.value for k in Refusal)
ALLOWED_READS = frozenset({"reset", "step"})  # of the simulator, by the perception wrapper


class Spy:
    """The simulator under the perception wrapper, recording every attribute the wrapper reads of it."""

    def __init__(self, env: Any) -> None:
        self.env = env  # evaluation's ``unwrapped`` walks past the spy; the wrapper's reads go through it
        self.reads: list[str] = []

    def __getattr__(self, name: str) -> Any:
        self.reads.append(name)
        return getattr(self.env, name)


@dataclass
class Record:
    """What the agent's side received in one episode."""

    mode: str
    observations: list[Observation] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)  # feedback's and steps' errors: what the agent was told
    detected: set[str] = field(default_factory=set)  # the classes of the agent's own detections
    briefs: list[Any] = field(default_factory=list)  # what the domain's goal() was given as the task
    reads: list[str] = field(default_factory=list)  # the simulator's attributes the wrapper read


def _words(obs: Observation) -> list[str]:
    out = [obs.held_object or "", obs.error, obs.last_action or ""]
    for v in obs.objects:
        out += [v.object_id, v.object_type, v.parent_id or ""]
    for s in obs.sighted:
        out += [s[0], s[1]]
    return out


def _classes_in(text: str) -> set[str]:
    return {w for w in re.findall(r"[A-Za-z]+", text) if w in CLASSES}


def _frame_leaks(mode: str, fr: Any) -> list[str]:
    out = []
    if isinstance(fr, Frames) or hasattr(fr, "names"):
        out.append("the renderer's frames (the simulator's id table) reach the agent")
    if mode == "learned":
        if not isinstance(fr, RgbFrame) or getattr(fr, "depth", None) is not None:
            out.append(f"learned mode got {type(fr).__name__}, more than RGB")
        return out
    if not isinstance(fr, GtFrame):
        return [*out, f"gt-frames mode got {type(fr).__name__}"]
    present = {int(i) for i in np.unique(fr.instance)}
    if not set(fr.classes) <= present:
        out.append("a class for an instance the frame does not show")
    again, _ = relabel(fr.instance, fr.classes)
    if not np.array_equal(again, fr.instance):
        out.append("instance labels are not the frame's own (first-pixel order)")
    return out


def leaks(rec: Record) -> list[str]:
    """Every leak in the record (see the module docstring); empty for a clean one."""
    out: list[str] = []
    allowed = set(rec.detected)
    for b in rec.briefs:
        if not isinstance(b, TaskBrief):
            out.append(f"the domain was given a {type(b).__name__}, not a TaskBrief")
            continue
        allowed |= _classes_in(b.goal) | _classes_in(b.description)
    texts = [w for o in rec.observations for w in _words(o)] + rec.errors
    texts += [repr(b) for b in rec.briefs]
    for t in texts:
        if SIM_ID.search(t):
            out.append(f"simulator id in {t!r}")
        extra = _classes_in(t) - allowed
        if extra:
            out.append(f"class {sorted(extra)} outside the agent's detections in {t!r}")
    for e in rec.errors:
        if e and e not in KINDS:
            out.append(f"refusal {e!r} is not a kind")
    for o in rec.observations:
        out += _frame_leaks(rec.mode, o.frames)
    bad = sorted(set(rec.reads) - ALLOWED_READS)
    if bad:
        out.append(f"simulator attributes read through the wrapper: {bad}")
    return out


def _perception(mode: str) -> Any:
    from egoagent.perception.modes import make_perception

    return make_perception(mode)


class Recording:
    """The ALFRED environment the loop is given, recording what it returns; the perception's detections too."""

    def __init__(self, env: Any, perceived: PerceivedEnv, rec: Record) -> None:
        self.env, self.perceived, self.rec = env, perceived, rec

    def _keep(self, obs: Observation, error: str) -> None:
        self.rec.observations.append(obs)
        self.rec.errors.append(error)
        self.rec.detected |= {d.cls for d in self.perceived.detections()}
        fr = obs.frames
        if isinstance(fr, GtFrame):  # a ground-truth segmenter's classes are the mode's detections
            self.rec.detected |= set(fr.classes.values())

    def reset(self, task: Any) -> Any:
        obs, fb = self.env.reset(task)
        self._keep(obs, fb.error)
        return obs, fb

    def step(self, action: Any) -> Any:
        obs, fb = self.env.step(action)
        self._keep(obs, fb.error)
        return obs, fb


def _episode(mode: str, max_steps: int = 60) -> Record:
    """One episode of the agent (Fast Downward, ground-truth goal) on a FloorPlan1 kitchen task, recorded; then
    refusals sent on purpose: a pick-up of a receptacle and of a track that is not in the frame."""
    from egoagent.agent.episode import episode_domain, make_planner
    from egoagent.agent.ier import EgocentricAgent
    from egoagent.catalogue import parse_structured_goal
    from egoagent.config import load_config
    from egoagent.domains.alfred.env import make_env
    from egoagent.sim import tasks

    t, p = parse_structured_goal("pick_and_place_simple:Apple:CounterTop")
    task = tasks.task_from_params("FloorPlan1", t, p, 1)
    cfg = load_config(None, [f"agent.perception={mode}", f"sim.max_steps={max_steps}"])
    env = make_env(cfg)
    perceived = env.sim
    assert isinstance(perceived, PerceivedEnv)
    spy = Spy(perceived.env)
    perceived.env = spy
    rec = Record(mode)
    recording = Recording(env, perceived, rec)
    domain = episode_domain(cfg)
    goal = domain.goal

    def seen_goal(brief: Any, obs: Any, goal_text: str | None) -> Any:
        rec.briefs.append(brief)
        return goal(brief, obs, goal_text)

    domain.goal = seen_goal  # type: ignore[method-assign]
    EgocentricAgent(recording, domain, make_planner(cfg, domain), cfg).run(task)
    last = rec.observations[-1]
    receptacle = next((v.object_id for v in last.objects if v.is_receptacle), None)
    for target in (receptacle, "NoSuchTrack_9"):
        if target is not None:
            recording.step(Action("PickupObject", target))
    rec.reads = spy.reads
    assert any(e for e in rec.errors), "the episode had no refusal to check"
    return rec


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["gt-frames", "learned"])
def test_an_episode_leaks_nothing_to_the_agent(mode: str) -> None:
    rec = _episode(mode)
    assert rec.detected and rec.briefs and len(rec.observations) > 10
    assert leaks(rec) == []


def _short(mode: str) -> tuple[Record, PerceivedEnv, HouseholdEnv]:
    """A few steps through the perception wrapper alone (a refusal among them), recorded."""
    sim = HouseholdEnv(render=True)
    spy = Spy(sim)
    env = PerceivedEnv(spy, _perception(mode), visibility=1.5)  # type: ignore[arg-type]
    rec = Record(mode, briefs=[TaskBrief.of(kitchen_task(), None)])
    obs = env.reset(kitchen_task())
    rec.observations.append(obs)
    rec.detected |= {d.cls for d in env.detections()}
    for action in (Action("PickupObject", "NoSuchTrack_9"), Action("RotateLeft"), Action("LookDown")):
        obs, _, info = env.step(action)
        rec.observations.append(obs)
        rec.errors.append(info.error)
        rec.detected |= {d.cls for d in env.detections()}
        if isinstance(obs.frames, GtFrame):
            rec.detected |= set(obs.frames.classes.values())
    rec.reads = spy.reads
    return rec, env, sim


def test_the_checker_catches_a_planted_leak() -> None:
    rec, env, sim = _short("gt-frames")
    assert rec.errors[0] == "bad_interact_mask"
    assert leaks(rec) == []  # the clean record passes
    assert sim.world is not None
    real_id = next(t.id for t in sim.world.things.values() if t.kind == "receptacle")
    undetected = next(
        c for c in sorted(CLASSES) if c not in rec.detected and c not in {"Apple", "CounterTop"}
    )
    obs = rec.observations[-1]
    planted = {
        "a simulator id in a refusal": dataclasses.replace(
            rec, errors=[*rec.errors, f"{real_id} is already open"]
        ),
        "a refusal in words": dataclasses.replace(rec, errors=[*rec.errors, "Apple cannot be placed in Mug"]),
        "an undetected class": dataclasses.replace(
            rec, observations=[*rec.observations, dataclasses.replace(obs, held_object=f"{undetected}_1")]
        ),
        "the renderer's frames": dataclasses.replace(
            rec, observations=[*rec.observations, dataclasses.replace(obs, frames=sim.frames())]
        ),
        "stable instance ids": dataclasses.replace(
            rec,
            observations=[
                *rec.observations,
                dataclasses.replace(
                    obs, frames=GtFrame(sim.frames().rgb, sim.frames().depth, sim.frames().instance, {})
                ),
            ],
        ),
        "the world read through the wrapper": dataclasses.replace(rec, reads=[*rec.reads, "world"]),
        "the whole task given to the domain": dataclasses.replace(rec, briefs=[kitchen_task()]),
    }
    for what, bad in planted.items():
        assert leaks(bad), f"the checker missed {what}"
    # and in the learned mode's record, a depth frame is a leak
    lrec, _, lsim = _short("learned")
    assert leaks(lrec) == []
    fr = lsim.frames()
    depth = dataclasses.replace(lrec.observations[-1], frames=RgbWithGt(fr.rgb, fr.depth))
    assert leaks(dataclasses.replace(lrec, observations=[*lrec.observations, depth]))


def test_the_wrapper_forwards_nothing_of_the_simulator() -> None:
    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    env.reset(kitchen_task())
    for name in ("world", "goal_progress", "hidden_classes", "task", "goal", "frames", "candidates", "truth"):
        assert not hasattr(env, name), name
    assert env.unwrapped is sim  # evaluation's way to the ground truth


def test_the_pose_is_the_agents_odometry() -> None:
    sim = HouseholdEnv(render=True)
    env = PerceivedEnv(sim)
    obs = env.reset(kitchen_task())
    assert sim.world is not None
    for name in ("RotateLeft", "MoveAhead", "MoveAhead", "LookDown", "RotateRight", "MoveAhead", "LookUp"):
        obs, _, info = env.step(Action(name))
        # integrated from its own successful motions, it agrees with where the simulator has it
        assert obs.pose == sim.world.pose, (name, info.success)
    assert obs.pose is not sim.world.pose
