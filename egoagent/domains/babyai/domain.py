"""The BabyAI ``Domain``: what the generic egocentric-planning loop needs to solve minigrid's BabyAI levels."""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from typing import Any

from egoagent.agent.domain import (
    NEEDS_FREE_CELL_NEAR,
    Anchor,
    ExplorationModel,
    GoalError,
    MissedEffect,
    OrderedGoal,
    Probe,
    RefusalAnswer,
    SkillRefusal,
)
from egoagent.config import REPO_ROOT
from egoagent.domains.babyai import anchors as anchor_rank
from egoagent.domains.babyai import skills
from egoagent.domains.babyai.api import Action, Observation
from egoagent.domains.babyai.mission import parse_mission
from egoagent.domains.babyai.problem import BuiltProblem, build_problem, remaining
from egoagent.domains.babyai.progress import Stage, candidates, replay, stages_of
from egoagent.domains.babyai.state import FORWARD, LEFT, RIGHT, MentalState
from egoagent.errors import UserError
from egoagent.planning.api import Atom, ExploreSpec

EXPLORATION = ExplorationModel(
    anchor_types=("location", "door", "box"),
    exploration_actions={"scout": "?s", "openDoor": "?d", "unlockDoor": "?d", "openBox": "?b"},
    irreversible_actions=(),
)


class BabyAIDomain:
    name = "babyai"
    pddl_path = REPO_ROOT / "pddl" / "babyai.pddl"

    def __init__(self, config: Any = None) -> None:
        agent = getattr(config, "agent", None)
        self.exploration = EXPLORATION.with_config(agent) if agent is not None else EXPLORATION
        self.max_anchors = int(getattr(agent, "max_anchors", 3)) if agent is not None else 3
        self.walk_steps = int(getattr(agent, "init_observation_steps", 0)) if agent is not None else 0

    def new_mental_state(self) -> MentalState:
        return MentalState()

    def goal(self, task: Any, obs: Observation, goal_text: str | None) -> OrderedGoal:
        text = goal_text or obs.mission
        try:
            mission = parse_mission(text)
        except UserError as e:
            if goal_text is not None:
                raise
            raise GoalError(str(e)) from None
        return OrderedGoal(stages=stages_of(mission), text=mission.text)

    def initial_actions(self, ms: MentalState, rng: random.Random) -> Iterator[Probe]:
        """The paper's random walk when ``agent.init_observation_steps`` asks for one; none by default (the first
        view already shows what lies ahead, and every turn counts as a step)."""
        for _ in range(self.walk_steps):
            options = [LEFT, RIGHT] + ([FORWARD] * 4 if ms.passable(ms.front) else [])
            yield Probe(Action(rng.choice(options)), stop_on_failure=False)

    def stage_holds(self, ms: MentalState, stage: Stage) -> bool:
        return replay(ms, stage.mission)[0] > stage.index

    def build_problem(
        self,
        ms: MentalState,
        stage: Stage,
        name: str,
        *,
        anchors: Sequence[Anchor] = (),
        explore: ExploreSpec | None = None,
        distrust: frozenset[Atom] = frozenset(),
    ) -> BuiltProblem:
        return build_problem(ms, stage, name, anchors=list(anchors), explore=explore, distrust=distrust)

    def anchors(self, ms: MentalState, stage: Stage, given_up: frozenset[str]) -> list[Anchor]:
        clauses = [c for st in stage.mission.stages for c in st]
        return anchor_rank.rank(ms, clauses, given_up, self.exploration.anchor_types, self.max_anchors)

    def expand(self, step: Atom, bp: BuiltProblem, ms: MentalState) -> Iterator[Action]:
        return skills.expand(step, bp, ms)

    def check_effect(self, step: Atom, bp: BuiltProblem, ms: MentalState) -> MissedEffect | None:
        return skills.check_effect(step, bp, ms)

    def action_failure_mode(self, action: Action | None) -> str:
        return "collision" if action is not None and action.index == FORWARD else "interaction_failed"

    def on_refusal(
        self, ms: MentalState, stage: Stage, refusal: SkillRefusal, bp: BuiltProblem, given_up: frozenset[str]
    ) -> RefusalAnswer:
        """What a skill lacked, as exploration near where it lacked it: near the thing it concerns (a cell next to
        it, a way to it), else near the agent (a free cell to put the held item down). With nothing left to
        explore there, a refused drop learns that the item may go where it cuts no known floor in two."""
        cell = ms.pos
        thing = bp.things.get(refusal.about or "")
        if thing is not None and thing.pos is not None:
            cell = thing.pos
        elif refusal.about in bp.spots:
            cell = bp.spots[refusal.about][0]
        found = anchor_rank.near(ms, given_up, self.exploration.anchor_types, self.max_anchors, cell)
        if found:
            return RefusalAnswer(anchors=tuple(found))
        if refusal.kind == NEEDS_FREE_CELL_NEAR and refusal.about is None and not ms.loose_drop:
            ms.loose_drop = True
            return RefusalAnswer(learned=True)
        return RefusalAnswer()

    def no_plan_mode(self, ms: MentalState, stage: Stage) -> str:
        for _k, c in remaining(ms, stage):
            for desc in (c.obj, c.fixed):
                if desc is not None and not candidates(ms, desc):
                    return "object_not_found"
        return "no_plan"


def make_domain(config: Any = None) -> BabyAIDomain:
    return BabyAIDomain(config)
