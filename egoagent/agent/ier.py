"""Iterative Exploration Replanning (the paper's Algorithm 1) for the ALFRED domain.

Each iteration plans for the goal over the mental state; when no plan exists it plans to explore instead (ExploreAct
copies of the exploration actions over unvisited anchors: frontier cells and unopened receptacles, ranked by object
preference). The plan is executed step by step through the skill layer; a failed action stops execution and, with
fault recovery on, the agent replans from what it now knows. The goal is achieved when a goal plan was executed and
the believed state satisfies the goal.
"""

from __future__ import annotations

import random
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from egoagent.agent.mental_state import Belief, MentalState
from egoagent.agent.problem import BuiltProblem, build_problem, cell_name, interest_classes, relevant_classes
from egoagent.agent.skills import ScanPolicy, SkillError, expand, look_around
from egoagent.agent.spatial_graph import AHEAD, Cell, pose_cell
from egoagent.config import Config
from egoagent.goals import Goal
from egoagent.planning.api import Atom, ExploreSpec, PlanningCall, ProblemSpec
from egoagent.sim import vocab
from egoagent.sim.api import Action, Environment, Observation, StepInfo, TaskSpec

Planner = Callable[[ProblemSpec, str], PlanningCall]  # (problem, mode) -> record
Listener = Callable[[str, dict[str, Any]], None]

NEAR_CELLS = 6  # 1.5 m in grid cells: "near" a frontier cell for object preference
REPEAT_LIMIT = 3  # the same goal plan made this often without success ends the episode
SCAN_COST = 8  # primitive steps of a look-around on arriving at a frontier cell


@dataclass
class Outcome:
    """What the loop did, for the trace."""

    success: bool = False
    reason: str = ""
    failure_mode: str | None = None
    iterations: list[dict[str, Any]] = field(default_factory=list)
    steps: list[dict[str, Any]] = field(default_factory=list)
    last_info: StepInfo | None = None
    last_obs: Observation | None = None
    sim_time: float = 0.0
    planning_time: float = 0.0


class EgocentricAgent:
    """The IER agent: mental state, spatial graph, planner calls and skills, over one Environment."""

    def __init__(self, env: Environment, config: Config, planner: Planner, listener: Listener | None = None):
        self.env, self.cfg, self.planner = env, config, planner
        self.listen = listener or (lambda event, data: None)
        self.ms = MentalState()
        self.scan = ScanPolicy(horizons=tuple(config.agent.scan_horizons))
        self.out = Outcome()
        self.given_up: set[str] = set()  # anchors (cell names / receptacle ids) that could not be explored
        self.distrust: set[Atom] = set()  # facts dropped after a skill ran without its effect
        self.plans_seen: dict[tuple[Atom, ...], int] = {}
        self.rng = random.Random(0)
        self.started = 0.0

    # -- the loop ------------------------------------------------------------------------------------------------
    def run(self, task: TaskSpec, goal: Goal) -> Outcome:
        self.started = time.perf_counter()
        self.rng = random.Random(task.seed)
        self.goal = goal
        t = time.perf_counter()
        obs = self.env.reset(task)
        self.out.sim_time += time.perf_counter() - t
        self.out.last_obs = obs
        self.ms.update(obs)
        a = self.cfg.agent
        if a.init_observation_steps:
            self._random_walk(a.init_observation_steps)
        elif a.look_around_at_start:
            for action in look_around(self.ms, self.scan):
                if not self._act(action, None):
                    break
        while not self.out.success and not self.out.reason:
            if self._limits_reached():
                break
            bp = build_problem(self.ms, goal, f"solve{len(self.out.iterations)}", distrust=self.distrust)
            call = self._plan(bp, "solve")
            if call.status == "solved":
                key = tuple(call.plan)
                self.plans_seen[key] = self.plans_seen.get(key, 0) + 1
                if self.plans_seen[key] > REPEAT_LIMIT:
                    self._fail(
                        f"the same plan was made {REPEAT_LIMIT} times without reaching the goal", "other"
                    )
                    break
                done = self._execute(call, bp)
                if done and self.ms.believes(goal):
                    self.out.success = True
                elif not done and not a.fault_recovery:
                    self._fail("an action failed and fault recovery is off", self._last_failure_mode())
                continue
            self._explore_once(call)
        return self.out

    def _explore_once(self, solve_call: PlanningCall) -> None:
        a = self.cfg.agent
        cells, recs = self._anchors()
        if not cells and not recs:
            mode = "planner_timeout" if solve_call.status == "timeout" else self._not_found_mode()
            self._fail("no plan for the goal and nothing left to explore", mode)
            return
        names_cells = {cell_name(c): c for c in cells}
        anchors = tuple(list(names_cells) + [r.name for r in recs])
        excl = tuple(a.irreversible_actions) if a.irreversible_after_goal_plan else ()
        spec = ExploreSpec(anchors=anchors, actions=dict(a.exploration_actions), exclude_actions=excl)
        bp = build_problem(
            self.ms,
            self.goal,
            f"explore{len(self.out.iterations)}",
            anchors_cells=cells,
            anchor_receptacles=recs,
            explore=spec,
            distrust=self.distrust,
        )
        call = self._plan(bp, "explore")
        if call.status != "solved":
            # These anchors cannot be reached by any plan: set them aside and try the others next iteration.
            self.given_up.update(names_cells)
            self.given_up.update(r.object_id for r in recs)
            if call.status == "timeout" and self._anchors() == ([], []):
                self._fail("the planner timed out", "planner_timeout")
            return
        done = self._execute(call, bp)
        for step in call.plan:
            for arg in step[1:]:
                if arg in names_cells:
                    self.given_up.add(arg)  # visited (or tried): never offered again
                elif arg in bp.objects and bp.objects[arg].object_id in {r.object_id for r in recs}:
                    if step[0].lower() == "openobject":
                        self.given_up.add(bp.objects[arg].object_id)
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
        }
        self.out.iterations.append(rec)
        self.listen("plan", rec)
        return call

    # -- execution -----------------------------------------------------------------------------------------------
    def _execute(self, call: PlanningCall, bp: BuiltProblem) -> bool:
        """Run the plan's steps; False at the first failed action, impossible step or simulator limit."""
        for step in call.plan:
            try:
                for action in expand(step, bp, self.ms, self.scan):
                    if not self._act(action, step):
                        return False
            except SkillError as e:
                self._skill_failed(step, str(e))
                return False
            missed = self._missed_effect(step, bp)
            if missed:
                self._skill_failed(step, missed)
                return False
            if self._limits_reached():
                return False
        return True

    def _skill_failed(self, step: Atom, error: str) -> None:
        self.out.steps.append({"plan_step": " ".join(step), "action": None, "success": False, "error": error})
        self.listen("skill_error", {"step": " ".join(step), "error": error})

    def _missed_effect(self, step: Atom, bp: BuiltProblem) -> str | None:
        """After a state-changing skill, check its main effect in what the agent now perceives.

        An appliance that ran without effect (a sink whose faucet does not wet it, say) is distrusted from then on,
        so the next plan uses another one."""
        name = step[0].lower()
        flag = {
            "heatobject": ("is_hot", "heater"),
            "coolobject": ("is_cool", "cooler"),
            "cleanobject": ("is_clean", "cleaner"),
            "sliceobject": ("is_sliced", None),
            "toggleon": ("is_toggled", None),
        }.get(name)
        if flag is None:
            return None
        obj = bp.objects.get(step[2])
        belief = self.ms.objects.get(obj.object_id) if obj else None
        if belief is None or getattr(belief.state, flag[0]):
            return None
        if flag[1] is not None and len(step) > 3:
            self.distrust.add((flag[1], step[3]))
        return f"{' '.join(step)} ran but {step[2]} is not {flag[0].removeprefix('is_')}"

    def _act(self, action: Action, step: Atom | None) -> bool:
        t = time.perf_counter()
        obs, _cost, info = self.env.step(action)
        self.out.sim_time += time.perf_counter() - t
        self.out.last_obs, self.out.last_info = obs, info
        rec = {
            "index": obs.step,
            "plan_step": " ".join(step) if step else None,
            "action": action.name,
            "target": action.object_id,
            "success": obs.success,
            "error": obs.error or None,
        }
        self.out.steps.append(rec)
        self.listen("step", rec)
        if not obs.success and action.name == "MoveAhead":
            self.ms.graph.mark_blocked(self.ms.pose)
        self.ms.update(obs)
        return obs.success and not obs.done

    def _random_walk(self, n: int) -> None:
        """The paper's initial observation phase: ``n`` random exploration steps before planning."""
        for _ in range(n):
            if self._limits_reached():
                return
            c = pose_cell(self.ms.pose)
            d = AHEAD[int(self.ms.pose.rotation) % 360]
            options = ["RotateLeft", "RotateRight"]
            if (c[0] + d[0], c[1] + d[1]) in self.ms.graph.free:
                options += ["MoveAhead"] * 4
            self._act(Action(self.rng.choice(options)), None)
        for action in look_around(self.ms, self.scan):
            if not self._act(action, None):
                return

    # -- exploration anchors -------------------------------------------------------------------------------------
    def _anchors(self) -> tuple[list[Cell], list[Belief]]:
        """The next unvisited anchors to offer the planner: frontier cells or unopened receptacles.

        Candidates are ranked by cost (steps to get there, plus a look-around or an open) less, with object
        preference, a bonus for being near objects of interest (cells) or able to hold a missing class
        (receptacles). Far frontier cells and promising receptacles come first; nearer cells and the other
        receptacles only when those run out. Anchors of one kind are offered together (at most ``max_anchors``),
        so the planner's shortest plan cannot override the ranking by preferring the cheaper kind.
        """
        a = self.cfg.agent
        dist = self.ms.graph.distances_from(self.ms.pose)
        missing = self._missing_classes()
        holders = {r for r, objs in vocab.RECEPTACLE_OBJECTS.items() if objs & missing}
        interest = interest_classes(self.goal)
        known = [(b.pose.cell, b.cls) for b in self.ms.objects.values() if b.pose is not None]
        use_cells = "location" in a.anchor_types
        closed = [
            b
            for b in self.ms.objects.values()
            if "receptacle" in a.anchor_types
            and b.is_receptacle
            and "openable" in b.properties
            and not b.inspected
            and b.pose is not None
            and b.object_id not in self.given_up
            and b.pose.cell in dist
        ]

        def cells_at(spacing: float) -> list[Cell]:
            if not use_cells:
                return []
            return [
                c for c in self.ms.graph.frontier(spacing) if c in dist and cell_name(c) not in self.given_up
            ]

        def cell_cost(c: Cell) -> float:
            cost = float(dist[c] + SCAN_COST)
            if a.object_preference:
                near = [cls for (kc, cls) in known if abs(kc[0] - c[0]) + abs(kc[1] - c[1]) <= NEAR_CELLS]
                cost -= 3.0 * min(4, sum(1 for cls in near if cls in interest)) + 0.5 * min(6, len(near))
            return cost

        def rec_cost(b: Belief) -> float:
            assert b.pose is not None
            return dist[b.pose.cell] + 1.0 - (3.0 if a.object_preference and b.cls in holders else 0.0)

        promising = [b for b in closed if b.cls in holders or not missing]
        tiers: list[list[tuple[float, Any]]] = [
            [(cell_cost(c), c) for c in cells_at(a.frontier_spacing_m)]
            + [(rec_cost(b), b) for b in promising],
            [(cell_cost(c), c) for c in cells_at(a.frontier_spacing_m / 2)],
            [(cell_cost(c), c) for c in cells_at(0.25)],
            [(rec_cost(b), b) for b in closed if b not in promising],
        ]
        for tier in tiers:
            if not tier:
                continue
            tier.sort(key=lambda t: (t[0], str(t[1])))
            kind = type(tier[0][1])
            best = [x for _, x in tier if type(x) is kind][: a.max_anchors]
            return [x for x in best if isinstance(x, tuple)], [x for x in best if isinstance(x, Belief)]
        return [], []

    def _missing_classes(self) -> set[str]:
        """Relevant classes of which no instance is known and reachable."""
        have = {b.cls for b in self.ms.objects.values() if b.pose is not None or b.object_id == self.ms.held}
        return relevant_classes(self.goal) - have

    # -- limits and failure modes --------------------------------------------------------------------------------
    def _limits_reached(self) -> bool:
        a = self.cfg.agent
        obs = self.out.last_obs
        if obs is not None and obs.done:
            self._fail(
                f"simulator limit reached after {obs.step} steps, {obs.failures} failures",
                "step_or_failure_limit",
            )
        elif len(self.out.iterations) >= a.max_iterations:
            self._fail(f"{a.max_iterations} planning iterations without reaching the goal", "other")
        elif time.perf_counter() - self.started > a.episode_timeout_s:
            self._fail(f"episode wall-clock cut-off of {a.episode_timeout_s:g} s reached", "other")
        return bool(self.out.reason)

    def _fail(self, reason: str, mode: str | None) -> None:
        if not self.out.reason:
            self.out.reason, self.out.failure_mode = reason, mode or "other"

    def _last_failure_mode(self) -> str:
        last = next((s for s in reversed(self.out.steps) if not s["success"]), None)
        if last is None:
            return "other"
        if last["action"] == "MoveAhead":
            return "collision"
        return "interaction_failed"

    def _not_found_mode(self) -> str:
        return "object_not_found" if self._missing_classes() else "other"
