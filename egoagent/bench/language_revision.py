"""What goal revision from perception did: two evaluation runs of the same episodes compared, one without it.

``python -m egoagent.bench.language_revision RUN_OFF RUN_ON`` reads each run's episode records
(``records/*.json``) and, for the run with revision on, the traces' ``result.goal_revisions``. It reports how many
episodes a revision changed (their goal was revised), and of those how many it fixed (failed without revision,
succeeded with it) or broke (the other way), with each run's success rate; the JSON line goes to
``results/bench/language_revision.json``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from egoagent.bench.common import emit
from egoagent.errors import UserError


def _records(run: Path) -> dict[str, dict[str, Any]]:
    recs = sorted((run / "records").glob("*.json")) if (run / "records").is_dir() else []
    if not recs:
        raise UserError(
            f"{run} holds no episode records", "give the directory of a finished egoagent eval run"
        )
    out = {}
    for p in recs:
        r = json.loads(p.read_text())
        out[r["episode_id"]] = r
    return out


def _revisions(run: Path, record: dict[str, Any]) -> list[dict[str, Any]]:
    p = run / "traces" / (record["episode_id"].replace("/", "__") + ".json")
    if not p.exists():
        return []
    return list((json.loads(p.read_text()).get("result") or {}).get("goal_revisions") or [])


def compare(off: Path, on: Path) -> dict[str, Any]:
    """Changed, fixed and broken episodes, and both success rates, over the episodes both runs hold."""
    a, b = _records(off), _records(on)
    common = sorted(set(a) & set(b))
    changed = [e for e in common if _revisions(on, b[e])]
    fixed = [e for e in changed if b[e]["success"] and not a[e]["success"]]
    broke = [e for e in changed if a[e]["success"] and not b[e]["success"]]
    # an episode whose goal was not revised may still differ (timing): counted apart, not as the revision's doing
    other = [e for e in common if e not in changed and a[e]["success"] != b[e]["success"]]
    n = len(common)
    return {
        "episodes": n,
        "sr_without": round(100 * sum(a[e]["success"] for e in common) / max(n, 1), 2),
        "sr_with": round(100 * sum(b[e]["success"] for e in common) / max(n, 1), 2),
        "changed": len(changed),
        "fixed": len(fixed),
        "broke": len(broke),
        "unrevised_but_different": len(other),
        "fixed_episodes": fixed,
        "broken_episodes": broke,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("off", type=Path, help="run directory, language.revise_goal=false")
    ap.add_argument("on", type=Path, help="run directory, language.revise_goal=true")
    a = ap.parse_args(argv)
    try:
        c = compare(a.off, a.on)
    except UserError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(
        f"{c['episodes']} episodes: SR {c['sr_without']:.2f} without goal revision, {c['sr_with']:.2f} with it; "
        f"a revision changed {c['changed']}, fixed {c['fixed']}, broke {c['broke']} "
        f"({c['unrevised_but_different']} unrevised episodes ended differently)"
    )
    emit("language_revision", c)
    return 0


if __name__ == "__main__":
    sys.exit(main())
