"""Train the reranker on generated descriptions: ``python -m egoagent.language.train_rerank``.

Three sets of generated descriptions, none read by the parser's heads in training (seeds other than theirs):
the compatibility scorer learns, on the first, to pick each description's true goal among near-miss goals (the
parser's own other readings and goals made from the true one by changing one thing: the task type, a class, sliced,
the place); the combiner's few weights are fitted, on the second, to the parser's readings; the third is held out
and measured. Seeded and deterministic on CPU, one thread. Writes ``egoagent/data/language/rerank.pt`` and
``rerank.json``. Reads no evaluation data.
"""

from __future__ import annotations

import argparse
import json
import pickle
import random
import time
from pathlib import Path

import numpy as np
import torch

from egoagent.catalogue import TaskParams
from egoagent.errors import UserError
from egoagent.language.config import LanguageConfig
from egoagent.language.generate import PARSED_TYPES, Example, generate
from egoagent.language.model import DIM, featurize
from egoagent.language.parser import Parser, Reading, load_parser
from egoagent.language.rerank import (
    WEIGHTS,
    Compat,
    Reranker,
    Tables,
    final_features,
    pair_features,
)
from egoagent.language.vocab import (
    AMBIGUOUS,
    LAMPS,
    MOVABLE_RECEPTACLES,
    PICKUPABLE,
    RECEPTACLES,
    SLICEABLE,
    find_mentions,
)

TOP = 6  # how many of the parser's readings the reranker reorders
_SEEDS = {"compat": 20, "combine": 21, "held": 22}


def same_goal(task: str, p: TaskParams, task2: str, q: TaskParams) -> bool:
    """Whether two readings are one goal (two different things may be named in either order)."""
    if task != task2:
        return False
    if p == q:
        return True
    if task == "pick_two_diff_obj_and_place":
        return (p.object_target, p.object2_target) == (q.object2_target, q.object_target) and (
            p.parent_target,
            p.object_sliced,
        ) == (q.parent_target, q.object_sliced)
    return False


# classes a description may be confused with: those that share a name, then any of the same kind
_SHARED = {c: {o for cs in AMBIGUOUS.values() if c in cs for o in cs} - {c} for c in PICKUPABLE | RECEPTACLES}


def _other(rng: random.Random, cls: str, pool: frozenset[str] | set[str]) -> str:
    near = sorted(_SHARED.get(cls, set()) & set(pool))
    if near and rng.random() < 0.5:
        return rng.choice(near)
    return rng.choice(sorted(set(pool) - {cls}))


def near_misses(rng: random.Random, task: str, p: TaskParams, k: int = 6) -> list[tuple[str, TaskParams]]:
    """Goals one change away from (task, p): another task type, a confusable class, sliced or not, another place."""
    out: list[tuple[str, TaskParams]] = []
    for _ in range(4 * k):
        kind = rng.choice(("type", "object", "parent", "sliced", "other"))
        t, q = task, p
        obj = p.object_target or "Apple"
        if kind == "type":
            t = rng.choice([x for x in PARSED_TYPES if x != task])
            q = TaskParams(
                obj,
                None if t == "look_at_obj_in_light" else (p.parent_target or rng.choice(sorted(RECEPTACLES))),
                mrecep_target=(p.mrecep_target or rng.choice(sorted(MOVABLE_RECEPTACLES)))
                if t == "pick_and_place_with_movable_recep"
                else None,
                toggle_target=(p.toggle_target or rng.choice(sorted(LAMPS)))
                if t == "look_at_obj_in_light"
                else None,
                object_sliced=p.object_sliced and t != "look_at_obj_in_light",
                object2_target=(p.object2_target or _other(rng, obj, PICKUPABLE))
                if t == "pick_two_diff_obj_and_place"
                else None,
            )
        elif kind == "object":
            o = _other(rng, obj, PICKUPABLE)
            q = TaskParams(
                **{**p.__dict__, "object_target": o, "object_sliced": p.object_sliced and o in SLICEABLE}
            )
        elif kind == "parent" and p.parent_target:
            q = TaskParams(**{**p.__dict__, "parent_target": _other(rng, p.parent_target, RECEPTACLES)})
        elif kind == "sliced" and obj in SLICEABLE and task != "look_at_obj_in_light":
            q = TaskParams(**{**p.__dict__, "object_sliced": not p.object_sliced})
        elif kind == "other":
            if p.toggle_target:
                q = TaskParams(**{**p.__dict__, "toggle_target": _other(rng, p.toggle_target, LAMPS)})
            elif p.mrecep_target:
                q = TaskParams(
                    **{**p.__dict__, "mrecep_target": _other(rng, p.mrecep_target, MOVABLE_RECEPTACLES)}
                )
            elif p.object2_target:
                q = TaskParams(**{**p.__dict__, "object2_target": _other(rng, p.object2_target, PICKUPABLE)})
        if same_goal(task, p, t, q) or any(same_goal(t, q, *x) for x in out):
            continue
        out.append((t, q))
        if len(out) == k:
            break
    return out


def parse_generated(parser: Parser, examples: list[Example], batch: int = 128) -> list[dict]:
    """For each generated description: its encodings, names and the parser's readings (none if it refuses)."""
    out = []
    for i in range(0, len(examples), batch):
        chunk = examples[i : i + batch]
        texts = [e.text for e in chunk]
        mentions = [find_mentions(t) for t in texts]
        sent, per = parser.encoder.features(texts, mentions)
        feats = featurize(parser.encoder, texts, mentions, (sent, per))
        for j, (e, ms, f) in enumerate(zip(chunk, mentions, feats, strict=True)):
            readings: list[Reading] = []
            if ms:
                try:
                    p_type, p_sliced, p_role = parser.heads.predict(f.sent, ms, f.mentions)
                    readings = parser._readings(e.text, ms, p_type, p_sliced, p_role)
                except UserError:
                    readings = []
            out.append(
                {
                    "ex": e,
                    "ms": ms,
                    "sent": sent[j],
                    "men": per[j].reshape(len(ms), DIM),
                    "readings": readings,
                }
            )
    return out


def _lists_compat(
    tables: Tables, items: list[dict], rng: random.Random
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per description: the features of its true goal (row 0) and of its near misses."""
    lists = []
    for it in items:
        e = it["ex"]
        if e.task_type not in PARSED_TYPES:
            continue
        cands = [(e.task_type, e.params)]
        for r in it["readings"][:TOP]:
            if not any(same_goal(r.task_type, r.params, *c) for c in cands):
                cands.append((r.task_type, r.params))
        cands += [
            c for c in near_misses(rng, e.task_type, e.params) if not any(same_goal(*c, *d) for d in cands)
        ]
        feats = [pair_features(tables, it["sent"], it["men"], it["ms"], t, p) for t, p in cands]
        lists.append((np.stack([f[0] for f in feats]), np.stack([f[1] for f in feats])))
    return lists


def _fit_compat(lists: list, hidden: int, epochs: int, seed: int, product: bool = True) -> Compat:
    """g, listwise: each list's true goal (row 0) against its near misses, lists padded to one length."""
    torch.manual_seed(seed)
    model = Compat(hidden, product)
    opt = torch.optim.AdamW(model.parameters(), lr=2e-3, weight_decay=1e-3)
    order = np.random.default_rng(seed)
    width = max(len(s) for s, _ in lists)
    scal = torch.zeros(len(lists), width, lists[0][0].shape[1])
    prod = torch.zeros(len(lists), width, DIM)
    mask = torch.full((len(lists), width), float("-inf"))
    for i, (s, p) in enumerate(lists):
        scal[i, : len(s)] = torch.tensor(s)
        prod[i, : len(s)] = torch.tensor(p)
        mask[i, : len(s)] = 0.0
    for _ in range(epochs):
        perm = torch.tensor(order.permutation(len(lists)))
        for k in range(0, len(perm), 32):
            j = perm[k : k + 32]
            loss = -torch.log_softmax(model(scal[j], prod[j]) + mask[j], 1)[:, 0].mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
    return model.eval()


def _truth_index(it: dict) -> int | None:
    e = it["ex"]
    return next(
        (
            i
            for i, r in enumerate(it["readings"][:TOP])
            if same_goal(r.task_type, r.params, e.task_type, e.params)
        ),
        None,
    )


def _fit_combine(model: Compat, tables: Tables, items: list[dict], steps: int = 300) -> np.ndarray:
    """The combiner's weights: listwise on the parser's readings where the true goal is among them."""
    rows = []
    with torch.no_grad():
        for it in items:
            k = _truth_index(it)
            rs = it["readings"][:TOP]
            if k is None or len(rs) < 2:
                continue
            feats = [
                pair_features(tables, it["sent"], it["men"], it["ms"], r.task_type, r.params) for r in rs
            ]
            g = model(
                torch.tensor(np.stack([f[0] for f in feats])), torch.tensor(np.stack([f[1] for f in feats]))
            )
            rows.append((torch.tensor(final_features([r.confidence for r in rs], g.numpy())), k))
    init = torch.tensor([10.0, 0, 0, 0, 0, 0, 0])  # the parser's own log score: its order
    w = init.clone().requires_grad_(True)
    opt = torch.optim.Adam([w], lr=0.05)
    for _ in range(steps):
        loss = torch.stack([-torch.log_softmax(x @ w, 0)[k] for x, k in rows]).mean()
        loss = loss + 1e-3 * ((w - init) ** 2).sum()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return w.detach().numpy()


def measure(reranker: Reranker | None, items: list[dict]) -> dict:
    """Top-1 exact of the parser's order and of the reranked order, and how often the truth is among the readings."""
    hit = among = 0
    for it in items:
        rs = it["readings"]
        if not rs:
            continue
        e = it["ex"]
        if reranker is not None:
            rs = reranker.rerank(it["sent"], it["men"], it["ms"], rs)
        hit += same_goal(rs[0].task_type, rs[0].params, e.task_type, e.params)
        among += _truth_index(it) is not None
    return {"exact": round(hit / len(items), 4), "truth_among_top": round(among / len(items), 4)}


def train(
    n: int = 6000,
    hidden: int = 64,
    epochs: int = 6,
    seed: int = 0,
    out: Path = WEIGHTS,
    cache: Path | None = None,
    product: bool = True,
) -> dict:
    torch.set_num_threads(1)
    random.seed(seed)
    t0, c0 = time.time(), time.process_time()
    parser = load_parser(
        LanguageConfig(rerank=False)
    )  # the parser's own order, which the reranker learns to revise
    tables = Tables.build(parser.encoder)
    path = cache / f"rerank-sets-{n}-{seed}.pkl" if cache else None
    if path is not None and path.exists():
        sets = pickle.loads(path.read_bytes())
    else:
        sets = {
            k: parse_generated(parser, generate(n if k != "held" else 1000, s + seed))
            for k, s in _SEEDS.items()
        }
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(pickle.dumps(sets))
    t_parse = time.time() - t0
    lists = _lists_compat(tables, sets["compat"], random.Random(seed))
    model = _fit_compat(lists, hidden, epochs, seed, product)
    combine = _fit_combine(model, tables, sets["combine"])
    reranker = Reranker(tables, model, combine, TOP)
    state = {"compat." + k: v.half() for k, v in model.state_dict().items()}
    state |= {"tables." + k: v.half() for k, v in tables.to_state().items()}
    state |= {
        "combine": torch.tensor(combine),
        "top": torch.tensor(TOP),
        "hidden": torch.tensor(hidden),
        "product": torch.tensor(int(product)),
    }
    out.parent.mkdir(parents=True, exist_ok=True)
    torch.save(state, out)
    meta = {
        "command": "python -m egoagent.language.train_rerank"
        + (f" --n {n}" if n != 6000 else "")
        + (f" --seed {seed}" if seed else ""),
        "generated_sentences": {k: len(v) for k, v in sets.items()},
        "generator_seeds": {k: s + seed for k, s in _SEEDS.items()},
        "hidden": hidden,
        "product": product,
        "epochs": epochs,
        "top": TOP,
        "combine_weights": [round(float(x), 4) for x in combine],
        "held_out_generated": {
            "parser": measure(None, sets["held"]),
            "reranked": measure(reranker, sets["held"]),
        },
        "seconds": {
            "parse": round(t_parse, 1),
            "total": round(time.time() - t0, 1),
            "cpu": round(time.process_time() - c0, 1),
        },
    }
    out.with_suffix(".json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--n", type=int, default=6000, help="generated descriptions for each of the two training sets"
    )
    ap.add_argument("--hidden", type=int, default=64)
    ap.add_argument("--epochs", type=int, default=6)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=WEIGHTS)
    ap.add_argument(
        "--cache", type=Path, default=None, help="keep the parsed generated sets here to retrain faster"
    )
    ap.add_argument("--no-product", action="store_true", help="g without the description-goal product vector")
    a = ap.parse_args(argv)
    print(json.dumps(train(a.n, a.hidden, a.epochs, a.seed, a.out, a.cache, not a.no_product)))


if __name__ == "__main__":
    main()
