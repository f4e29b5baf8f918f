"""egoagent: egocentric planning for embodied agents (Liu, Palacios, Muise; NeurIPS 2023).

The Python API (``__all__``; each name is imported when first used, so ``import egoagent`` stays cheap)::

    import egoagent

    config = egoagent.load_config(overrides=["planner.name=fast-downward"])
    task = egoagent.make_task("pick_heat_then_place_in_recep:Potato:CounterTop", scene="FloorPlan1", seed=1)
    trace = egoagent.run_episode(task, config)
    print(trace["result"]["success"], trace["result"]["path_length"])

- ``load_config(path=None, overrides=None)``: the configuration (``configs/default.yaml``, or ``path``, then each
  ``"key=value"`` override), a ``Config``.
- ``make_task(text, scene=None, seed=0, config=None)``: a task from anything ``egoagent run --task`` accepts.
- ``run_episode(task, config, *, goal_text=None, env=None, listener=None)``: one episode; its ``Trace``.
- ``make(env_id, config=None)``: an environment by registered id (``"alfred"``, ``"babyai"``).
- ``TaskSpec`` (an ALFRED task), ``Trace`` (the trace's type, ``egoagent/schemas/trace.schema.json``),
  ``Config``, ``UserError`` (bad input: its message names the problem and the fix).

Packages, one concern each; data flows one way through them
(environment -> perception -> mental state -> PDDL -> planner -> plan -> skills -> actions -> environment):
  sim/         the household simulator (ALFRED floor plans and rules) and its Environment API
  perception/  what the agent sees: oracle lists, or detections from rendered or learned frames, tracked
  planning/    the PDDL domain, problem writing with tarski, dispatch to planners through unified-planning
  agent/       the generic Iterative Exploration Replanning loop and the Environment/Domain protocols it sees
  domains/     one package per world (alfred/, babyai/): its mental state, problems, anchors and skills
  language/    free-form task description -> goal
  evaluation/  suites, ALFRED's metrics, batch runs and reports
  bench/       benchmarks (python -m egoagent.bench.<name>)
  cli/         the `egoagent` command
and the modules: envs (environments by id), registry (the registry mechanism), config, tasks (a task from what
a user types), goals, gym (Gymnasium registration), errors, processes.
"""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

__all__ = [
    "Config",
    "TaskSpec",
    "Trace",
    "UserError",
    "__version__",
    "load_config",
    "make",
    "make_task",
    "run_episode",
]

if TYPE_CHECKING:
    from egoagent.agent.domain import Environment
    from egoagent.agent.episode import run_episode
    from egoagent.agent.trace import Trace
    from egoagent.config import Config, load_config
    from egoagent.errors import UserError
    from egoagent.sim.api import TaskSpec
    from egoagent.tasks import make_task

# public name -> the module it lives in (imported on first use)
_LAZY = {
    "Config": "egoagent.config",
    "load_config": "egoagent.config",
    "make_task": "egoagent.tasks",
    "run_episode": "egoagent.agent.episode",
    "TaskSpec": "egoagent.sim.api",
    "Trace": "egoagent.agent.trace",
    "UserError": "egoagent.errors",
}


def make(env_id: str, config: Config | None = None) -> Environment:
    """A new environment of the registered id ``env_id`` (``egoagent.envs``: "alfred", "babyai"), built from
    ``config`` (default: ``load_config()``; its ``env.name`` is set to ``env_id``, so the perception mode is
    checked against what the environment supports). It implements ``egoagent.agent.domain.Environment``:
    ``reset(task) -> (observation, feedback)``, ``step(action)``, ``diagnose``, ``record``; ``.unwrapped`` is
    ALFRED's simulator under its wrappers. ``UserError`` for an unknown id."""
    from egoagent import envs
    from egoagent.config import load_config

    envs.spec(env_id)  # an unknown id: one line naming the known ones
    if config is None:
        config = load_config(overrides=[f"env.name={env_id}"])
    elif config.env.name != env_id:
        config = config.model_copy(update={"env": envs.EnvConfig(name=env_id)})
    envs.check_perception(env_id, config.agent.perception)
    return envs.make_env(env_id, config)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'egoagent' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))


if "gymnasium" in sys.modules:  # already paid for: register egoagent/Household-v0 with it (egoagent.gym)
    import egoagent.gym  # noqa: F401
