"""A task from what a user types: the one reader behind ``egoagent run --task`` and ``egoagent.make_task``.

``make_task(text, scene, seed, config)`` accepts, for ALFRED (``env.name=alfred``, the default): a task JSON file
(``task.json``), a suite episode (``smoke/3``), a structured goal (``type:Object:Receptacle[:sliced]``, e.g.
``pick_heat_then_place_in_recep:Potato:CounterTop``), a PDDL goal (``(exists ...)``, on ``scene``), or an English
description, which the language module reads into a goal: the task returned carries that goal (its ``goal`` is
the parsed one, its ``description`` the text), so ``run_episode(task, config)`` runs what was read. For another
environment the text names its task (a BabyAI level, ``BabyAI-BossLevel-v0``) and the environment states the goal.

The cheap checks come first: the scene is checked before a description is read, and the language model loads
only when a description must be read.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from egoagent.errors import UserError

if TYPE_CHECKING:
    from egoagent.config import Config


def make_task(
    text: str,
    scene: str | None = None,
    seed: int = 0,
    config: Config | None = None,
    *,
    unsure: Callable[[str], None] | None = None,
) -> Any:
    """The task ``text`` stands for (see the module docstring): an ``egoagent.sim.api.TaskSpec`` for ALFRED, the
    environment's own task type otherwise. ``scene``: the floor plan (default: the first one that holds the
    task's classes); ``seed``: the placement seed; ``config``: the configuration (default: ``load_config()``),
    whose ``env.name`` says which environment's task this is and whose ``language`` section reads descriptions.
    ``unsure(message)`` is told when a description is read with low confidence (default: a ``UserWarning``).
    Bad input raises ``UserError``."""
    if config is None:
        from egoagent.config import load_config

        config = load_config()
    if config.env.name != "alfred":
        return _env_task(text, seed, config)
    return _alfred_task(text, scene, seed, config, unsure or _warn)


def _warn(message: str) -> None:
    import warnings

    warnings.warn(message, UserWarning, stacklevel=4)


def _env_task(text: str, seed: int, config: Config) -> Any:
    """Another environment's task: the text names it (a level), the environment makes it (and its goal)."""
    from egoagent import envs
    from egoagent.evaluation.episodes import EpisodeSpec

    name = text.strip()
    env = config.env.name
    episode = EpisodeSpec(episode_id=f"{env}/{name}/{seed}", task_id=name, env=env, task_type=name, seed=seed)
    return envs.make_task(episode)


def check_scene(scene: str) -> str:
    """The floor plan's canonical name (``FloorPlan1``), or the one-line ``UserError`` of an unknown one."""
    from egoagent.sim.scenes import load_scene

    return load_scene(scene).name


def _alfred_task(
    text: str, scene: str | None, seed: int, config: Config, unsure: Callable[[str], None]
) -> Any:
    from egoagent.catalogue import REQUIRED_PARAMS, parse_structured_goal
    from egoagent.sim import tasks
    from egoagent.sim.api import TaskSpec

    text = text.strip()
    if not text:
        raise UserError(
            "--task is empty", "give a description, a structured goal, a suite id or a task JSON file"
        )
    p = Path(text)
    if text.endswith(".json"):
        if not p.exists():
            raise UserError(f"task file {p} does not exist")
        if not p.is_file():
            raise UserError(f"task file {p} is not a file")
        try:
            task = TaskSpec.model_validate_json(p.read_bytes())
        except ValueError as e:
            first = str(e).splitlines()[:3]
            raise UserError(f"task file {p} is not a valid task: {' '.join(first)}") from None
        from egoagent.sim.placement import check_world
        from egoagent.sim.scenes import load_scene as load_floor_plan

        try:  # the placement too, before the simulator builds a world on it
            check_world(
                task.world, task.floor_plan, [r.id for r in load_floor_plan(task.floor_plan).receptacles]
            )
        except UserError as e:
            raise UserError(f"task file {p}: {e.problem}", e.fix) from None
        return task
    m = re.fullmatch(r"([a-z_]+)/(\d+)", text)
    if m and len(m.group(2)) > 9:
        raise UserError(
            f"suite episode number {m.group(2)[:20]}... is too large", "`egoagent suites list` counts them"
        )
    if m:
        from egoagent.evaluation.suites import get_task

        return get_task(m.group(1), int(m.group(2)))
    head = text.split(":", 1)[0]
    if ":" in text and head in REQUIRED_PARAMS:
        task_type, params = parse_structured_goal(text)
        return tasks.task_from_params(scene or default_floor_plan(task_type, params), task_type, params, seed)
    if text.startswith("("):
        if not scene:
            raise UserError("a PDDL goal needs --scene", "add e.g. --scene FloorPlan1")
        return tasks.task_from_goal(scene, text, seed)
    # A description: everything that can be checked without reading it is checked first (the scene, and that
    # the text is a description the parser can read at all), since reading loads the language model.
    if scene is not None:
        check_scene(scene)
    from egoagent.language.precheck import check_readable

    check_readable(text)
    from egoagent.language.parser import load_parser

    parsed = load_parser(config.language).parse(text)
    if parsed.confidence < config.language.min_confidence:
        alts = "; ".join(f"{a.task_type} ({a.confidence:.2f})" for a in parsed.alternatives[:3])
        unsure(f"unsure how to read the task (confidence {parsed.confidence:.2f}); alternatives: {alts}")
    floor_plan = scene or default_floor_plan(parsed.task_type, parsed.params)
    task = tasks.task_from_params(floor_plan, parsed.task_type, parsed.params, seed)
    return task.model_copy(update={"description": text})


def default_floor_plan(task_type: str, params: Any) -> str:
    """The first floor plan (in ALFRED's order) whose room allows the task type and that holds its classes."""
    from egoagent.catalogue import alfred_goal
    from egoagent.sim import vocab
    from egoagent.sim.scenes import list_scenes, load_scene

    goal = alfred_goal(task_type, params)
    rooms = vocab.ALL_GOALS_VALID.get(task_type, frozenset(vocab.ROOM_TYPES))
    for name in list_scenes():
        scene = load_scene(name)
        if scene.room in rooms and goal.types <= (scene.object_classes | scene.receptacle_classes()):
            return name
    raise UserError(
        f"no floor plan holds every class of {task_type} ({', '.join(sorted(goal.types))})",
        "name a scene with --scene",
    )
