"""Iterative Exploration Replanning (the paper's Algorithm 1), for any world given as a ``Domain``.

Each iteration plans for the current stage of the goal over the mental state; when no plan exists it plans to
explore instead (ExploreAct copies of the exploration actions over the unvisited anchors the domain ranks). The plan
is executed step by step through the domain's skills; a failed action, an impossible step or a missed effect stops
execution and, with fault recovery on, the agent replans from what it now knows. A stage is achieved when a goal
plan was executed and the domain believes the stage holds; the goal is achieved after its last stage. A stage over
every object of a class ("every egg in the fridge") is believed only once no place is left unexplored that could
hide an object making it false (``Domain.hiding_anchors``): until then the loop explores those places and replans.

The loop knows no world: it reads the environment only through ``Feedback`` and the world only through the
domain (``egoagent/agent/domain.py``).
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

from egoagent.agent.domain import (
    Anchor,
    BuiltProblem,
    Domain,
    Environment,
    ExplorationModel,
    Feedback,
    GoalError,
    MentalState,
    OrderedGoal,
    RefusalAnswer,
    SkillError,
    SkillRefusal,
    TaskBrief,
)
from egoagent.config import Config
from egoagent.planning.api import Atom, ExploreSpec, PlanningCall, ProblemSpec
from egoagent.planning.explore import HAND

Planner = Callable[[ProblemSpec, str], PlanningCall]  # (problem, mode) -> record
Listener = Callable[[str, dict[str, Any]], None]

REPEAT_LIMIT = 3  # the same goal plan made this often, with nothing new tried in between, ends the episode
# A planner call's status that, when nothing is left to try, is the episode's failure mode (else the domain's).
PLANNER_FAILURE_MODES = {"timeout": "planner_timeout", "error": "planner_error"}


@dataclass
class Outcome:
    """What the loop did, for the trace."""

    success: bool = False
    reason: str = ""
    failure_mode: str | None = None
    goal: OrderedGoal | None = None  # None when the goal could not be read
    stages_done: int = 0
    iterations: list[dict[str, Any]] = field(default_factory=list)
    steps: list[dict[str, Any]] = field(default_factory=list)
    last: Feedback = field(default_factory=Feedback)  # the environment's last feedback
    sim_time: float = 0.0
    planning_time: float = 0.0
    revisions: list[dict[str, Any]] = field(default_factory=list)  # goal revisions (Domain.revise_goal)
    refusals: list[dict[str, Any]] = field(
        default_factory=list
    )  # skills' refusals and what was tried for each
    checks: int = 0  # explorations of places that could hide an object falsifying a universal goal


class EgocentricAgent:
    """The IER agent over one environment and the domain that knows its world; ``run`` may be called again."""

    def __init__(
        self,
        env: Environment,
        domain: Domain,
        planner: Planner,
        config: Config,
        listener: Listener | None = None,
    ):
        self.env, self.domain, self.planner, self.cfg = env, domain, planner, config
        self.listen = listener or (lambda event, data: None)
        self.explore_model: ExplorationModel = domain.exploration

    # -- the loop ------------------------------------------------------------------------------------------------
    def run(self, task: Any, goal_text: str | None = None) -> Outcome:
        """One episode of ``task``; ``goal_text`` replaces the task's own goal (e.g. one parsed from language)."""
        self.started = time.perf_counter()
        self.out = Outcome()
        self.given_up: set[str] = set()  # anchor keys explored or set aside: never offered again
        self.distrust: set[Atom] = set()  # facts dropped after a skill ran without its effect
        self.plans_seen: dict[tuple[int, tuple[Atom, ...]], int] = {}
        self.failed = False  # an action or a plan step has failed in this episode
        # the last failure when it was a skill's refusal (with the problem it was raised in); None after any other
        self.refusal: tuple[SkillRefusal, BuiltProblem] | None = None
        self.last_failed_action: Any | None = (
            None  # the last failed action; None when a plan step failed last
        )
        self.ms: MentalState = self.domain.new_mental_state()
        t = time.perf_counter()
        obs, fb = self.env.reset(task)
        self.out.sim_time += time.perf_counter() - t
        self.out.last = fb
        self.ms.update(obs)
        try:
            goal = self.domain.goal(
                TaskBrief.of(task, goal_text), obs, goal_text
            )  # goal and description only
        except GoalError as e:
            self._fail(f"cannot read the goal: {e}", "language_error")
            return self.out
        self.out.goal = goal
        self._initial_observation(random.Random(task.seed))
        a = self.cfg.agent
        while not self.out.success and not self.out.reason:
            if self._limits_reached():
                break
            i = self.out.stages_done
            stage = self.out.goal.stages[i]  # the goal may be revised on the way (Domain.revise_goal)
            bp = self.domain.build_problem(
                self.ms, stage, f"solve{len(self.out.iterations)}", distrust=frozenset(self.distrust)
            )
            call = self._plan(bp, "solve")
            if call.status == "solved":
                key = (i, tuple(call.plan))
                self.plans_seen[key] = self.plans_seen.get(key, 0) + 1
                if self.plans_seen[key] > REPEAT_LIMIT:
                    self._fail_repeated()
                    break
                done = self._execute(call, bp)
                if not done and self.refusal is not None and not self.out.reason:
                    # the skill said what it lacks: explore for it (or take in what the domain learned) before
                    # the same plan is made again; then that plan is not a repeat. Nothing to try: it counts.
                    if self._answer_refusal(stage):
                        self.plans_seen.pop(key, None)
                    continue
                # An environment that ends the episode on its last successful action (BabyAI on success) ends
                # the plan early too: the stage is checked all the same.
                ended = self.out.last.done and self.out.last.success
                if (
                    (done or ended)
                    and self.domain.stage_holds(self.ms, stage)
                    and self._looked_everywhere(stage)
                ):
                    self.out.stages_done += 1
                    n = len(self.out.goal.stages)
                    self.listen("stage", {"index": i, "of": n, "step": self.ms.step})
                    self.out.success = self.out.stages_done == n
                elif not done and not a.fault_recovery:
                    self._fail("an action failed and fault recovery is off", self._last_failure_mode())
                continue
            self._explore_once(call, stage)
        return self.out

    def _looked_everywhere(self, stage: Any) -> bool:
        """A stage over every object of a class holds over the known ones: before it is believed, the anchors that
        could hide an object making it false (``Domain.hiding_anchors``) are explored; True when none is left."""
        hiding = getattr(self.domain, "hiding_anchors", None)  # optional: a domain without universal goals
        if hiding is None or self.out.last.done:
            return True
        anchors = hiding(self.ms, stage, frozenset(self.given_up))
        if not anchors:
            return True
        self.out.checks += 1
        self.listen("check", {"anchors": [x.name for x in anchors], "step": self.ms.step})
        self._explore_with(list(anchors), stage)
        # what the exploration showed is new: the plan made next is no repeat
        self.plans_seen = {k: v for k, v in self.plans_seen.items() if k[0] != self.out.stages_done}
        return False

    def _initial_observation(self, rng: random.Random) -> None:
        """The domain's look-around (or the paper's random walk) before the first plan."""
        for probe in self.domain.initial_actions(self.ms, rng):
            if self._limits_reached():
                return
            if not self._act(probe.action, None) and probe.stop_on_failure:
                return

    def _answer_refusal(self, stage: Any) -> bool:
        """Ask the domain what to explore (or learn) for the last refusal, and do it; False: nothing to try."""
        assert self.refusal is not None
        refusal, bp = self.refusal
        on_refusal = getattr(self.domain, "on_refusal", None)
        answer: RefusalAnswer = (
            on_refusal(self.ms, stage, refusal, bp, frozenset(self.given_up))
            if on_refusal is not None
            else RefusalAnswer()
        )
        event = {
            "kind": refusal.kind,
            "about": refusal.about,
            "anchors": [x.name for x in answer.anchors],
            "learned": answer.learned,
        }
        self.listen("refusal", event)
        self.out.refusals.append({**event, "reason": refusal.message, "steps_before": self.ms.step})
        if answer.anchors:
            self._explore_with(list(answer.anchors), stage)
            return True
        return answer.learned

    def _fail_repeated(self) -> None:
        """The same plan again with nothing new tried since: end, named by the last failure's cause."""
        if self.refusal is not None:
            r = self.refusal[0]
            self._fail(
                f"{r.message} ({r.kind}): the same plan was made {REPEAT_LIMIT} times and nothing is left to "
                "explore for it",
                "skill_refused",
            )
            return
        # with no failure since the start, each of those plans ran to its end and the goal was still not believed
        self._fail(
            f"the same plan was made {REPEAT_LIMIT} times without reaching the goal",
            self._last_failure_mode() if self.failed else "no_progress",
        )

    def _explore_once(self, solve_call: PlanningCall, stage: Any) -> None:
        anchors = self.domain.anchors(self.ms, stage, frozenset(self.given_up))
        revise = getattr(self.domain, "revise_goal", None)  # optional: a domain that keeps goal hypotheses
        revised = revise(self.ms, self.out.goal, not anchors) if revise is not None else None
        if revised is not None:  # another reading of the goal fits what was seen: explore for it afresh
            self.out.goal, event = revised
            self.out.revisions.append(event)
            self.listen("goal_revised", event)
            self.given_up.clear()
            return
        if not anchors:
            # A planner that timed out or failed, not the world, is why no plan was found: say so.
            mode = PLANNER_FAILURE_MODES.get(solve_call.status) or self.domain.no_plan_mode(self.ms, stage)
            why = (
                f": {_first_line(solve_call.reason)}"
                if solve_call.status == "error" and solve_call.reason
                else ""
            )
            self._fail(f"no plan for the goal and nothing left to explore{why}", mode)
            return
        self._explore_with(anchors, stage)

    def _explore_with(self, anchors: list[Anchor], stage: Any) -> None:
        """Plan to explore ``anchors`` and carry the plan out; anchors no plan reaches are set aside."""
        a, model = self.cfg.agent, self.explore_model
        excl = model.irreversible_actions if a.irreversible_after_goal_plan else ()
        spec = ExploreSpec(
            anchors=tuple(x.name for x in anchors),
            actions=dict(model.exploration_actions),
            exclude_actions=tuple(excl),
        )
        bp = self.domain.build_problem(
            self.ms,
            stage,
            f"explore{len(self.out.iterations)}",
            anchors=anchors,
            explore=spec,
            distrust=frozenset(self.distrust),
        )
        call = self._plan(bp, "explore")
        if call.status == "unsolvable" and any(atom[0] == HAND for atom in bp.spec.init):
            # the held thing can be put nowhere the agent knows (the one place for it lost from view): explore
            # carrying it, rather than set every anchor aside for want of a free hand
            bp.spec.explore = replace(spec, hand_empty=False)
            call = self._plan(bp, "explore")
        if call.status != "solved":
            # These anchors cannot be reached by any plan: set them aside and try the others next iteration.
            self.given_up.update(x.key for x in anchors)
            explore_mode = PLANNER_FAILURE_MODES.get(call.status)
            if explore_mode and not self.domain.anchors(self.ms, stage, frozenset(self.given_up)):
                what = (
                    "timed out"
                    if call.status == "timeout"
                    else f"failed: {_first_line(call.reason) or 'no reason given'}"
                )
                self._fail(f"the planner {what}", explore_mode)
            return
        done = self._execute(call, bp)
        # An anchor named by an exploration action of the plan is explored (or was tried): never offered again.
        explorers = {n.lower() for n in model.exploration_actions}
        by_name = {x.name: x.key for x in anchors}
        for step in call.plan:
            if step[0].lower() in explorers:
                self.given_up.update(by_name[arg] for arg in step[1:] if arg in by_name)
        if not done and not a.fault_recovery:
            self._fail("an action failed and fault recovery is off", self._last_failure_mode())

    # -- planning ------------------------------------------------------------------------------------------------
    def _plan(self, bp: BuiltProblem, mode: str) -> PlanningCall:
        t = time.perf_counter()
        call = self.planner(bp.spec, mode)
        self.out.planning_time += time.perf_counter() - t
        rec = {
            "index": len(self.out.iterations),
            "mode": mode,
            "plan": [" ".join(s) for s in call.plan],
            "call": call.to_json(),
            "anchors": list(bp.spec.explore.anchors) if bp.spec.explore else [],
            "steps_before": self.ms.step,
            "stage": self.out.stages_done,
        }
        self.out.iterations.append(rec)
        self.listen("plan", rec)
        return call

    # -- execution -----------------------------------------------------------------------------------------------
    def _execute(self, call: PlanningCall, bp: BuiltProblem) -> bool:
        """Run the plan's steps; False at the first failed action, impossible step, missed effect or limit."""
        self.refusal = None
        for step in call.plan:
            try:
                for action in self.domain.expand(step, bp, self.ms):
                    if not self._act(action, step):
                        return False
            except SkillRefusal as e:
                self._skill_failed(step, e.message, e)
                self.refusal = (e, bp)
                return False
            except SkillError as e:
                self._skill_failed(step, str(e))
                return False
            missed = self.domain.check_effect(step, bp, self.ms)
            if missed is not None:
                self.distrust.update(missed.distrust)
                self._skill_failed(step, missed.message)
                return False
            if self._limits_reached():
                return False
        return True

    def _skill_failed(self, step: Atom, error: str, refusal: SkillRefusal | None = None) -> None:
        self.failed, self.last_failed_action, self.refusal = True, None, None
        rec: dict[str, Any] = {"plan_step": " ".join(step), "action": None, "success": False, "error": error}
        if refusal is not None:
            rec["refusal"] = {"kind": refusal.kind, "about": refusal.about}
        self.out.steps.append(rec)
        self.listen("skill_error", {"step": " ".join(step), "error": error})

    def _act(self, action: Any, step: Atom | None) -> bool:
        t = time.perf_counter()
        obs, fb = self.env.step(action)
        self.out.sim_time += time.perf_counter() - t
        self.out.last = fb
        rec = {
            "index": fb.step,
            "plan_step": " ".join(step) if step else None,
            "action": action.name,
            "target": action.object_id,
            "success": fb.success,
            "error": fb.error or None,
        }
        if fb.sim_error and fb.sim_error != fb.error:  # the simulator's words beside what the agent was told
            rec["sim_error"] = fb.sim_error
        self.out.steps.append(rec)
        self.listen("step", rec)
        if not fb.success:
            self.failed, self.last_failed_action, self.refusal = True, action, None
        self.ms.update(obs)
        return fb.success and not fb.done

    # -- limits and failure modes --------------------------------------------------------------------------------
    def _limits_reached(self) -> bool:
        a = self.cfg.agent
        fb = self.out.last
        if fb.done:
            self._fail(
                f"simulator limit reached after {fb.step} steps, {fb.failures} failures",
                "step_or_failure_limit",
            )
        elif len(self.out.iterations) >= a.max_iterations:
            self._fail(f"{a.max_iterations} planning iterations without reaching the goal", "agent_limit")
        elif time.perf_counter() - self.started > a.episode_timeout_s:
            self._fail(f"episode wall-clock cut-off of {a.episode_timeout_s:g} s reached", "agent_limit")
        return bool(self.out.reason)

    def _fail(self, reason: str, mode: str | None) -> None:
        if not self.out.reason:
            self.out.reason, self.out.failure_mode = reason, mode or "other"

    def _last_failure_mode(self) -> str:
        if not self.failed:
            return "other"
        return self.domain.action_failure_mode(self.last_failed_action)


def _first_line(text: str, limit: int = 200) -> str:
    """A planner's error text as one short line for the episode's reason (the trace keeps it whole)."""
    lines = text.strip().splitlines()
    return lines[0][:limit] if lines else ""
