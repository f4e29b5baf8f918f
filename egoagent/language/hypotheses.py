"""Goal hypotheses: the parser's ranked readings of a description, revised by what the agent has perceived.

A description often leaves a class open ("the lamp": a DeskLamp or a FloorLamp; "the knife": a Knife or a
ButterKnife). The parser ranks its readings by score; an agent keeps them as hypotheses and, once it has looked
around, asks ``revise(perceived)`` with the classes it has *seen* (never the scene's object list). The belief
changes only when a class it needs has not been seen and another reading, every class of which has been seen, is
left, of the same task type (perception settles which thing a name means, not what is to be done with it): a
revision never moves to a reading that is no better backed by what was seen than the belief, and moves to one
whose class the text names only by another class's name (``Reading.said`` false: "the sofa" read as the armchair)
only once nothing is left to explore or after ``UNSAID_AFTER_STEPS`` steps. Each
revision is returned as an event (what was believed, what was seen, what changed) for the trace.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass, field
from typing import Any

from egoagent.language.parser import ParseResult, Reading
from egoagent.language.vocab import fits

# The parameters that name a class the agent must find in the world.
_ARGUMENTS = ("object_target", "object2_target", "mrecep_target", "parent_target", "toggle_target")
# A reading whose class the text names only by another class's name ("the sofa" for the armchair) is believed
# only once nothing is left to explore or after this many steps, twice the default language.revise_after_steps:
# the thing named may just not have come into view yet.
UNSAID_AFTER_STEPS = 400
# Receptacles that close: what they may hold can be out of sight until they are opened.
_CLOSING = ("Cabinet", "Drawer", "Fridge", "Microwave", "Safe", "Box")


def may_be_hidden(cls: str) -> bool:
    """Whether a thing of ``cls`` may lie out of sight in a closed receptacle (ALFRED's receptacle table): a cup
    may be in a cabinet, a floor lamp or a table never is."""
    return any(fits(cls, r) and cls != r for r in _CLOSING)


def needed_classes(reading: Reading) -> tuple[str, ...]:
    """The classes a reading's goal names (object, second object, movable receptacle, receptacle, lamp)."""
    p = reading.params
    return tuple(c for c in (getattr(p, k, None) for k in _ARGUMENTS) if c)


@dataclass(frozen=True)
class Revision:
    """One change of belief: from ``believed`` to ``revised``, because ``missing`` was not seen and ``seen``
    backs the new reading."""

    believed: Reading
    revised: Reading
    missing: tuple[str, ...]
    seen: tuple[str, ...]

    def to_event(self) -> dict[str, Any]:
        """The trace event: what was believed, what was seen, what changed."""
        before = self.believed.to_json()
        after = self.revised.to_json()
        changed = {
            k: [before["pddl_params"].get(k), v]
            for k, v in after["pddl_params"].items()
            if before["pddl_params"].get(k) != v
        }
        if before["task_type"] != after["task_type"]:
            changed["task_type"] = [before["task_type"], after["task_type"]]
        return {
            "event": "goal_revised",
            "believed": before,
            "revised": after,
            "not_seen": list(self.missing),
            "seen": list(self.seen),
            "changed": changed,
        }


@dataclass
class GoalHypotheses:
    """Ranked readings of one description; ``current`` is the one believed now."""

    readings: tuple[Reading, ...]
    index: int = 0
    revisions: list[Revision] = field(default_factory=list)

    @classmethod
    def from_parse(cls, parsed: ParseResult) -> GoalHypotheses:
        best = Reading(parsed.task_type, parsed.params, parsed.confidence)
        return cls((best, *(parsed.hypotheses or parsed.alternatives)))

    @classmethod
    def of(cls, readings: Sequence[Reading]) -> GoalHypotheses:
        if not readings:
            raise ValueError("goal hypotheses need at least one reading")
        return cls(tuple(readings))

    @property
    def current(self) -> Reading:
        return self.readings[self.index]

    def revise(
        self, perceived: Collection[str], exhausted: bool = True, steps: int | None = None
    ) -> Revision | None:
        """Move to the best-scored reading whose every class has been perceived, if the current one needs a class
        that has not been; None (no change) if the current one is backed, or no other reading is. Before the
        agent has run out of places to explore (``exhausted`` false), a class not seen counts as absent only if
        nothing closed may hide it (``may_be_hidden``): a lamp not seen after a look around is not there, a cup
        may still be in a cabinet."""
        seen = set(perceived)
        missing = tuple(c for c in needed_classes(self.current) if c not in seen)
        if not missing or (not exhausted and any(may_be_hidden(c) for c in missing)):
            return None
        for i, r in enumerate(self.readings):
            same_task = r.task_type == self.current.task_type
            if not r.said and not exhausted and (steps is None or steps < UNSAID_AFTER_STEPS):
                continue  # a class the text names only by another's name needs twice the looking
            if i != self.index and same_task and all(c in seen for c in needed_classes(r)):
                rev = Revision(self.current, r, missing, tuple(c for c in needed_classes(r)))
                self.index = i
                self.revisions.append(rev)
                return rev
        return None
