"""Language benchmark: the parser and a keyword baseline on ALFRED's human descriptions of its valid-seen tasks.

``python -m egoagent.bench.language`` (``make bench-language``) reads ``<repo>/../shared/data/alfred_language/
valid_seen.jsonl`` and reports task-type accuracy, each parameter's accuracy and full-goal exact match, per task
type, on the human descriptions, the refined commands and their paraphrases; and the time per description. It
also screens the human descriptions (``language_screen``) for those that cannot yield their record's goal, reports
the same accuracies on the rest, and lists every human description parsed wrong, with its screen reason, in
``results/bench/language_errors.jsonl``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

from egoagent.bench.common import emit
from egoagent.bench.language_screen import REASONS, screen
from egoagent.config import REPO_ROOT
from egoagent.errors import UserError
from egoagent.goals import TaskParams
from egoagent.language.baseline import keyword_parse

DATA = REPO_ROOT.parent / "shared" / "data" / "alfred_language" / "valid_seen.jsonl"
PARAMS = ("object_target", "parent_target", "mrecep_target", "toggle_target", "object_sliced")
Parse = Callable[[str], tuple[str, TaskParams] | None]


def load_records(path: Path = DATA) -> list[dict[str, Any]]:
    if not path.exists():
        raise UserError(
            f"the language evaluation file {path} is missing",
            "the bench reads <repo>/../shared/data/alfred_language/valid_seen.jsonl; put the shared data beside the repository or pass --data FILE",
        )
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def matches(got: tuple[str, TaskParams], rec: dict[str, Any]) -> bool:
    """Whether a parse is the record's exact goal (task type and every parameter)."""
    return score([("", rec)], lambda _: got)[0]["full_goal_exact"] == 1.0


def score(
    items: list[tuple[str, dict[str, Any]]], parse: Parse
) -> tuple[dict[str, Any], list[tuple[str, dict, Any]]]:
    """Accuracies of ``parse`` on (text, record) pairs, and the wrong ones."""
    n = len(items)
    hits: dict[str, int] = defaultdict(int)
    per_type: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0])
    wrong = []
    for text, rec in items:
        got = parse(text)
        gt = rec["pddl_params"]
        ok_type = got is not None and got[0] == rec["task_type"]
        oks = {}
        for k in PARAMS:
            v = getattr(got[1], k) if got is not None else None
            want = gt.get(k)
            oks[k] = (
                got is not None and (v or None) == (want or None)
                if k != "object_sliced"
                else got is not None and bool(v) == bool(want)
            )
            hits[k] += oks[k]
        exact = ok_type and all(oks.values())
        hits["task_type"] += ok_type
        hits["full"] += exact
        t = per_type[rec["task_type"]]
        t[0] += 1
        t[1] += ok_type
        t[2] += exact
        if not exact:
            wrong.append((text, rec, got))
    out = {
        "n": n,
        "task_type_acc": round(hits["task_type"] / n, 4),
        "full_goal_exact": round(hits["full"] / n, 4),
        "param_acc": {k: round(hits[k] / n, 4) for k in PARAMS},
        "per_type": {
            k: {"n": v[0], "task_type_acc": round(v[1] / v[0], 4), "full_goal_exact": round(v[2] / v[0], 4)}
            for k, v in sorted(per_type.items())
        },
    }
    return out, wrong


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=DATA)
    ap.add_argument(
        "--errors",
        type=Path,
        default=REPO_ROOT / "results" / "bench" / "language_errors.jsonl",
        help="where to list the human descriptions parsed wrong (JSONL)",
    )
    a = ap.parse_args(argv)
    try:
        records = load_records(a.data)
    except UserError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    from egoagent.language.parser import load_parser

    t0 = time.perf_counter()
    parser = load_parser()
    load_s = time.perf_counter() - t0
    parser.parse("put a mug in the sink")  # warm-up

    alternatives: dict[str, list[tuple[str, TaskParams]]] = {}

    def model(text: str) -> tuple[str, TaskParams] | None:
        try:
            r = parser.parse(text)
        except UserError:
            return None
        alternatives[text] = [(a.task_type, a.params) for a in r.alternatives]
        return r.task_type, r.params

    def baseline(text: str) -> tuple[str, TaskParams] | None:
        return keyword_parse(text)

    human = [(d, r) for r in records for d in r["descriptions"]]
    refined = [(r["refined"], r) for r in records if r.get("refined")]
    para = [(p, r) for r in records for p in r.get("paraphrases", [])]
    t0 = time.perf_counter()
    h, wrong = score(human, model)
    ms = 1000 * (time.perf_counter() - t0) / len(human)
    reasons = [screen(d, r) for d, r in human]
    kept = [x for x, why in zip(human, reasons, strict=True) if why is None]
    consistent, kept_wrong = score(kept, model)
    # wrong, but the record's goal is among the parser's alternatives: an ambiguous name ("lamp", "knife") read in
    # its other sense, which only the scene can settle
    consistent["wrong_but_among_alternatives"] = sum(
        any(matches(alt, rec) for alt in alternatives.get(text, ())) for text, rec, _ in kept_wrong
    )
    consistent["screened_out"] = {k: reasons.count(k) for k in REASONS}
    rf, _ = score(refined, model)
    pp, _ = score(para, model)
    bh, _ = score(human, baseline)
    br, _ = score(refined, baseline)
    bs, _ = score(kept, baseline)
    for name, s in (
        ("human", h),
        ("human, screened", consistent),
        ("refined", rf),
        ("paraphrases", pp),
        ("baseline human", bh),
        ("baseline screened", bs),
        ("baseline refined", br),
    ):
        print(
            f"{name:17s} n={s['n']:4d} task type {s['task_type_acc']:.3f}  full goal {s['full_goal_exact']:.3f}  "
            + " ".join(
                f"{k.replace('_target', '').replace('object_', '')} {v:.3f}"
                for k, v in s["param_acc"].items()
            )
        )
    for k, v in h["per_type"].items():
        print(
            f"  human {k:36s} n={v['n']:3d} task type {v['task_type_acc']:.3f} full goal {v['full_goal_exact']:.3f}"
        )
    print(
        "screened out (cannot yield the record's goal): "
        + ", ".join(f"{k} {v}" for k, v in consistent["screened_out"].items())
        + f"; wrong on the rest but among the alternatives: {consistent['wrong_but_among_alternatives']}"
    )
    print(f"model load {load_s:.1f} s, {ms:.1f} ms per description (one at a time, after loading)")
    if a.errors:
        a.errors.parent.mkdir(parents=True, exist_ok=True)
        with a.errors.open("w") as f:
            for text, rec, got in wrong:
                f.write(
                    json.dumps(
                        {
                            "text": text,
                            "screen": screen(text, rec),
                            "among_alternatives": any(matches(x, rec) for x in alternatives.get(text, ())),
                            "task_id": rec["task_id"],
                            "gt_type": rec["task_type"],
                            "gt": rec["pddl_params"],
                            "plan": rec.get("expert_high_level"),
                            "got_type": got[0] if got else None,
                            "got": got[1].__dict__ if got else None,
                        }
                    )
                    + "\n"
                )
    emit(
        "language",
        {
            "human": h,
            "human_screened": consistent,
            "refined": rf,
            "paraphrases": pp,
            "baseline": {
                "human": bh,
                "refined": br,
                "human_screened": bs,
                "task_type_acc": bh["task_type_acc"],
                "full_goal_exact": bh["full_goal_exact"],
            },
            "ms_per_description": round(ms, 2),
            "load_seconds": round(load_s, 1),
        },
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
