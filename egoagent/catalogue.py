"""ALFRED's goal catalogue: its task types (and the paper's new ones), their parameters, and the goal of each.

The goal model itself (typed existential variables and conditions, PDDL reading and writing, evaluation) is
``egoagent.goals``; this module knows which goals ALFRED's tasks ask for. ``alfred_goal`` builds the goal of a task
type from ALFRED-style parameters (``pddl_params``); ``parse_structured_goal`` reads the command line's
``task_type:Object[:Receptacle...]``. It stands below everything that talks about ALFRED's tasks (the simulator,
language, the ALFRED domain, evaluation) and imports only the goal model.
"""

from __future__ import annotations

from egoagent.errors import UserError
from egoagent.formulas import And, Atom, FormulaGoal, Imply, Not, Quantified
from egoagent.goals import Condition, Goal, Var
from egoagent.task_params import TaskParams  # the one model of a task's parameters, kept importable here

ALFRED_TASK_TYPES: tuple[str, ...] = (
    "pick_and_place_simple",
    "pick_two_obj_and_place",
    "look_at_obj_in_light",
    "pick_clean_then_place_in_recep",
    "pick_heat_then_place_in_recep",
    "pick_cool_then_place_in_recep",
    "pick_and_place_with_movable_recep",
)
# The paper's five new task types (its Table "New tasks"), named in ALFRED's style.
NEW_TASK_TYPES: tuple[str, ...] = (
    "pick_two_diff_obj_and_place",
    "pick_clean_and_heat_then_place_in_recep",
    "pick_clean_and_cool_then_place_in_recep",
    "pick_heat_and_cool_then_place_in_recep",
    "pick_and_place_in_drawer",
)
# Goals over every object of a class (issue 28): no ALFRED agent handles them. Each is a ``FormulaGoal``.
UNIVERSAL_TASK_TYPES: tuple[str, ...] = (
    "put_all_in_recep",  # every <object> in/on a <parent>
    "put_all_two_in_recep",  # every <object> and every <object2> in/on a <parent>
    "heat_all",  # every <object> heated
    "cool_all",  # every <object> cooled
    "clean_all",  # every <object> cleaned
    "close_all_recep",  # every <parent> (an openable receptacle) closed
    "turn_off_all",  # every <toggle> off
    "remove_all_from_recep",  # no <object> in/on a <parent> (nor in the hand: each put somewhere else)
)
TASK_TYPES: tuple[str, ...] = (
    ALFRED_TASK_TYPES + NEW_TASK_TYPES
)  # the types of ALFRED's shape (one goal object)

# Which parameters each task type needs (besides object_sliced, which every type but the lamp one accepts).
REQUIRED_PARAMS: dict[str, tuple[str, ...]] = {
    "pick_and_place_simple": ("object_target", "parent_target"),
    "pick_two_obj_and_place": ("object_target", "parent_target"),
    "look_at_obj_in_light": ("object_target", "toggle_target"),
    "pick_clean_then_place_in_recep": ("object_target", "parent_target"),
    "pick_heat_then_place_in_recep": ("object_target", "parent_target"),
    "pick_cool_then_place_in_recep": ("object_target", "parent_target"),
    "pick_and_place_with_movable_recep": ("object_target", "mrecep_target", "parent_target"),
    "pick_two_diff_obj_and_place": ("object_target", "object2_target", "parent_target"),
    "pick_clean_and_heat_then_place_in_recep": ("object_target", "parent_target"),
    "pick_clean_and_cool_then_place_in_recep": ("object_target", "parent_target"),
    "pick_heat_and_cool_then_place_in_recep": ("object_target", "parent_target"),
    "pick_and_place_in_drawer": ("object_target",),
    "put_all_in_recep": ("object_target", "parent_target"),
    "put_all_two_in_recep": ("object_target", "object2_target", "parent_target"),
    "heat_all": ("object_target",),
    "cool_all": ("object_target",),
    "clean_all": ("object_target",),
    "close_all_recep": ("parent_target",),
    "turn_off_all": ("toggle_target",),
    "remove_all_from_recep": ("object_target", "parent_target"),
}
UNIVERSAL_STATES: dict[str, str] = {"heat_all": "isHeated", "cool_all": "isCooled", "clean_all": "isCleaned"}

# The state changes each task type asks of its object, and the appliance ALFRED makes each one with.
STATE_CONDITIONS: dict[str, tuple[str, ...]] = {
    "pick_clean_then_place_in_recep": ("isCleaned",),
    "pick_heat_then_place_in_recep": ("isHeated",),
    "pick_cool_then_place_in_recep": ("isCooled",),
    "pick_clean_and_heat_then_place_in_recep": ("isCleaned", "isHeated"),
    "pick_clean_and_cool_then_place_in_recep": ("isCleaned", "isCooled"),
    "pick_heat_and_cool_then_place_in_recep": ("isHeated", "isCooled"),
}
APPLIANCE: dict[str, str] = {"isCleaned": "SinkBasin", "isHeated": "Microwave", "isCooled": "Fridge"}


def alfred_goal(task_type: str, p: TaskParams) -> Goal | FormulaGoal:
    """The goal of an ALFRED (or new) task type with its parameters, as ALFRED's goal conditions define it."""
    if task_type not in REQUIRED_PARAMS:
        raise UserError(
            f"unknown task type {task_type!r}",
            f"choose one of {', '.join(TASK_TYPES + UNIVERSAL_TASK_TYPES)}",
        )
    missing = [k for k in REQUIRED_PARAMS[task_type] if not getattr(p, k)]
    if missing:
        raise UserError(f"task type {task_type} needs {', '.join(missing)}")
    if task_type in UNIVERSAL_TASK_TYPES:
        return universal_goal(task_type, p)
    o = Var("o", "obj", p.object_target or "")
    sliced = (Condition("isSliced", ("o",)),) if p.object_sliced else ()
    place = Var("r", "receptacle", p.parent_target or "")
    put = Condition("inReceptacle", ("o", "r"))
    state = STATE_CONDITIONS
    if task_type == "pick_and_place_simple":
        return Goal((o, place), sliced + (put,))
    if task_type in state:
        return Goal((o, place), sliced + tuple(Condition(s, ("o",)) for s in state[task_type]) + (put,))
    if task_type == "pick_two_obj_and_place":
        o2 = Var("o2", "obj", o.type)
        sliced2 = sliced + ((Condition("isSliced", ("o2",)),) if p.object_sliced else ())
        return Goal((o, o2, place), sliced2 + (put, Condition("inReceptacle", ("o2", "r"))), (("o", "o2"),))
    if task_type == "pick_two_diff_obj_and_place":
        o2 = Var("o2", "obj", p.object2_target or "")
        return Goal((o, o2, place), sliced + (put, Condition("inReceptacle", ("o2", "r"))), (("o", "o2"),))
    if task_type == "look_at_obj_in_light":
        lamp = Var("lamp", "obj", p.toggle_target or "")
        return Goal(
            (o, lamp),
            (Condition("holds", ("o",)), Condition("isToggled", ("lamp",)), Condition("near", ("lamp",))),
        )
    if task_type == "pick_and_place_with_movable_recep":
        m = Var("m", "obj", p.mrecep_target or "")
        return Goal(
            (o, m, place),
            sliced + (Condition("inReceptacleObject", ("o", "m")), Condition("inReceptacle", ("m", "r"))),
        )
    if task_type == "pick_and_place_in_drawer":
        drawer = Var("r", "receptacle", p.parent_target or "Drawer")
        return Goal((o, drawer), sliced + (put,))
    raise AssertionError(task_type)  # pragma: no cover - REQUIRED_PARAMS covers every type


def universal_goal(task_type: str, p: TaskParams) -> FormulaGoal:
    """The goal of a universal task type: a ``forall`` over every object of the class, guarded by its type."""

    def every(var: str, cls: str, body: object, kind: str = "obj") -> Quantified:
        pred = "objectType" if kind == "obj" else "receptacleType"
        return Quantified("forall", ((var, kind),), Imply(Atom(pred, (var, cls)), body))  # type: ignore[arg-type]

    def inside(var: str, recep: str) -> Quantified:
        return Quantified(
            "exists",
            (("r", "receptacle"),),
            And((Atom("receptacleType", ("r", recep)), Atom("inReceptacle", (var, "r")))),
        )

    o, r = p.object_target or "", p.parent_target or ""
    if task_type == "put_all_in_recep":
        return FormulaGoal(every("o", o, inside("o", r)))
    if task_type == "put_all_two_in_recep":
        o2 = p.object2_target or ""
        return FormulaGoal(And((every("o", o, inside("o", r)), every("o2", o2, inside("o2", r)))))
    if task_type in UNIVERSAL_STATES:
        return FormulaGoal(every("o", o, Atom(UNIVERSAL_STATES[task_type], ("o",))))
    if task_type == "close_all_recep":
        return FormulaGoal(every("r", r, Not(Atom("isOpen", ("r",))), "receptacle"))
    if task_type == "turn_off_all":
        return FormulaGoal(every("o", p.toggle_target or "", Not(Atom("isToggled", ("o",)))))
    if task_type == "remove_all_from_recep":
        # put somewhere else, not just picked up: a goal that the hand alone could keep true would be broken again by
        # the first exploration that frees the hand to open something (put back where it came from)
        return FormulaGoal(every("o", o, And((Not(inside("o", r)), Not(Atom("holds", ("o",)))))))
    raise AssertionError(task_type)  # pragma: no cover - UNIVERSAL_TASK_TYPES lists every one


def parse_structured_goal(text: str) -> tuple[str, TaskParams]:
    """Read ``task_type:Object[:Receptacle[:...]]`` as used on the command line.

    The fields after the task type are, in order, the ones ``REQUIRED_PARAMS`` lists for it; a trailing ``:sliced``
    sets ``object_sliced``. Example: ``pick_heat_then_place_in_recep:Potato:DiningTable``.
    """
    parts = [s.strip() for s in text.split(":")]
    task_type, fields = parts[0], parts[1:]
    if task_type not in REQUIRED_PARAMS:
        raise UserError(
            f"unknown task type {task_type!r}",
            f"choose one of {', '.join(TASK_TYPES + UNIVERSAL_TASK_TYPES)}",
        )
    sliced = bool(fields) and fields[-1].lower() == "sliced"
    if sliced:
        fields = fields[:-1]
    names = REQUIRED_PARAMS[task_type]
    if len(fields) != len(names):
        raise UserError(
            f"{task_type} takes {len(names)} argument(s) ({', '.join(names)}), got {len(fields)}",
            f"write {task_type}:{':'.join('<' + n + '>' for n in names)}[:sliced]",
        )
    return task_type, TaskParams(object_sliced=sliced, **dict(zip(names, fields, strict=True)))
