"""Goal revision for ALFRED: the description's readings kept as hypotheses and revised by what was perceived.

When the goal came from language (``language.revise_goal`` on), the episode keeps the parser's ranked readings
of the task's description (``egoagent.language.hypotheses``). Once nothing is left to explore, or the agent has
taken ``language.revise_after_steps`` steps, and the believed goal names a class the agent has never seen, the
goal moves to the best reading of the same task type whose every class it has seen. The classes are those of the mental state (what was perceived), never the scene's object list.
Each revision is an event for the trace: what was believed, what was seen, what changed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from egoagent.agent.domain import OrderedGoal
from egoagent.catalogue import UNIVERSAL_TASK_TYPES, alfred_goal
from egoagent.errors import UserError
from egoagent.formulas import read_goal

if TYPE_CHECKING:
    from egoagent.config import Config
    from egoagent.domains.alfred.mental_state import MentalState
    from egoagent.language.hypotheses import GoalHypotheses


class GoalRevision:
    """One episode's goal hypotheses and the revisions made to them."""

    def __init__(self, hypotheses: GoalHypotheses, after_steps: int) -> None:
        self.hypotheses = hypotheses
        self.after_steps = after_steps
        self.events: list[dict[str, Any]] = []

    @classmethod
    def for_task(cls, task: Any, goal_text: str | None, config: Config) -> GoalRevision | None:
        """The hypotheses of ``task``'s description, if revision is on and ``goal_text`` is its parser's top
        reading (a goal given some other way is never revised); None otherwise."""
        description = getattr(task, "description", "") or ""
        if not config.language.revise_goal or not goal_text or not description.strip():
            return None
        # the language model (torch) loads only here, when a description is read
        from egoagent.language.hypotheses import GoalHypotheses
        from egoagent.language.parser import load_parser

        try:
            parsed = load_parser(config.language).parse(description)
            top = alfred_goal(parsed.task_type, parsed.params).to_pddl()
            given = read_goal(goal_text).to_pddl()
        except (UserError, ValueError):
            return None
        if top != given or parsed.task_type in UNIVERSAL_TASK_TYPES:  # a universal reading is not revised
            return None
        return cls(GoalHypotheses.from_parse(parsed), config.language.revise_after_steps)

    def revise(self, ms: MentalState, exhausted: bool) -> tuple[OrderedGoal, dict[str, Any]] | None:
        """A new goal and its trace event, if the agent has looked long enough (``exhausted`` or enough steps) and
        what it perceived backs another reading better; else None."""
        if not exhausted and ms.step < self.after_steps:
            return None
        seen = {b.cls for b in ms.objects.values()}
        rev = self.hypotheses.revise(seen, exhausted, ms.step)
        if rev is None:
            return None
        text = alfred_goal(rev.revised.task_type, rev.revised.params).to_pddl()
        event = rev.to_event() | {"step": ms.step, "goal": text}
        self.events.append(event)
        return OrderedGoal((read_goal(text),), text), event
