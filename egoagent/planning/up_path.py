"""UP's own path for any installed OneshotPlanner engine: read the PDDL, compile it to the engine's kind, solve.

``solve_with_up`` is the path itself. ``run`` is its side in the planner process: the project's ``egoagent-up``
engine (``engines.py``) sends it there so that the call's timeout bounds all of it: UP's reader and compilers take
no timeout, and some engines (UP's pyperplan) ignore the one they are given. At the deadline the process is killed
and the call is a timeout.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import unified_planning as up
from unified_planning.engines import CompilationKind
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import Compiler, OneshotPlanner

from egoagent.planning.api import Atom
from egoagent.planning.protocol import UpCall

# What a problem may need removed before an engine of a narrower kind accepts it; grounding comes last.
COMPILATIONS = (
    CompilationKind.QUANTIFIERS_REMOVING,
    CompilationKind.CONDITIONAL_EFFECTS_REMOVING,
    CompilationKind.DISJUNCTIVE_CONDITIONS_REMOVING,
    CompilationKind.NEGATIVE_CONDITIONS_REMOVING,
)


def solve_with_up(
    dom_text: str, problem_text: str, engine: str, timeout: float | None
) -> tuple[Any, list[Atom] | None, dict[str, float]]:
    """UP's own path: read the PDDL with UP, compile to the engine's kind, solve, map the plan back."""
    t0 = time.perf_counter()
    problem = PDDLReader().parse_problem_string(dom_text, problem_text)
    t1 = time.perf_counter()
    factory = up.environment.get_environment().factory
    cls = factory.engine(engine)
    compiled = []
    for kind in (*COMPILATIONS, CompilationKind.GROUNDING):
        if cls.supports(problem.kind):
            break
        with Compiler(problem_kind=problem.kind, compilation_kind=kind) as comp:
            r = comp.compile(problem, kind)
        compiled.append(r)
        problem = r.problem
    t2 = time.perf_counter()
    with OneshotPlanner(name=engine) as planner:
        res = planner.solve(problem, timeout=timeout)
    t3 = time.perf_counter()
    plan = res.plan
    if plan is not None:
        for r in reversed(compiled):
            plan = plan.replace_action_instances(r.map_back_action_instance)
    times = {"write": t1 - t0, "translate": t2 - t1, "search": t3 - t2}
    if plan is None:
        return res, None, times
    return res, [(ai.action.name, *[str(p) for p in ai.actual_parameters]) for ai in plan.actions], times


def run(call: UpCall, texts: dict[str, str] | None = None) -> int:
    """The planner process's side (kind ``up``): prints the outcome as one JSON line."""
    import warnings

    texts = texts or {}
    dom_text = texts[call.domain] if call.domain in texts else Path(call.domain).read_text()
    prob_text = texts[call.problem] if call.problem in texts else Path(call.problem).read_text()
    up.environment.get_environment().credits_stream = None
    with warnings.catch_warnings():
        # e.g. "does not support timeout": the process is killed at the deadline
        warnings.simplefilter("ignore")
        res, raw, times = solve_with_up(dom_text, prob_text, call.engine, float(call.timeout))
    log = " | ".join(m.message.strip().splitlines()[-1] for m in res.log_messages or [] if m.message.strip())
    print(json.dumps({"status": res.status.name, "plan": raw, "times": times, "log": log[-2000:]}))
    return 0
