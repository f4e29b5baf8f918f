"""The project's unified-planning engines: they hand tarski-written PDDL text to a planner in the planner process.

UP's own path writes a problem by enumerating every ground fluent, which is where its time goes; these engines
take a ``PddlText`` problem (domain and problem as text) instead. ``egoagent-fast-downward`` runs Fast Downward's
translator and search binary on it, ``egoagent-pyperplan`` runs pyperplan, and ``egoagent-up`` runs UP's own path
with any other installed engine (``up_path.py``), all through the planner process's client (``client.py``), which
bounds every call by its deadline. They are registered in UP's factory, chosen by name through
``OneshotPlanner(name=...)``, and return UP results and plans: the one interface of every planner path.
"""

from __future__ import annotations

import functools
import json
import re
import time
from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import IO, Any

import unified_planning as up
from unified_planning.engines import Credits, Engine, PlanGenerationResult  # noqa: F401
from unified_planning.engines import PlanGenerationResultStatus as Status
from unified_planning.engines.mixins import OneshotPlannerMixin
from unified_planning.model import AbstractProblem, ProblemKind
from unified_planning.plans import ActionInstance, SequentialPlan

from egoagent.planning import fd_codes
from egoagent.planning.client import run_call
from egoagent.planning.pddl import Domain
from egoagent.planning.planners import FD_ENGINE, PYPERPLAN_ENGINE, UP_ENGINE
from egoagent.planning.protocol import FdCall, PyperplanCall, UpCall
from egoagent.planning.scratch import scratch_dir

# Fast Downward's lama-first alias (first solution of LAMA 2011), as its driver spells it.
LAMA_FIRST = (
    "let(hlm, eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false),"
    "cost_type=one),let(hff, eval_modify_costs(ff(),cost_type=one),"
    "lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))"
)


class PddlText(AbstractProblem):
    """A planning problem given as PDDL text, with the domain model its plan's actions are named after."""

    def __init__(
        self, domain_text: str, problem_text: str, domain: Domain, objects: dict[str, str], name: str
    ):
        super().__init__(name)
        self.domain_text = domain_text
        self.problem_text = problem_text
        self.domain = domain
        self.objects = objects
        self.work_dir: str | None = None  # where to write the files (a reused scratch directory if None)
        # work of the caller's to do while the planner runs (it must not raise); called once the request is out
        self.while_waiting: Callable[[], None] | None = None

    def clone(self) -> PddlText:
        return PddlText(self.domain_text, self.problem_text, self.domain, dict(self.objects), self.name or "")

    @property
    def kind(self) -> ProblemKind:
        kind = ProblemKind(version=2)
        kind.set_problem_class("ACTION_BASED")
        kind.set_typing("FLAT_TYPING")
        kind.set_conditions_kind("NEGATIVE_CONDITIONS")
        kind.set_conditions_kind("EXISTENTIAL_CONDITIONS")
        kind.set_conditions_kind("EQUALITIES")
        return kind

    def has_name(self, name: str) -> bool:
        return name in self.objects or self.domain.action(name) is not None

    def normalize_plan(self, plan: up.plans.Plan) -> up.plans.Plan:
        return plan

    def up_plan(self, steps: list[tuple[str, ...]]) -> SequentialPlan:
        """UP action instances over light UP actions and objects built from the domain model."""
        env = self.environment
        types: dict[str, Any] = {}

        def utype(t: str) -> Any:
            if t not in types:
                types[t] = env.type_manager.UserType(t)
            return types[t]

        actions: dict[str, Any] = {}
        instances = []
        for step in steps:
            schema = self.domain.action(step[0])
            if schema is not None and len(schema.parameters) != len(step) - 1:
                schema = None  # the wrong number of arguments: the validator says so
            obj_types = [self.objects.get(o, _const_type(self.domain, o)) for o in step[1:]]
            # an action the domain lacks (a plan the validator will refuse) is typed by its arguments
            name = schema.name if schema is not None else f"{step[0]}/{'/'.join(obj_types)}"
            if name not in actions:
                if schema is not None:
                    params = {p.lstrip("?").replace("-", "_"): utype(t) for p, t in schema.parameters}
                else:
                    params = {f"p{i}": utype(t) for i, t in enumerate(obj_types)}
                actions[name] = up.model.InstantaneousAction(step[0], _env=env, **params)
            objs = [up.model.Object(o, utype(t), env) for o, t in zip(step[1:], obj_types, strict=True)]
            instances.append(ActionInstance(actions[name], objs))
        return SequentialPlan(instances, env)


def _const_type(domain: Domain, o: str) -> str:
    for k, v in domain.constants.items():
        if k.lower() == o.lower():
            return v
    return "object"


class _TextEngine(Engine, OneshotPlannerMixin):
    """What both text engines share: files in a working directory, child processes under a deadline."""

    @staticmethod
    def get_credits(**kwargs: Any) -> Credits | None:
        return None  # credits are in the module docstring; UP inspects the call stack (40 ms) to print them

    def __init__(self, **options: Any) -> None:
        Engine.__init__(self)
        OneshotPlannerMixin.__init__(self)
        self.options = options

    @staticmethod
    def supported_kind() -> ProblemKind:
        return PddlText("", "", Domain("d", [], {}, {}, {}, {}), {}, "k").kind

    @staticmethod
    def supports(problem_kind: ProblemKind) -> bool:
        return problem_kind <= _TextEngine.supported_kind()

    @staticmethod
    def satisfies(optimality_guarantee: Any) -> bool:
        return False

    def _solve(
        self,
        problem: AbstractProblem,
        heuristic: Callable | None = None,
        timeout: float | None = None,
        output_stream: IO[str] | None = None,
    ) -> PlanGenerationResult:
        assert isinstance(problem, PddlText)
        deadline = time.perf_counter() + (timeout if timeout is not None else 1e9)
        work, dom, prob = self._files(problem, write=self.reads_files)
        return self._plan(problem, work, dom, prob, deadline)

    reads_files = (
        True  # whether the planner reads the problem's files (else it gets the texts with the request)
    )

    def _plan(
        self, problem: PddlText, work: Path, dom: Path, prob: Path, deadline: float
    ) -> PlanGenerationResult:
        """Run the planner on the problem's files in ``work`` before ``deadline``; each engine defines it."""
        raise NotImplementedError

    def _files(self, problem: PddlText, write: bool = True) -> tuple[Path, Path, Path]:
        """The working directory and the problem's file paths there (written if ``write`` or kept on request)."""
        if problem.work_dir:
            work = Path(problem.work_dir)
            work.mkdir(parents=True, exist_ok=True)
        else:
            work = scratch_dir()
        dom, prob = work / "domain.pddl", work / "problem.pddl"
        if write or problem.work_dir:
            dom.write_text(problem.domain_text)
            prob.write_text(problem.problem_text)
        return work, dom, prob

    def _result(
        self,
        status: Any,
        problem: PddlText,
        steps: list[tuple[str, ...]] | None,
        metrics: dict[str, str],
        log: str,
        note: str = "",
    ) -> PlanGenerationResult:
        """UP's result; ``note`` is a last message of one line that says what went wrong (it ends the reason)."""
        plan = problem.up_plan(steps) if steps is not None else None
        messages = [up.engines.LogMessage(up.engines.LogLevel.INFO, log[-4000:])] if log.strip() else []
        if note:
            messages.append(up.engines.LogMessage(up.engines.LogLevel.ERROR, note))
        return PlanGenerationResult(status, plan, self.name, metrics, messages)


@functools.lru_cache(maxsize=1)
def fd_search_binary() -> Path:
    """The ``downward`` search binary that the up_fast_downward package ships."""
    root = resources.files("up_fast_downward").joinpath("downward/builds/release/bin/downward")
    return Path(str(root))


_DONE = re.compile(r"Done! \[[\d.]+s CPU, ([\d.]+)s wall-clock\]")
_TOTAL = re.compile(r"Total time: ([\d.]+)s")
_OPS = re.compile(r"Translator operators: (\d+)")
_STEP = re.compile(r"^\((.*)\)\s*$")


_OUTCOME_STATUS = {
    "solved": Status.SOLVED_SATISFICING,
    "unsolvable_proven": Status.UNSOLVABLE_PROVEN,
    "unsolvable_incomplete": Status.UNSOLVABLE_INCOMPLETELY,
    "timeout": Status.TIMEOUT,
    "error": Status.INTERNAL_ERROR,
}


class FastDownwardText(_TextEngine):
    """Fast Downward (lama-first by default): its Python translator, then its search binary, on our PDDL text."""

    reads_files = False  # the server's translator reads the texts from the request

    @property
    def name(self) -> str:
        return FD_ENGINE

    def _plan(
        self, problem: PddlText, work: Path, dom: Path, prob: Path, deadline: float
    ) -> PlanGenerationResult:
        plan_file = work / "sas_plan"
        search_log = work / "search.log"
        call = FdCall(
            domain=str(dom),
            problem=str(prob),
            sas=str(work / "output.sas"),
            plan_file=str(plan_file),
            search=str(self.options.get("search", LAMA_FIRST)),
            binary=str(fd_search_binary()),
            search_log=str(search_log),
        )
        texts = {str(dom): problem.domain_text, str(prob): problem.problem_text}
        t0 = time.perf_counter()
        code, log = run_call(call, work, deadline, texts, problem.while_waiting)
        log += search_log.read_text(errors="replace") if search_log.exists() else ""
        metrics = {"planner_wall": f"{time.perf_counter() - t0:.6f}"}
        for key, rx in (("translate_time", _DONE), ("search_time", _TOTAL), ("operators", _OPS)):
            m = rx.search(log)
            if m:
                metrics[key] = m.group(1)
        if "translate_time" in metrics and (
            "search_time" in metrics or code == fd_codes.TRANSLATE_UNSOLVABLE
        ):
            own = float(metrics["translate_time"]) + float(metrics.get("search_time", 0.0))
            metrics["planner_time"] = f"{own:.6f}"  # the translator's and the search's own timers
        outcome = fd_codes.outcome(code)
        note = fd_codes.describe(code) if outcome == "error" else ""
        if outcome == "solved" and not plan_file.exists():
            outcome, note = "error", "the search said it found a solution but wrote no plan"
        if outcome != "solved":
            return self._result(_OUTCOME_STATUS[outcome], problem, None, metrics, log, note)
        steps = []
        for line in plan_file.read_text(errors="replace").splitlines():
            mm = _STEP.match(line.strip())
            if mm:
                steps.append(tuple(mm.group(1).split()))
        return self._result(Status.SOLVED_SATISFICING, problem, steps, metrics, log)


class PyperplanText(_TextEngine):
    """pyperplan (greedy best-first search with h^FF by default) on STRIPS PDDL text, in the planner process."""

    @property
    def name(self) -> str:
        return PYPERPLAN_ENGINE

    def _plan(
        self, problem: PddlText, work: Path, dom: Path, prob: Path, deadline: float
    ) -> PlanGenerationResult:
        call = PyperplanCall(
            domain=str(dom),
            problem=str(prob),
            search=str(self.options.get("search", "gbf")),
            heuristic=str(self.options.get("heuristic", "hff")),
        )
        code, out = run_call(call, work, deadline, while_waiting=problem.while_waiting)
        if code is None:
            return self._result(Status.TIMEOUT, problem, None, {}, out)
        try:
            res = json.loads(out.strip().splitlines()[-1])
            metrics = {
                "translate_time": f"{res['parse'] + res['ground']:.6f}",
                "search_time": f"{res['search']:.6f}",
                "planner_time": f"{res['parse'] + res['ground'] + res['search']:.6f}",
                "operators": str(res["operators"]),
            }
            solved = bool(res["solved"])
            steps = [tuple(str(s).strip("()").split()) for s in res["plan"]]
        except (ValueError, IndexError, KeyError, TypeError):
            return self._result(Status.INTERNAL_ERROR, problem, None, {}, out, fd_codes.describe(code))
        if not solved:
            return self._result(Status.UNSOLVABLE_INCOMPLETELY, problem, None, metrics, out)
        return self._result(Status.SOLVED_SATISFICING, problem, steps, metrics, out)


class UpText(_TextEngine):
    """UP's own path (read, compile to the engine's kind, solve) with the installed engine its ``engine`` names.

    It runs in the planner process, killed at the call's deadline: UP's reader and compilers take no timeout.
    """

    reads_files = False

    @property
    def name(self) -> str:
        return UP_ENGINE

    def _plan(
        self, problem: PddlText, work: Path, dom: Path, prob: Path, deadline: float
    ) -> PlanGenerationResult:
        engine = str(self.options.get("engine", ""))
        left = max(0.0, deadline - time.perf_counter())
        call = UpCall(domain=str(dom), problem=str(prob), engine=engine, timeout=repr(left))
        texts = {str(dom): problem.domain_text, str(prob): problem.problem_text}
        t0 = time.perf_counter()
        code, out = run_call(call, work, deadline, texts, problem.while_waiting)
        if code is None:
            return self._result(
                Status.TIMEOUT, problem, None, {"search_time": f"{time.perf_counter() - t0:.6f}"}, ""
            )
        try:
            outcome = json.loads(out.strip().splitlines()[-1])
            status = Status[outcome["status"]]
            steps = (
                [tuple(str(x) for x in step) for step in outcome["plan"]]
                if outcome["plan"] is not None
                else None
            )
            times = outcome["times"]
            metrics = {
                "translate_time": f"{float(times['write']) + float(times['translate']):.6f}",
                "search_time": f"{float(times['search']):.6f}",
            }
            log = str(outcome["log"])
        except (ValueError, IndexError, KeyError, TypeError):
            return self._result(
                Status.INTERNAL_ERROR, problem, None, {}, out[-2000:], fd_codes.describe(code)
            )
        return self._result(status, problem, steps, metrics, log)


def register(env: Any = None) -> None:
    """Add the text engines to UP's factory (once per environment)."""
    env = env or up.environment.get_environment()
    env.credits_stream = None  # UP prints engine credits on every call otherwise
    names = env.factory.engines
    if FD_ENGINE not in names:
        env.factory.add_engine(FD_ENGINE, __name__, "FastDownwardText")
    if PYPERPLAN_ENGINE not in names:
        env.factory.add_engine(PYPERPLAN_ENGINE, __name__, "PyperplanText")
    if UP_ENGINE not in names:
        env.factory.add_engine(UP_ENGINE, __name__, "UpText")
