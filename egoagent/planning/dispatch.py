"""Plan for a ProblemSpec with the planner named in the config, through unified-planning: the agent's one entry point.

``plan(spec, config)`` builds the problem (Algorithm 1's exploration problem when ``spec.explore`` is set), writes it
with tarski, solves it with the engine the name selects, validates the plan against domain and problem, and returns
a ``PlanningCall``. Every name goes through one of the project's UP engines (``engines.py``), which hand the text
to the planner process: ``fast-downward`` and ``pyperplan`` to those planners; any other installed UP
OneshotPlanner, or a name written ``up:NAME``, to UP's own path (``up_path.py``: read the PDDL with UP, compile it
to the engine's supported kind, solve, map the plan back), so that the call's timeout bounds all of it.
"""

from __future__ import annotations

import itertools
import time
from pathlib import Path
from typing import Any, Literal

from unified_planning.engines import PlanGenerationResultStatus as UPStatus
from unified_planning.shortcuts import OneshotPlanner

from egoagent.errors import UserError
from egoagent.planning import engines
from egoagent.planning.api import Atom, PlanningCall, ProblemSpec, Status
from egoagent.planning.config import PlannerConfig
from egoagent.planning.explore import ExploreCopy, explore_problem, explore_task, map_back
from egoagent.planning.ground import check_goal, is_conjunctive
from egoagent.planning.pddl import Domain, load_domain, parse_sexpr
from egoagent.planning.planners import PLANNERS
from egoagent.planning.prune import prune as prune_problem
from egoagent.planning.strips import NotStrips, is_goal_step, to_strips
from egoagent.planning.validate import prepare as prepare_validation
from egoagent.planning.validate import validate_plan
from egoagent.planning.write import domain_text, with_goal_requirements, write_pddl

# The domain file of callers that name none (``egoagent plan`` tools, benches); the agent passes its domain's own
# (``Domain.pddl_path``). Found beside the package, so the planning layer does not load the configuration.
DEFAULT_DOMAIN = Path(__file__).resolve().parents[2] / "pddl" / "alfred.pddl"
# Planner names resolve through ``planners.PLANNERS``: the project's names (fast-downward, pyperplan, blind-bfs)
# and, behind them, UP's installed engines (``up:NAME``).
_calls = itertools.count(1)

engines.register()


def installed_planners() -> list[str]:
    """Every name ``plan`` accepts: the project's planners, then UP's installed OneshotPlanner engines."""
    return PLANNERS.available()


def resolve(name: str) -> tuple[str, str, bool]:
    """``(path, engine, strips)``: path "text" or "up"; ``UserError`` listing the planners for an unknown name."""
    s = PLANNERS.spec(name)
    return s.path, s.engine if s.path == "text" else s.params["engine"], s.strips


def _save_dir(config: PlannerConfig, name: str) -> Path | None:
    if not config.save_pddl_dir:
        return None
    root = Path(config.save_pddl_dir)
    while True:
        d = root / f"call-{next(_calls):04d}-{name}"
        if not d.exists():
            d.mkdir(parents=True)
            return d


def plan(
    spec: ProblemSpec,
    config: PlannerConfig,
    *,
    domain: Path | str = DEFAULT_DOMAIN,
    mode: Literal["solve", "explore"] = "solve",
    prune: bool = True,
) -> PlanningCall:
    """Solve ``spec`` (or its exploration problem) with ``config.name``; every outcome is a ``PlanningCall``.

    ``prune`` drops objects that cannot matter to the goal first (``prune.py``); the plan is validated against
    the problem as given.
    """
    path, engine, strips = resolve(config.name)
    dom = load_domain(domain)
    explore = spec.explore is not None or mode == "explore"
    call = PlanningCall(planner=config.name, status="error", mode="explore" if explore else "solve")
    if explore and spec.explore is None:
        call.reason = "mode 'explore' needs spec.explore (anchors and exploration actions)"
        return call
    t0 = time.perf_counter()
    work = _save_dir(config, spec.name)  # None: the text engines use their scratch directory
    try:
        _solve(call, spec, dom, config, path, engine, strips, work, t0, prune)
    except (UserError, NotStrips, ValueError) as e:
        call.status, call.reason = "error", f"bad problem: {e}"
    except Exception as e:  # noqa: BLE001 - a planner crash is a status, never the end of an episode
        call.status, call.reason = "error", f"{type(e).__name__}: {e}"
    call.pddl_dir = str(work) if work else None
    call.times["total"] = time.perf_counter() - t0
    return call


def _solve(
    call: PlanningCall,
    spec: ProblemSpec,
    dom: Domain,
    config: PlannerConfig,
    path: str,
    engine: str,
    strips: bool,
    work: Path | None,
    t0: float,
    prune: bool,
) -> None:
    copies: dict[str, ExploreCopy] = {}
    if spec.explore is None and not is_conjunctive(parse_sexpr(spec.goal)):
        check_goal(dom, spec.objects, spec.goal)  # a quantified goal's one-line error, for every planner
    pruned = prune_problem(dom, spec) if prune else spec
    task_dom, task = dom, pruned
    if spec.explore is not None:
        task_dom, task, copies = explore_problem(dom, pruned)
    ahead = _Ahead(task_dom, spec, config.validate_plans)
    out_dom, objects, init, goal = task_dom, task.objects, task.init, task.goal
    if strips:
        out_dom, objects, init, goal = to_strips(task_dom, task.objects, task.init, task.goal)  # type: ignore[assignment]
    t1 = time.perf_counter()
    reuse = out_dom is dom
    dom_text, prob_text = write_pddl(out_dom, task.name, objects, init, goal, with_domain=not reuse, base=dom)
    if reuse:
        dom_text = with_goal_requirements(domain_text(dom), dom, goal)
    t2 = time.perf_counter()
    call.times.update(build=t1 - t0, write=t2 - t1)
    call.problem_size = {
        "objects": len(task.objects),
        "init_atoms": len(task.init),
        "actions": len(task_dom.actions),
        "objects_given": len(spec.objects),
    }
    timeout = max(0.001, config.timeout_s - (t2 - t0))
    problem = engines.PddlText(dom_text, prob_text, out_dom, objects, task.name)
    problem.work_dir = str(work) if work else None
    problem.while_waiting = ahead.prepare
    params = (PLANNERS.spec(config.name).params or None) if path == "text" else {"engine": engine}
    with OneshotPlanner(name=engine if path == "text" else engines.UP_ENGINE, params=params) as planner:
        res = planner.solve(problem, timeout=timeout)
    raw = _steps(res)
    m = res.metrics or {}
    call.times["translate"] = float(m.get("translate_time", 0.0))
    call.times["search"] = float(m.get("search_time", 0.0))
    if "planner_time" in m:
        call.planner_time = float(m["planner_time"])
    if "operators" in m:
        call.problem_size["ground_actions"] = int(m["operators"])
    _finish(call, res, raw, task_dom, ahead, copies, config, strips)


class _Ahead:
    """What a call can prepare while the planner runs: the whole problem its plan is validated against.

    That is the problem as given (unpruned); for exploration, over the pruned problem's exploration domain, which
    has the same ExploreAct copies since pruning keeps every anchor. ``prepare`` runs while the planner server
    works; what it has not built (another path, or a failure) is built when needed.
    """

    def __init__(self, task_dom: Domain, spec: ProblemSpec, validate: bool) -> None:
        self.task_dom, self.spec, self.validate = task_dom, spec, validate
        self._whole: ProblemSpec | None = None
        self.start: Any = None  # the validator's starting point for the whole problem

    @property
    def whole(self) -> ProblemSpec:
        if self._whole is None:
            spec = self.spec
            self._whole = explore_task(self.task_dom, spec) if spec.explore is not None else spec
        return self._whole

    def prepare(self) -> None:
        try:
            whole = self.whole
            if self.validate:
                self.start = prepare_validation(self.task_dom, whole.objects, whole.init)
        except Exception:  # noqa: BLE001 - built again, and reported, when it is needed
            self._whole = self.start = None


def _finish(
    call: PlanningCall,
    res: Any,
    raw: list[Atom] | None,
    task_dom: Domain,
    ahead: _Ahead,
    copies: dict[str, ExploreCopy],
    config: PlannerConfig,
    strips: bool,
) -> None:
    status: Status = _STATUS.get(res.status, "error")
    if status != "solved" or raw is None:
        call.status = status
        call.reason = _reason(res)
        return
    if strips:
        raw = [s for s in raw if not is_goal_step(s[0])]
    task = ahead.whole
    names = {o.lower(): o for o in {**task_dom.constants, **task.objects}}
    steps = []
    for s in raw:
        a = task_dom.action(s[0])
        steps.append((a.name if a else s[0], *[names.get(x.lower(), x) for x in s[1:]]))
    if config.validate_plans:
        tv = time.perf_counter()
        ok, why = validate_plan(task_dom, task.objects, task.init, task.goal, steps, ahead.start)
        call.times["validate"] = time.perf_counter() - tv
        if not ok:
            call.status, call.reason = "error", f"plan failed validation: {why}"
            call.plan = [map_back(s, copies) for s in steps]
            return
        call.validated = True
    call.status = "solved"
    call.plan = [map_back(s, copies) for s in steps]


_STATUS: dict[Any, Status] = {
    UPStatus.SOLVED_SATISFICING: "solved",
    UPStatus.SOLVED_OPTIMALLY: "solved",
    UPStatus.UNSOLVABLE_PROVEN: "unsolvable",
    UPStatus.UNSOLVABLE_INCOMPLETELY: "unsolvable",
    UPStatus.TIMEOUT: "timeout",
}


def _reason(res: Any) -> str:
    if res.status == UPStatus.TIMEOUT:
        return "the planner hit the time limit"
    if res.status in (UPStatus.UNSOLVABLE_PROVEN, UPStatus.UNSOLVABLE_INCOMPLETELY):
        return "the planner found no plan" + (
            " (it proved that none exists)" if res.status.name.endswith("PROVEN") else ""
        )
    tail = " | ".join(m.message.strip().splitlines()[-1] for m in res.log_messages or [] if m.message.strip())
    return f"{res.status.name}: {tail[-300:]}"


def _steps(res: Any) -> list[Atom] | None:
    if res.plan is None:
        return None
    return [(ai.action.name, *[str(p) for p in ai.actual_parameters]) for ai in res.plan.actions]
