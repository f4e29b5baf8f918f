"""ALFRED's environment adapter: egoagent's household simulator behind the environment-neutral protocol.

``AlfredEnv`` wraps any simulator of ``egoagent.sim.api`` that can also report its goal progress and the classes
hidden in closed receptacles (``HouseholdEnv``, and wrappers of it), and turns its observations' and steps'
bookkeeping into ``Feedback``. The observation itself passes through unchanged: the ALFRED mental state reads it.
With ``sim.faults`` on, the simulator is wrapped in the fault injector (``egoagent.sim.faults``) and the trace
records its faults; with ``agent.perception`` other than oracle, the observations are perception's tracks.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

from egoagent.agent.domain import Feedback, OrderedGoal
from egoagent.formulas import AnyGoal
from egoagent.sim.api import Action, Observation, StepInfo, TaskSpec
from egoagent.sim.faults import FaultyEnv, wrap
from egoagent.sim.refusals import Refusal, kind_of

if TYPE_CHECKING:
    from egoagent.config import Config
    from egoagent.evaluation.episodes import EpisodeSpec


class GroundTruth(Protocol):
    """The simulator's ground-truth queries, for evaluation only (the feedback's goal progress, the diagnosis of a
    failure); the agent's decisions never see them."""

    def goal_progress(self) -> tuple[int, int]: ...

    def hidden_classes(self) -> set[str]: ...

    def never_seen(self, classes: frozenset[str] | None) -> set[str]: ...


class AlfredSimulator(Protocol):
    """What the adapter needs of a simulator: ``egoagent.sim.api.Environment``, and under it (``unwrapped``, as
    in Gymnasium: the simulator under every wrapper) the ground-truth queries."""

    def reset(self, task: TaskSpec) -> Observation: ...

    def step(self, action: Action) -> tuple[Observation, float, StepInfo]: ...

    @property
    def unwrapped(self) -> GroundTruth: ...


class AlfredEnv:
    """The neutral ``Environment`` over one ALFRED simulator."""

    def __init__(self, sim: AlfredSimulator) -> None:
        self.sim = sim
        # failed actions of the episode, of them the masks that named nothing, and the blocked moves
        self._failed = 0
        self._bad_masks = 0
        self._blocked = 0
        self._limit: str | None = None  # the simulator's limit that ended the episode ("max_failures", ...)

    @property
    def unwrapped(self) -> GroundTruth:
        """The simulator under every wrapper (fault injector, perception)."""
        return self.sim.unwrapped

    def reset(self, task: TaskSpec) -> tuple[Observation, Feedback]:
        obs = self.sim.reset(task)
        self._failed = self._bad_masks = self._blocked = 0
        self._limit = None
        met, tot = self.sim.unwrapped.goal_progress()  # the feedback's bookkeeping, not the agent's
        return obs, _feedback(obs, None, int(met), int(tot))

    def step(self, action: Action) -> tuple[Observation, Feedback]:
        obs, _cost, info = self.sim.step(action)  # ALFRED has no reward (its step cost is 1)
        if not info.success:
            self._failed += 1
            self._bad_masks += kind_of(info.sim_error or info.error) is Refusal.BAD_INTERACT_MASK
            self._blocked += action.name == "MoveAhead"
        self._limit = info.done_reason
        return obs, _feedback(obs, info.done_reason, info.goal_met, info.goal_total, info.sim_error)

    def diagnose(self, failure_mode: str, goal: OrderedGoal) -> str:
        if failure_mode == "belief_mismatch":
            # a goal over every object of a class, believed with one of them never seen: premature success
            for stage in goal.stages:
                hiding = stage.hiding_classes()
                if (hiding is None or hiding) and self.sim.unwrapped.never_seen(hiding):
                    return "premature_success"
            return failure_mode
        if failure_mode in (
            "interaction_failed",
            "step_or_failure_limit",
            "skill_refused",
            "no_plan",
            "other",
        ):
            # most failed actions named a target the frame did not show (perception lost or mis-tracked it)
            if self._bad_masks and 2 * self._bad_masks >= self._failed:
                return "bad_mask"
            if failure_mode == "step_or_failure_limit" and self._limit == "max_failures":
                # ALFRED's failure limit is the failed actions' doing: named by what most of them were
                return "collision" if 2 * self._blocked > self._failed else "interaction_failed"
            return failure_mode
        if failure_mode != "object_not_found":
            return failure_mode
        stages: tuple[AnyGoal, ...] = goal.stages  # ALFRED's stages are goal-model goals
        types = set().union(*(s.types for s in stages))
        return (
            "object_in_closed_receptacle"
            if set(self.sim.unwrapped.hidden_classes()) & types
            else failure_mode
        )

    def record(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        result: dict[str, Any] = {}
        seconds = vars(self.sim).get("seconds")  # a perception wrapper's split of the simulator's time
        if seconds:
            result["simulator_parts"] = {k: round(v, 4) for k, v in seconds.items()}
        faulty: Any = self.sim
        while faulty is not None and not isinstance(faulty, FaultyEnv):  # under a perception wrapper, say
            faulty = vars(faulty).get("env")
        if faulty is not None:
            out["faults"] = faulty.trace_section()
            result["faults"] = out["faults"]["counts"]
        if result:
            out["result"] = result
        return out


def _feedback(obs: Observation, done_reason: str | None, met: int, tot: int, sim_error: str = "") -> Feedback:
    return Feedback(
        success=obs.success,
        error=obs.error,
        sim_error=sim_error,
        step=obs.step,
        failures=obs.failures,
        done=obs.done,
        done_reason=done_reason,
        goal_met=met,
        goal_total=tot,
    )


def make_env(config: Config) -> AlfredEnv:
    """The registry's factory (``egoagent.envs``, id "alfred"): the household simulator with ``config.sim``, inside
    the fault injector when ``sim.faults.enabled``, seen through perception (``agent.perception``): the oracle's
    ground-truth lists as they are, or, for gt-frames, rendered frames turned into tracked detections
    (``egoagent.perception.perceived_env``)."""
    from egoagent.sim.env import HouseholdEnv

    sim = config.sim
    mode = config.agent.perception
    frames = (
        mode != "oracle"
    )  # perception from frames misses its own detections (PerceivedEnv), not the views
    inner: Any = wrap(
        HouseholdEnv(sim, render=True if frames else None), sim.faults, sim.visibility_distance, not frames
    )
    if mode != "oracle":
        from egoagent.perception.modes import make_perception
        from egoagent.perception.perceived_env import PerceivedEnv

        inner = PerceivedEnv(
            inner, make_perception(mode, config.agent.perception_gt), sim.visibility_distance
        )
    return AlfredEnv(inner)


def make_task(episode: EpisodeSpec) -> TaskSpec:
    """The registry's task factory: an evaluation episode instantiated by the simulator's task generator."""
    from egoagent.evaluation.suites import instantiate

    return instantiate(episode)
