"""Run pyperplan on a STRIPS domain and problem file, in a child process: prints its times and plan as JSON."""

from __future__ import annotations

import json
import sys
import time


def main(argv: list[str]) -> int:
    domain, problem, search_name, heuristic_name = argv
    from pyperplan.planner import HEURISTICS, SEARCHES, _ground, _parse

    t0 = time.perf_counter()
    parsed = _parse(domain, problem)
    t1 = time.perf_counter()
    task = _ground(parsed)
    t2 = time.perf_counter()
    search = SEARCHES[search_name]
    if search_name in ("bfs", "ids", "sat"):
        solution = search(task)
    else:
        solution = search(task, HEURISTICS[heuristic_name](task))
    t3 = time.perf_counter()
    out = {
        "parse": t1 - t0,
        "ground": t2 - t1,
        "search": t3 - t2,
        "operators": len(task.operators),
        "solved": solution is not None,
        "plan": [op.name for op in solution] if solution is not None else [],
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
