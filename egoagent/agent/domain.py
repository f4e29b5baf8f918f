"""The seam between the generic IER loop and one world: the ``Environment`` and ``Domain`` protocols.

The loop (``egoagent/agent/ier.py``, the paper's Algorithm 1) sees a world only through what is declared here, the
way pyperplan's search sees a task only through ``goal_reached`` and ``get_successor_states``. Everything that names
a thing of one world (its actions, object classes, state flags, PDDL predicates, geometry) lives in that world's
domain package (``egoagent/domains/<name>/``), which implements these protocols. Nothing here imports a simulator
or a vocabulary; a test scans ``egoagent/agent/`` to keep it so.

One episode, as the loop drives it::

    obs, fb   = env.reset(task)                          # fb: Feedback (step count, done, goal progress)
    ms        = domain.new_mental_state(); ms.update(obs)
    goal      = domain.goal(TaskBrief.of(task, goal_text), obs, goal_text)  # an OrderedGoal: stages in order
    for probe in domain.initial_actions(ms, rng): act     # look-around / the paper's random walk
    loop over goal.stages[i]:
        bp = domain.build_problem(ms, stage, name)        # -> planner(bp.spec, "solve")
        no plan -> anchors = domain.anchors(ms, stage, given_up)
                   bp = domain.build_problem(..., anchors=anchors, explore=ExploreSpec(...)) -> planner(.., "explore")
        each plan step: for action in domain.expand(step, bp, ms): env.step(action); ms.update(obs)
                        domain.check_effect(step, bp, ms) -> None, or a MissedEffect (facts to distrust)
        a skill's SkillRefusal (what it lacks) -> domain.on_refusal(...) -> anchors to explore for it at once, or
                        facts learned; the same plan again, with nothing left to try for it, ends as skill_refused
        after a goal plan ran: domain.stage_holds(ms, stage) -> next stage, or success after the last one
    failures are named by domain.action_failure_mode / domain.no_plan_mode, refined by env.diagnose
    the trace: the loop's records, fb's goal progress and reward, and env.record()'s sections

Types the loop treats as opaque (``Any`` below) belong to the domain: observations, primitive actions (read only
through ``PrimitiveAction``), goal stages, problem-name bindings and anchor handles.
"""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

from egoagent.agent.config import AgentConfig
from egoagent.planning.api import Atom, ExploreSpec, ProblemSpec

# The failure modes a trace may carry (``result.failure_mode`` in egoagent/schemas/trace.schema.json). A domain
# names its failures with these; the evaluation counts failures by them.
FAILURE_MODES: tuple[str, ...] = (
    "object_not_found",  # no plan, nothing left to explore, and a goal object was never found
    "collision",  # a motion failed (blocked move)
    "interaction_failed",  # an interaction failed (pick up, open, toggle, ...)
    "object_in_closed_receptacle",  # (env's diagnosis) the missing object exists but is enclosed
    "language_error",  # the goal could not be read from the instruction / mission
    "planner_timeout",  # the planner ran out of time and nothing else was left to try
    "planner_error",  # the planner failed (crashed, bad output, invalid plan) and nothing else was left to try
    "step_or_failure_limit",  # the environment ended the episode (step or failure budget; ALFRED names a failure
    # budget's end by what failed instead: interaction_failed, collision or bad_mask)
    "bad_mask",  # (env's diagnosis) interactions named by a mask that named nothing: target not in the frame
    "belief_mismatch",  # the agent believed the goal achieved, the environment does not (a perception error)
    "no_plan",  # no plan for the goal, nothing left to explore, and every object the goal names was seen
    "agent_limit",  # the agent's own budget ran out: planning iterations (agent.max_iterations) or wall clock
    "skill_refused",  # a skill refused a plan step for want of knowledge (a SkillRefusal), and exploring for what
    # it lacked was tried until nothing was left to try: the episode's reason is the skill's
    "no_progress",  # the same goal plan ran to its end REPEAT_LIMIT times, nothing failing, and the goal was still
    # not believed after it (what the plan did was not perceived as the plan expected: a track taken for another)
    "premature_success",  # (env's diagnosis of belief_mismatch) the agent believed a goal over every object of a
    # class achieved while an object that could falsify it was somewhere it had never looked
    "other",
)


# -- what the environment reports ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Feedback:
    """What an environment reports with each observation, besides what the agent perceives.

    The loop reads only this for bookkeeping (trace records, limits); it never reads the world. ``goal_met`` and
    ``goal_total`` are the environment's own judgement of the task (ALFRED: goal conditions; BabyAI: 1 of 1 once
    the episode terminated with a positive reward): they go into the trace's result and are never used to decide.
    """

    success: bool = True  # the last action took effect (True after reset)
    error: str = ""  # why it did not, as the agent was told (ALFRED's frame modes: the refusal's kind alone)
    sim_error: str = (
        ""  # the environment's own words for it, when they differ: for the trace, never to decide
    )
    step: int = 0  # primitive steps taken so far in the episode
    failures: int = 0  # failed actions so far
    done: bool = False  # the episode is over: no further step will be taken
    done_reason: str | None = None  # e.g. "max_steps", "max_failures", "terminated", "truncated"
    goal_met: int = 0
    goal_total: int = 0
    reward: float = 0.0  # reward of this step (0.0 where the environment has none)
    total_reward: float | None = None  # reward summed over the episode so far; None: the environment has none


class PrimitiveAction(Protocol):
    """A primitive action as the loop records it in the trace (``action`` and ``target`` of a step)."""

    @property
    def name(self) -> str: ...

    @property
    def object_id(self) -> str | None: ...  # the target object, None for motions


class Task(Protocol):
    """One fully specified episode of some environment (ALFRED: a floor-plan task; BabyAI: a level and seed).

    Tasks are pydantic models: the trace stores ``model_dump(mode="json")`` as its ``task``."""

    @property
    def task_id(self) -> str: ...

    @property
    def seed(self) -> int: ...

    @property
    def expert_path_length(self) -> int | None: ...  # a reference solution's length, None when unknown

    def model_dump(self, *, mode: str = "python") -> dict[str, Any]: ...


@runtime_checkable
class Environment(Protocol):
    """A world the agent acts in (Gymnasium's shape: reset, then step until done), made by name in
    ``egoagent.envs``. Extra behaviour (fault injection, time limits) is a wrapper implementing the same protocol.
    """

    def reset(self, task: Any) -> tuple[Any, Feedback]:
        """Start ``task``; the first observation and the feedback at step 0 (goal progress included)."""
        ...

    def step(self, action: Any) -> tuple[Any, Feedback]:
        """Carry out one primitive action; the next observation and its feedback."""
        ...

    def diagnose(self, failure_mode: str, goal: OrderedGoal) -> str:
        """Refine the failure mode of a failed episode from the environment's ground truth, for evaluation only
        (the agent's decisions never see it): ALFRED turns ``object_not_found`` into
        ``object_in_closed_receptacle`` when an object of ``goal`` is enclosed. Return ``failure_mode`` unchanged
        when there is nothing to add."""
        ...

    def record(self) -> dict[str, Any]:
        """What the environment adds to the episode's trace, as top-level sections (ALFRED with ``sim.faults`` on:
        ``{"faults": ...}``); a ``"result"`` entry, if any, is merged into the trace's result. ``{}`` for nothing.
        Called once, after the episode."""
        ...


# -- what the domain gives the loop ----------------------------------------------------------------------------
class MentalState(Protocol):
    """Algorithm 1's (O, I): what the agent knows of its world, built from observations only."""

    @property
    def step(self) -> int: ...  # primitive steps taken, as last perceived

    def update(self, obs: Any) -> None:
        """Fold one observation in (including what a failed action teaches, e.g. a blocked move)."""
        ...


@dataclass(frozen=True)
class OrderedGoal:
    """A goal as a sequence of stages achieved in order ("A, then B"; "A after you B" is B then A).

    The loop plans for the current stage only and moves to the next when ``Domain.stage_holds`` says the stage
    holds in the mental state right after a goal plan was executed; the goal is achieved after the last stage.
    ALFRED's goals have one stage. ``text`` is how the goal is written in the trace (ALFRED: the PDDL goal)."""

    stages: tuple[Any, ...]
    text: str

    def __post_init__(self) -> None:
        if not self.stages:
            raise ValueError("an OrderedGoal needs at least one stage")


@dataclass(frozen=True)
class TaskBrief:
    """What the domain is told of a task to choose its goal (``Domain.goal``): the goal it is given, if any (the
    task's ground-truth goal, when no other goal text is given), and the task's description; nothing of the world
    the task was generated in (its placement, its floor plan, its type)."""

    goal: str = ""
    description: str = ""

    @staticmethod
    def of(task: Any, goal_text: str | None) -> TaskBrief:
        given = "" if goal_text else str(getattr(task, "goal", "") or "")
        return TaskBrief(given, str(getattr(task, "description", "") or ""))


class GoalError(Exception):
    """The goal cannot be read from the task (a mission outside the grammar, say). The episode fails with
    failure mode ``language_error``; bad command-line input is a ``UserError`` instead."""


@dataclass(frozen=True)
class Probe:
    """One action of the initial observation phase; ``stop_on_failure``: a failure ends the phase."""

    action: Any
    stop_on_failure: bool = True


@dataclass(frozen=True)
class Anchor:
    """An unvisited place or object whose exploration may reveal more of the world (Algorithm 1's anchors).

    ``kind`` is one of the configured anchor types (``agent.anchor_types``: ALFRED "location" for frontier cells
    and "receptacle" for closed receptacles; BabyAI e.g. "location", "door", "box"). ``name`` is its object name
    in the exploration problem (the loop puts it in ``ExploreSpec.anchors``); ``key`` is what the loop remembers
    once the anchor is explored or set aside, so it is not offered again (stable across iterations); ``ref`` is the
    domain's own handle (a cell, a belief), opaque to the loop."""

    name: str
    kind: str
    key: str
    ref: Any = field(default=None, compare=False)


class BuiltProblem(Protocol):
    """A planning problem built from the mental state, and (domain-side) what its names stand for, so that
    ``Domain.expand`` can turn plan steps back into actions on real things."""

    @property
    def spec(self) -> ProblemSpec: ...


@dataclass(frozen=True)
class MissedEffect:
    """A state-changing plan step ran but its effect is not perceived: why, and the facts (ground atoms of the
    PDDL domain) the agent stops relying on for the rest of the episode (e.g. an appliance that does not work)."""

    message: str
    distrust: frozenset[Atom] = frozenset()


class SkillError(Exception):
    """A plan step cannot be expanded into actions from what the agent knows (no known path, no tool in view)."""


# What a skill may say it lacks (``SkillRefusal.kind``); each domain turns a kind into what to explore for it.
NEEDS_FREE_CELL_NEAR = (
    "needs_free_cell_near"  # somewhere free to put a held thing down (near ``about``, if set)
)
NO_KNOWN_PATH = "no_known_path"  # no path over the known free space to where the step acts on ``about``
NOT_IN_VIEW = "not_in_view"  # ``about`` (or a thing it needs, e.g. a tool at it) is not seen from here
BLOCKED_APPROACH = "blocked_approach"  # every known way to ``about`` is blocked (by a thing, or by ``about``)
REFUSAL_KINDS: tuple[str, ...] = (NEEDS_FREE_CELL_NEAR, NO_KNOWN_PATH, NOT_IN_VIEW, BLOCKED_APPROACH)


class SkillRefusal(SkillError):
    """A skill's refusal that says what the agent lacks, so that the loop can explore for it (``Domain.on_refusal``)
    before it makes the same plan again: ``kind`` is one of ``REFUSAL_KINDS``, ``about`` the problem name of the
    thing it concerns (None: the agent itself, or nothing in particular), ``message`` the skill's reason in words
    (the episode's reason if nothing is left to try)."""

    def __init__(self, kind: str, message: str, about: str | None = None) -> None:
        if kind not in REFUSAL_KINDS:
            raise ValueError(f"unknown refusal kind {kind!r}: one of {', '.join(REFUSAL_KINDS)}")
        super().__init__(message)
        self.kind, self.message, self.about = kind, message, about


@dataclass(frozen=True)
class RefusalAnswer:
    """What a domain makes of a ``SkillRefusal``: anchors to explore for what the skill lacked (the loop plans an
    exploration over them at once), or, with none, ``learned``: facts it put in the mental state that change what the
    skill or the planner will do (e.g. a looser choice of cell once nothing is left to explore). Neither: nothing is
    left to try for this refusal."""

    anchors: tuple[Anchor, ...] = ()
    learned: bool = False


@dataclass(frozen=True)
class ExplorationModel:
    """A domain's exploration defaults, used where ``agent.anchor_types`` / ``agent.exploration_actions`` /
    ``agent.irreversible_actions`` are not set in the configuration.

    ``exploration_actions`` maps a PDDL action to its parameter that takes the anchor (``{"move": "?to"}``); a plan
    step of one of these actions naming an anchor explores it. ``irreversible_actions`` are kept out of exploration
    plans when ``agent.irreversible_after_goal_plan`` is on."""

    anchor_types: tuple[str, ...]
    exploration_actions: dict[str, str]
    irreversible_actions: tuple[str, ...] = ()

    def with_config(self, agent: AgentConfig) -> ExplorationModel:
        """These defaults with the configuration's settings, where it has them, put over them."""
        return ExplorationModel(
            anchor_types=tuple(agent.anchor_types) if agent.anchor_types is not None else self.anchor_types,
            exploration_actions=dict(agent.exploration_actions)
            if agent.exploration_actions is not None
            else dict(self.exploration_actions),
            irreversible_actions=tuple(agent.irreversible_actions)
            if agent.irreversible_actions is not None
            else self.irreversible_actions,
        )


class Domain(Protocol):
    """What the generic loop needs of one world. One object per episode configuration (made by the domain
    package's ``make_domain(config)``); it holds no episode state: that is in the mental state."""

    name: str  # "alfred", "babyai": the domain package's name
    pddl_path: Path  # the PDDL domain file every problem of this domain is written against
    exploration: ExplorationModel  # its defaults with the configuration put over them (``with_config``)

    def new_mental_state(self) -> MentalState:
        """An empty mental state for a new episode (the loop calls ``update`` with the first observation)."""
        ...

    def goal(self, task: TaskBrief, obs: Any, goal_text: str | None) -> OrderedGoal:
        """The goal to pursue: from ``goal_text`` when given (a PDDL goal, a parsed instruction), else from the
        task's brief (its goal and description alone) or the first observation (BabyAI's ``mission``). Raises ``GoalError`` (episode fails as
        ``language_error``) or ``UserError`` (bad command-line input)."""
        ...

    def initial_actions(self, ms: MentalState, rng: random.Random) -> Iterator[Probe]:
        """The initial observation phase before the first plan (a look-around; the paper's random walk of
        ``agent.init_observation_steps``), produced lazily against the current mental state. ``rng`` is seeded
        with the task's seed."""
        ...

    def stage_holds(self, ms: MentalState, stage: Any) -> bool:
        """Whether the agent believes ``stage`` achieved (the goal test of Algorithm 1, per stage)."""
        ...

    def build_problem(
        self,
        ms: MentalState,
        stage: Any,
        name: str,
        *,
        anchors: Sequence[Anchor] = (),
        explore: ExploreSpec | None = None,
        distrust: frozenset[Atom] = frozenset(),
    ) -> BuiltProblem:
        """The planning problem of the mental state for ``stage``, named ``name``: objects that can matter,
        their facts, and, for exploration (``explore`` set), the anchors as objects with their facts. ``distrust``
        lists ground atoms to leave out (from ``MissedEffect``)."""
        ...

    def anchors(self, ms: MentalState, stage: Any, given_up: frozenset[str]) -> list[Anchor]:
        """The next anchors to offer one exploration problem, best first (at most ``agent.max_anchors``, of the
        configured anchor types, none whose key is in ``given_up``); empty when nothing is left to explore."""
        ...

    def expand(self, step: Atom, bp: BuiltProblem, ms: MentalState) -> Iterator[Any]:
        """The primitive actions of one plan step (ExploreAct copies included), produced lazily: the loop updates
        ``ms`` after each action before asking for the next, so paths start where the agent really is. Raises
        ``SkillError`` when the step cannot be carried out from what is known."""
        ...

    def check_effect(self, step: Atom, bp: BuiltProblem, ms: MentalState) -> MissedEffect | None:
        """After a plan step's actions all succeeded: None when its main effect is perceived (or the step has
        none worth checking), else what went wrong."""
        ...

    def action_failure_mode(self, action: Any | None) -> str:
        """The failure mode (one of ``FAILURE_MODES``) of the last failure when an action failed and fault
        recovery is off: ``action`` is the failed primitive action, or None when a plan step could not be carried
        out (``SkillError``, ``MissedEffect``). "collision" for a blocked motion, else "interaction_failed"."""
        ...

    def no_plan_mode(self, ms: MentalState, stage: Any) -> str:
        """The failure mode when no plan exists and nothing is left to explore: "object_not_found" when an object
        the stage needs was never seen, else "no_plan"."""
        ...

    # Optional (the loop checks with getattr): a domain without it answers every refusal with nothing to try.
    # def on_refusal(self, ms, stage, refusal: SkillRefusal, bp: BuiltProblem, given_up: frozenset[str])
    #     -> RefusalAnswer: what to explore (anchors, none whose key is in ``given_up``) or learn for ``refusal``,
    #     raised while expanding a step of the problem ``bp``.

    # Optional (the loop checks with getattr): a domain without it has no goals over every object of a class.
    # def hiding_anchors(self, ms, stage, given_up: frozenset[str]) -> list[Anchor]: the unexplored anchors (none
    #     whose key is in ``given_up``) that could hide an object making ``stage`` false, by the domain's placement
    #     rules; asked when ``stage_holds`` says yes, and the stage is believed only when the answer is empty.
