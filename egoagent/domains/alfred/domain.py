"""The ALFRED domain object: egoagent's household world as the generic IER loop sees it (``agent.domain.Domain``).

It composes this package's parts: the mental state and spatial graph, problem building over
``pddl/alfred.pddl``, the ranked anchors (frontier cells and closed receptacles), the skills and the effect checks.
ALFRED's goals have one stage: the task's PDDL goal (or one parsed from language).
"""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from egoagent.agent.domain import (
    Anchor,
    ExplorationModel,
    MissedEffect,
    OrderedGoal,
    Probe,
    RefusalAnswer,
    SkillRefusal,
    TaskBrief,
)
from egoagent.domains.alfred.anchors import (
    CELL,
    RECEPTACLE,
    hiding_anchors,
    missing_classes,
    rank_anchors,
    surroundings,
)
from egoagent.domains.alfred.effects import check_effect
from egoagent.domains.alfred.goal_revision import GoalRevision
from egoagent.domains.alfred.mental_state import MentalState
from egoagent.domains.alfred.problem import BuiltProblem, build_problem
from egoagent.domains.alfred.skills import ScanPolicy, expand, look_around
from egoagent.domains.alfred.spatial_graph import AHEAD, GRID, pose_cell
from egoagent.formulas import AnyGoal, read_goal
from egoagent.planning.api import Atom, ExploreSpec
from egoagent.sim.api import Action

if TYPE_CHECKING:
    from egoagent.config import Config

FLOOR_HORIZON = 60  # degrees down: the view's lower edge then reaches the agent's feet
PDDL_PATH = Path(__file__).resolve().parents[3] / "pddl" / "alfred.pddl"
EXPLORATION = ExplorationModel(
    anchor_types=(CELL, RECEPTACLE),
    exploration_actions={"move": "?to", "openObject": "?r"},
    irreversible_actions=("sliceObject", "heatObject", "coolObject", "cleanObject"),
)


class AlfredDomain:
    """ALFRED for the loop: one per configuration, no episode state (that is the ``MentalState``)."""

    name = "alfred"
    pddl_path = PDDL_PATH

    def __init__(self, config: Config) -> None:
        self.cfg = config
        self.exploration = EXPLORATION.with_config(config.agent)
        frames = config.agent.perception != "oracle"
        horizons = config.agent.frames_scan_horizons if frames else config.agent.scan_horizons
        self.scan = ScanPolicy(horizons=tuple(horizons), find_target=frames, nearest_first=frames)
        self.revision: GoalRevision | None = None

    def new_mental_state(self) -> MentalState:
        return MentalState()

    def goal(self, task: TaskBrief, obs: Any, goal_text: str | None) -> OrderedGoal:
        """The PDDL goal given (``goal_text``, or the brief's ground-truth goal); the brief holds the goal and the
        description alone, never the task's placement."""
        text = goal_text or task.goal
        self.revision = GoalRevision.for_task(task, goal_text, self.cfg)  # this episode's goal hypotheses
        return OrderedGoal((read_goal(text),), text)

    def revise_goal(
        self, ms: MentalState, goal: OrderedGoal, exhausted: bool
    ) -> tuple[OrderedGoal, dict[str, Any]] | None:
        """Before exploring (``exhausted``: nothing left to explore): a goal better backed by what was perceived,
        and its trace event; None to keep the goal."""
        return self.revision.revise(ms, exhausted) if self.revision is not None else None

    def initial_actions(self, ms: MentalState, rng: random.Random) -> Iterator[Probe]:
        a = self.cfg.agent
        if a.init_observation_steps:
            yield from self._random_walk(ms, rng, a.init_observation_steps)
        elif not a.look_around_at_start:
            return
        scan = self.scan
        if scan.find_target and FLOOR_HORIZON not in scan.horizons:
            # seen through frames, the floor around the start is under the view's lower edge at the usual
            # horizons: look down at it once, or a start in a nook knows no cell to move to
            scan = replace(scan, horizons=(*scan.horizons, FLOOR_HORIZON))
        yield from (Probe(action) for action in look_around(ms, scan))
        if scan.find_target:
            yield from _step_out(ms)

    def _random_walk(self, ms: MentalState, rng: random.Random, n: int) -> Iterator[Probe]:
        """The paper's initial observation phase: ``n`` random exploration steps (a failed one does not stop it)."""
        for _ in range(n):
            c = pose_cell(ms.pose)
            d = AHEAD[int(ms.pose.rotation) % 360]
            options = ["RotateLeft", "RotateRight"]
            if (c[0] + d[0], c[1] + d[1]) in ms.graph.free:
                options += ["MoveAhead"] * 4
            yield Probe(Action(rng.choice(options)), stop_on_failure=False)

    def stage_holds(self, ms: MentalState, stage: AnyGoal) -> bool:
        return ms.believes(stage)

    def build_problem(
        self,
        ms: MentalState,
        stage: AnyGoal,
        name: str,
        *,
        anchors: Sequence[Anchor] = (),
        explore: ExploreSpec | None = None,
        distrust: frozenset[Atom] = frozenset(),
    ) -> BuiltProblem:
        return build_problem(
            ms,
            stage,
            name,
            anchors_cells=[x.ref for x in anchors if x.kind == CELL],
            anchor_receptacles=[x.ref for x in anchors if x.kind == RECEPTACLE],
            explore=explore,
            distrust=set(distrust),
        )

    def anchors(self, ms: MentalState, stage: AnyGoal, given_up: frozenset[str]) -> list[Anchor]:
        return rank_anchors(ms, stage, given_up, self.cfg.agent, self.exploration.anchor_types)

    def hiding_anchors(self, ms: MentalState, stage: AnyGoal, given_up: frozenset[str]) -> list[Anchor]:
        """Where an object could hide that would make a goal over every object of a class false (receptacles
        by ALFRED's placement rules, and the unseen floor): explored before the goal is believed."""
        return hiding_anchors(ms, stage, given_up, self.cfg.agent, self.exploration.anchor_types)

    def expand(self, step: Atom, bp: BuiltProblem, ms: MentalState) -> Iterator[Action]:
        return expand(step, bp, ms, self.scan)

    def check_effect(self, step: Atom, bp: BuiltProblem, ms: MentalState) -> MissedEffect | None:
        return check_effect(step, bp, ms)

    def action_failure_mode(self, action: Action | None) -> str:
        return "collision" if action is not None and action.name == "MoveAhead" else "interaction_failed"

    def on_refusal(
        self,
        ms: MentalState,
        stage: AnyGoal,
        refusal: SkillRefusal,
        bp: BuiltProblem,
        given_up: frozenset[str],
    ) -> RefusalAnswer:
        """What a skill lacked at a thing or place (a faucet not in view at its basin, a thing not found again, a
        place no known way reaches) as its surroundings: known free cells near it to go to and look around from."""
        name = refusal.about or ""
        where: tuple[float, float] | None = None
        b = bp.objects.get(name)
        if b is not None:
            where = b.seen_at or ((b.pose.cx * GRID, b.pose.cz * GRID) if b.pose is not None else None)
        elif name in bp.poses:
            where = (bp.poses[name].cx * GRID, bp.poses[name].cz * GRID)
        elif name in bp.cells:
            where = (bp.cells[name][0] * GRID, bp.cells[name][1] * GRID)
        if where is None or CELL not in self.exploration.anchor_types:
            return RefusalAnswer()
        return RefusalAnswer(anchors=tuple(surroundings(ms, where, given_up, self.cfg.agent.max_anchors)))

    def no_plan_mode(self, ms: MentalState, stage: AnyGoal) -> str:
        return "object_not_found" if missing_classes(ms, stage) else "no_plan"


def _known_move(ms: MentalState) -> bool:
    """Whether a known path leads from where the agent stands to a known free cell it has not stood on."""
    return any(c not in ms.graph.visited for c in ms.graph.distances_from(ms.pose))


def _step_out(ms: MentalState) -> Iterator[Probe]:
    """Seen through frames, a start whose every neighbouring cell the views took for an obstacle (a bed's box drawn
    over the edge of the next cell, seen from above at the floor horizon) knows no move, so no anchor is reachable
    and a goal over every object of a class was believed at once, with nothing explored. The agent stands on floor
    it can leave: try a step ahead in each heading until one succeeds (a refused step marks that move blocked and
    counts as a failure, as any refused move does), from where each step leads, until the spatial graph knows a way
    to a free cell not yet stood on."""
    for _ in range(2 * len(AHEAD)):
        if _known_move(ms):
            return
        before = pose_cell(ms.pose)
        yield Probe(Action("MoveAhead"), stop_on_failure=False)
        if pose_cell(ms.pose) == before:  # refused: the next heading
            yield Probe(Action("RotateRight"), stop_on_failure=False)
