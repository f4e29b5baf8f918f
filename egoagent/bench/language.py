"""Language benchmark: the parser and a keyword baseline on ALFRED's human descriptions of its valid-seen tasks.

``python -m egoagent.bench.language`` (``make bench-language``) reads ``<repo>/../shared/data/alfred_language/
valid_seen.jsonl`` and reports task-type accuracy, each parameter's accuracy and full-goal exact match, per task
type, on the human descriptions, the refined commands and their paraphrases; and the time per description. Beside
them, on the same human descriptions and on the fields FILM predicts (``film_fields``), FILM's published outputs
(``film_valid_seen.jsonl``), egoagent's and the keyword baseline's figures. It also screens the human descriptions (``language_screen``) for those that cannot yield their record's goal, reports
the same accuracies on the rest, and lists every human description parsed wrong, with its screen reason, in
``results/bench/language_errors.jsonl``.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

from egoagent.bench.common import emit
from egoagent.bench.language_screen import REASONS, screen
from egoagent.catalogue import TaskParams
from egoagent.config import REPO_ROOT
from egoagent.errors import UserError
from egoagent.language.baseline import keyword_parse

DATA = REPO_ROOT.parent / "shared" / "data" / "alfred_language" / "valid_seen.jsonl"
FILM = DATA.with_name("film_valid_seen.jsonl")
# FILM names the basin by its fixture ("Sink", "Bathtub") where ALFRED's goals name the basin: the same place.
_BASIN = {"Sink": "SinkBasin", "Bathtub": "BathtubBasin"}
PARAMS = ("object_target", "parent_target", "mrecep_target", "toggle_target", "object_sliced")
Parse = Callable[[str], tuple[str, TaskParams] | None]


def load_records(path: Path = DATA) -> list[dict[str, Any]]:
    if not path.exists():
        raise UserError(
            f"the language evaluation file {path} is missing",
            "the bench reads <repo>/../shared/data/alfred_language/valid_seen.jsonl; put the shared data beside the repository or pass --data FILE",
        )
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def film_key(text: str) -> str:
    """A description as FILM's outputs key it: lower case, punctuation deleted, spaces collapsed."""
    return " ".join(re.sub(r"[^a-z0-9 ]+", "", text.lower()).split())


def load_film(path: Path) -> dict[str, tuple[str, TaskParams]]:
    """FILM's reading of each description, by ``film_key``; empty if the file is absent."""
    if not path.exists():
        return {}
    out = {}
    for line in path.read_text().splitlines():
        if line.strip():
            d = json.loads(line)
            out[film_key(d["text"])] = (
                d["task_type"],
                TaskParams(
                    d.get("object_target"),
                    d.get("parent_target"),
                    mrecep_target=d.get("mrecep_target"),
                    object_sliced=bool(d.get("object_sliced")),
                ),
            )
    return out


def film_fields(got: tuple[str, TaskParams] | None, rec: dict[str, Any]) -> dict[str, bool]:
    """Which of the fields FILM predicts a reading gets right: task type, object, parent (not for look-at tasks,
    where FILM predicts none), movable receptacle (movable-receptacle tasks only), sliced; basins as fixtures."""
    gt, want = rec["task_type"], rec["pddl_params"]
    if got is None:
        return dict.fromkeys(FILM_FIELDS, False)
    task, p = got

    def same(a: str | None, b: str | None) -> bool:
        return _BASIN.get(a or "", a or None) == _BASIN.get(b or "", b or None)

    return {
        "task_type": task == gt,
        "object": same(p.object_target, want.get("object_target")),
        "parent": gt == "look_at_obj_in_light" or same(p.parent_target, want.get("parent_target")),
        "mrecep": gt != "pick_and_place_with_movable_recep"
        or same(p.mrecep_target, want.get("mrecep_target")),
        "sliced": bool(p.object_sliced) == bool(want.get("object_sliced")),
    }


FILM_FIELDS = ("task_type", "object", "parent", "mrecep", "sliced")


def score_film_fields(items: list[tuple[str, dict[str, Any]]], parse: Parse) -> dict[str, Any]:
    """Task type and full-goal exact on FILM's fields (``film_fields``), each field's accuracy, per task type."""
    n = len(items)
    hits: dict[str, int] = defaultdict(int)
    per_type: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for text, rec in items:
        oks = film_fields(parse(text), rec)
        for k, v in oks.items():
            hits[k] += v
        exact = all(oks.values())
        hits["exact"] += exact
        per_type[rec["task_type"]][0] += 1
        per_type[rec["task_type"]][1] += exact
    return {
        "n": n,
        "task_type": round(hits["task_type"] / max(n, 1), 4),
        "exact": round(hits["exact"] / max(n, 1), 4),
        "fields": {k: round(hits[k] / max(n, 1), 4) for k in FILM_FIELDS},
        "per_type_exact": {k: round(v[1] / v[0], 4) for k, v in sorted(per_type.items())},
    }


def goal_recall(
    items: list[tuple[str, dict[str, Any]]], hypotheses: dict[str, list[tuple[str, TaskParams]]]
) -> dict[str, Any]:
    """Candidate recall on FILM's fields: for how many (text, record) pairs the record's goal is among the text's
    goal hypotheses (best first), first among them, and where it is missing, which fields no hypothesis gets right
    (what was never proposed; "combination" if each field is right in some hypothesis)."""
    out: dict[str, Any] = {"among_hypotheses": 0, "first": 0}
    never: dict[str, int] = defaultdict(int)
    for text, rec in items:
        hs = [film_fields(h, rec) for h in hypotheses.get(text, ())]
        oks = [all(h.values()) for h in hs]
        out["first"] += bool(oks) and oks[0]
        out["among_hypotheses"] += any(oks)
        if not any(oks):
            for k in [k for k in FILM_FIELDS if not any(h[k] for h in hs)] or ["combination"]:
                never[k] += 1
    out["never_proposed"] = dict(sorted(never.items()))
    return out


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
    ap.add_argument("--film", type=Path, default=FILM, help="FILM's outputs on the same descriptions (JSONL)")
    ap.add_argument(
        "--errors",
        type=Path,
        default=REPO_ROOT / "results" / "bench" / "language_errors.jsonl",
        help="where to list the human descriptions parsed wrong (JSONL)",
    )
    ap.add_argument(
        "--rerank",
        action="store_true",
        help="parse with the reranker (language.rerank=true; off by default), to measure it",
    )
    ap.add_argument(
        "--no-unknown-names",
        action="store_true",
        help="parse without matching names the lexicon lacks to classes by their glosses (language.unknown_names)",
    )
    a = ap.parse_args(argv)
    try:
        records = load_records(a.data)
    except UserError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    import torch

    from egoagent.language.config import LanguageConfig
    from egoagent.language.parser import load_parser

    t0 = time.perf_counter()
    parser = load_parser(LanguageConfig(rerank=a.rerank, unknown_names=not a.no_unknown_names))
    load_s = time.perf_counter() - t0
    parser.parse("put a mug in the sink")  # warm-up

    alternatives: dict[str, list[tuple[str, TaskParams]]] = {}
    # the best reading and the next ones an agent keeps as goal hypotheses (language.hypotheses)
    hypotheses: dict[str, list[tuple[str, TaskParams]]] = {}

    parsed: dict[str, tuple[str, TaskParams] | None] = {}

    def model(text: str) -> tuple[str, TaskParams] | None:
        try:
            r = parser.parse(text)
        except UserError:
            parsed[text] = None
            return None
        alternatives[text] = [(a.task_type, a.params) for a in r.alternatives]
        hypotheses[text] = [(r.task_type, r.params), *((a.task_type, a.params) for a in r.hypotheses)]
        parsed[text] = (r.task_type, r.params)
        return parsed[text]

    def baseline(text: str) -> tuple[str, TaskParams] | None:
        return keyword_parse(text)

    human = [(d, r) for r in records for d in r["descriptions"]]
    refined = [(r["refined"], r) for r in records if r.get("refined")]
    para = [(p, r) for r in records for p in r.get("paraphrases", [])]
    t0, c0 = time.perf_counter(), time.process_time()
    h, wrong = score(human, model)
    ms = 1000 * (time.perf_counter() - t0) / len(human)
    cpu_ms = (
        1000 * (time.process_time() - c0) / len(human)
    )  # the process's own CPU time: less hit by others' load
    reasons = [screen(d, r) for d, r in human]
    kept = [x for x, why in zip(human, reasons, strict=True) if why is None]
    consistent, kept_wrong = score(kept, model)
    # wrong, but the record's goal is among the parser's alternatives: an ambiguous name ("lamp", "knife") read in
    # its other sense, which only the scene can settle
    consistent["wrong_but_among_alternatives"] = sum(
        any(matches(alt, rec) for alt in alternatives.get(text, ())) for text, rec, _ in kept_wrong
    )
    consistent["screened_out"] = {k: reasons.count(k) for k in REASONS}
    film = load_film(a.film)

    def film_parse(text: str) -> tuple[str, TaskParams] | None:
        return film.get(film_key(text))

    def ours(text: str) -> tuple[str, TaskParams] | None:  # the readings scored above, not parsed again
        return parsed[text] if text in parsed else model(text)

    # where egoagent's wrong fields fall: per FILM field, how many wrong by screen reason (None: passes the screen)
    by_field: dict[str, dict[str, int]] = {k: defaultdict(int) for k in (*FILM_FIELDS, "exact")}
    for (text, rec), why in zip(human, reasons, strict=True):
        oks = film_fields(ours(text), rec)
        for k, v in oks.items():
            if not v:
                by_field[k][why or "passes_screen"] += 1
        if not all(oks.values()):
            by_field["exact"][why or "passes_screen"] += 1
    recall = goal_recall(human, hypotheses)
    ff = {
        "ours": score_film_fields(human, ours),
        "ours_screened": score_film_fields(kept, ours),
        "baseline": score_film_fields(human, baseline),
        "baseline_screened": score_film_fields(kept, baseline),
    }
    if film:
        ff["film"] = score_film_fields(human, film_parse)
        ff["film_screened"] = score_film_fields(kept, film_parse)
        ff["film"]["covered"] = sum(film_key(t) in film for t, _ in human)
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
    print(
        "on the fields FILM predicts (task type, object, parent but for look-at, movable receptacle, sliced):"
    )
    for name, key in (
        ("FILM", "film"),
        ("egoagent", "ours"),
        ("keyword baseline", "baseline"),
    ):
        if key in ff:
            s, sc = ff[key], ff[key + "_screened"]
            print(
                f"  {name:17s} all n={s['n']} task type {s['task_type']:.3f} exact {s['exact']:.3f}   "
                f"screened n={sc['n']} task type {sc['task_type']:.3f} exact {sc['exact']:.3f}"
            )
    print(
        "  egoagent's wrong fields by screen reason: "
        + "; ".join(
            f"{k} {sum(v.values())} (" + ", ".join(f"{r} {c}" for r, c in sorted(v.items())) + ")"
            for k, v in by_field.items()
        )
    )
    print(
        f"  the record's goal among egoagent's goal hypotheses (the best and the next "
        f"{parser.config.hypotheses}): {recall['among_hypotheses']} of {len(human)}, first {recall['first']}; "
        "fields no hypothesis gets right where it is missing: "
        + ", ".join(f"{k} {v}" for k, v in sorted(recall["never_proposed"].items()))
    )
    if "film" in ff:
        print(
            f"  egoagent - FILM: task type {ff['ours']['task_type'] - ff['film']['task_type']:+.3f}, "
            f"exact {ff['ours']['exact'] - ff['film']['exact']:+.3f} "
            f"(FILM covers {ff['film']['covered']} of {len(human)}; a description it lacks counts as wrong)"
        )
    else:
        print(f"  FILM's outputs {a.film} are absent: no FILM figures")
    print(
        f"model load {load_s:.1f} s, {ms:.1f} ms per description (one at a time, after loading; "
        f"{cpu_ms:.1f} ms of this process's CPU time, {torch.get_num_threads()} thread(s))"
    )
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
        "language-rerank" if a.rerank else "language",
        {
            "rerank": a.rerank,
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
            "film": {
                "task_type": ff["film"]["task_type"],
                "exact": ff["film"]["exact"],
                "all": ff["film"],
                "screened": ff["film_screened"],
            }
            if "film" in ff
            else None,
            "ours_film_fields": {
                "task_type": ff["ours"]["task_type"],
                "exact": ff["ours"]["exact"],
                "wrong_by_screen_reason": {k: dict(sorted(v.items())) for k, v in by_field.items()},
                "goal_among_hypotheses": recall,
                "all": ff["ours"],
                "screened": ff["ours_screened"],
            },
            "baseline_film_fields": {
                "task_type": ff["baseline"]["task_type"],
                "exact": ff["baseline"]["exact"],
                "all": ff["baseline"],
                "screened": ff["baseline_screened"],
            },
            "ms_per_description": round(ms, 2),
            "cpu_ms_per_description": round(cpu_ms, 2),
            "load_seconds": round(load_s, 1),
        },
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
