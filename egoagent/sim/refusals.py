"""The kinds of refusal: what a refused action tells an agent that sees only through its camera.

The simulator explains a refusal in AI2-THOR's words, with ids and class names (``Apple cannot be placed in Cabinet
(Cabinet|+00.20|+02.02|-02.00)``). In the frame modes (``gt-frames``, ``learned``) the agent is told only the
refusal's kind, one of ``Refusal``, never an id or a class; the trace keeps the simulator's words beside it
(``sim_error``). ``kind_of`` maps every message the simulator (``egoagent.sim.world``, ``egoagent.sim.env``) and the
fault injector (``egoagent.sim.faults``) write to its kind; a message it does not know is ``REFUSED``.

=================== ===========================================================================================
kind                when
=================== ===========================================================================================
blocked             a MoveAhead into a cell the agent cannot stand in (a wall, furniture, a collision)
horizon_limit       a LookUp/LookDown past the camera's limits
bad_interact_mask   no thing that allows interaction under the mask (empty, only structure or the held thing)
no_target           an interaction with neither a target nor a mask
invalid_target      an id that names nothing
not_visible         the target is not visible (too few of its pixels, or enclosed)
out_of_reach        the target (the top of the mask's ranking) is beyond the visibility distance
target_held         the target is the thing the agent holds
hands_full          a pick-up while holding something
hands_empty         a put with nothing held
not_pickupable      the target cannot be picked up
not_a_receptacle    a put into a thing that holds nothing
cannot_place_there  the held thing does not go in the target (or the target is being carried)
closed              a put into a closed receptacle
not_openable        an open/close of a thing that does not open
already_open        an open of an open thing
already_closed      a close of a closed thing
not_toggleable      a toggle of a thing that does not switch
already_on          a toggle on of a thing that is on
already_off         a toggle off of a thing that is off
not_sliceable       a slice of a thing that cannot be sliced
needs_knife         a slice without a knife in hand
already_sliced      a slice of a sliced thing
obstructed          the action was right but did not take (an injected fault: a door obstructed, no room)
episode_over        the episode's limits are reached
refused             any other refusal
=================== ===========================================================================================
"""

from __future__ import annotations

import re
from enum import StrEnum


class Refusal(StrEnum):
    """A refusal's kind (see the module docstring); its value is what the agent is told."""

    BLOCKED = "blocked"
    HORIZON_LIMIT = "horizon_limit"
    BAD_INTERACT_MASK = "bad_interact_mask"
    NO_TARGET = "no_target"
    INVALID_TARGET = "invalid_target"
    NOT_VISIBLE = "not_visible"
    OUT_OF_REACH = "out_of_reach"
    TARGET_HELD = "target_held"
    HANDS_FULL = "hands_full"
    HANDS_EMPTY = "hands_empty"
    NOT_PICKUPABLE = "not_pickupable"
    NOT_A_RECEPTACLE = "not_a_receptacle"
    CANNOT_PLACE_THERE = "cannot_place_there"
    CLOSED = "closed"
    NOT_OPENABLE = "not_openable"
    ALREADY_OPEN = "already_open"
    ALREADY_CLOSED = "already_closed"
    NOT_TOGGLEABLE = "not_toggleable"
    ALREADY_ON = "already_on"
    ALREADY_OFF = "already_off"
    NOT_SLICEABLE = "not_sliceable"
    NEEDS_KNIFE = "needs_knife"
    ALREADY_SLICED = "already_sliced"
    OBSTRUCTED = "obstructed"
    EPISODE_OVER = "episode_over"
    REFUSED = "refused"


# the simulator's messages, matched in order (the first pattern that matches names the kind)
_PATTERNS: tuple[tuple[str, Refusal], ...] = (
    (r"path is blocked", Refusal.BLOCKED),
    (r"camera horizon is limited", Refusal.HORIZON_LIMIT),
    (r"Bad interact mask", Refusal.BAD_INTERACT_MASK),
    (r"needs a target object", Refusal.NO_TARGET),
    (r"Object ID appears to be invalid", Refusal.INVALID_TARGET),
    (r"is beyond reach", Refusal.OUT_OF_REACH),
    (r"is not visible", Refusal.NOT_VISIBLE),
    (r"is held by the agent", Refusal.TARGET_HELD),
    (r"already holding an object", Refusal.HANDS_FULL),
    (r"not holding any object", Refusal.HANDS_EMPTY),
    (r"is not pickupable", Refusal.NOT_PICKUPABLE),
    (r"is not a receptacle", Refusal.NOT_A_RECEPTACLE),
    (r"cannot be placed in|which the agent is carrying", Refusal.CANNOT_PLACE_THERE),
    (r"is closed", Refusal.CLOSED),
    (r"is not openable", Refusal.NOT_OPENABLE),
    (r"is already open", Refusal.ALREADY_OPEN),
    (r"is already closed", Refusal.ALREADY_CLOSED),
    (r"is not toggleable", Refusal.NOT_TOGGLEABLE),
    (r"is already on", Refusal.ALREADY_ON),
    (r"is already off", Refusal.ALREADY_OFF),
    (r"is not sliceable", Refusal.NOT_SLICEABLE),
    (r"holding a knife", Refusal.NEEDS_KNIFE),
    (r"is already sliced", Refusal.ALREADY_SLICED),
    (
        r"is not interactable: another object|No valid positions to place|failed to (open|close)|could not be",
        Refusal.OBSTRUCTED,
    ),
    (r"the episode is over", Refusal.EPISODE_OVER),
)
_COMPILED = tuple((re.compile(p), k) for p, k in _PATTERNS)

# kinds that say the thing under the mask cannot do what the action needs: it is not what the agent took it for
REFUTING: frozenset[Refusal] = frozenset(
    {
        Refusal.NOT_PICKUPABLE,
        Refusal.NOT_OPENABLE,
        Refusal.NOT_TOGGLEABLE,
        Refusal.NOT_SLICEABLE,
        Refusal.NOT_A_RECEPTACLE,
    }
)


def kind_of(message: str) -> Refusal:
    """The kind of a refusal from the simulator's message (``REFUSED`` for one not in the table)."""
    for pattern, kind in _COMPILED:
        if pattern.search(message):
            return kind
    return Refusal.REFUSED


def told(message: str) -> str:
    """What an agent in a frame mode is told of a refusal: its kind's name ("" for no refusal)."""
    return kind_of(message).value if message else ""
