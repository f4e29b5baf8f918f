"""Rerank the parser's readings: a small scorer of (description, candidate goal) pairs on frozen MiniLM features.

Each candidate goal is rendered from canonical parts, as the generator words a goal: a sentence for its task type
("put a heated thing in a place") and a phrase for each class it names ("the mug"). Their MiniLM embeddings are
computed once, at training time, and shipped with the scorer (``rerank.pt``), so a parse encodes nothing more than
the description. The compatibility scorer ``g`` reads the description's sentence embedding against the candidate's
parts (products and cosines), and for each argument whether and how the text names its class (the name's own
contextual embedding against the class phrase's); it is trained on generated descriptions only, each against its
true goal and near-miss goals (another task type, a confusable class, sliced or not, another place). The final
score adds ``g`` to the parser's log score with weights fitted on the parser's own readings of other generated
descriptions. ``Reranker.rerank`` reorders a list of readings; the parser's order stands when there is one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import torch
from torch import nn

from egoagent.catalogue import TaskParams
from egoagent.language.generate import PARSED_TYPES
from egoagent.language.model import DIM
from egoagent.language.vocab import LAMPS, NAMES, PICKUPABLE, RECEPTACLES, Mention

if TYPE_CHECKING:
    from egoagent.language.readings import Reading

WEIGHTS = Path(__file__).resolve().parent.parent / "data" / "language" / "rerank.pt"
ARGS = ("object_target", "object2_target", "parent_target", "mrecep_target", "toggle_target")
CLASSES: tuple[str, ...] = tuple(sorted(PICKUPABLE | RECEPTACLES | LAMPS))
# The task type said with placeholders, in the generator's imperative voice; sliced adds "a slice of".
_TYPE_SENTENCE = {
    "pick_and_place_simple": "put {o} in a place",
    "pick_two_obj_and_place": "put {o} and another one like it in a place",
    "look_at_obj_in_light": "examine {o} under the light of a lamp",
    "pick_clean_then_place_in_recep": "clean {o} and put it in a place",
    "pick_heat_then_place_in_recep": "heat {o} and put it in a place",
    "pick_cool_then_place_in_recep": "cool {o} and put it in a place",
    "pick_and_place_with_movable_recep": "put {o} in a container and put the container in a place",
    "pick_two_diff_obj_and_place": "put {o} and another thing in a place",
    "pick_clean_and_heat_then_place_in_recep": "clean and heat {o} and put it in a place",
    "pick_clean_and_cool_then_place_in_recep": "clean and cool {o} and put it in a place",
    "pick_heat_and_cool_then_place_in_recep": "heat and then cool {o} and put it in a place",
}
N_ARG = 6  # per argument: in the type, named (usual sense), named (other sense), unnamed, two cosines
N_SCALAR = 4 + len(PARSED_TYPES) + N_ARG * len(ARGS)
N_FINAL = 7  # log score, log score over the best's, rank (one-hot, 0, 1, 2, 3+), g


def type_sentence(task: str, sliced: bool) -> str:
    """The canonical sentence of a task type, sliced or not."""
    return _TYPE_SENTENCE[task].format(o="a slice of something" if sliced else "something")


def class_phrase(cls: str) -> str:
    """The canonical phrase of a class: its usual name."""
    return "the " + NAMES[cls][0]


def canonical(task: str, p: TaskParams) -> str:
    """A whole candidate goal as one sentence (for traces and tests; the scorer uses its parts' embeddings)."""
    o = ("a slice of " if p.object_sliced else "the ") + NAMES[p.object_target or "Apple"][0]
    s = _TYPE_SENTENCE[task].format(o=o)
    if p.mrecep_target:
        s = s.replace("a container", class_phrase(p.mrecep_target)).replace("the container", "it")
    if p.object2_target:
        s = s.replace("another thing", class_phrase(p.object2_target))
    if p.toggle_target:
        s = s.replace("a lamp", class_phrase(p.toggle_target))
    if p.parent_target:
        s = s.replace("a place", class_phrase(p.parent_target))
    return s


@dataclass
class Tables:
    """Embeddings of the canonical parts: per (type, sliced) a pooled sentence; per class a pooled phrase and the
    contextual state of its name."""

    type_emb: np.ndarray  # [len(PARSED_TYPES) * 2, DIM]
    cls_pooled: np.ndarray  # [len(CLASSES), DIM]
    cls_name: np.ndarray  # [len(CLASSES), DIM]

    @classmethod
    def build(cls, encoder) -> Tables:  # type: ignore[no-untyped-def]
        sents = [type_sentence(t, s) for t in PARSED_TYPES for s in (False, True)]
        t_emb, _ = encoder.features(sents, [[] for _ in sents])
        phrases = [class_phrase(c) for c in CLASSES]
        spans = [[Mention(4, len(p), p[4:], (c,), False)] for p, c in zip(phrases, CLASSES, strict=True)]
        pooled, per = encoder.features(phrases, spans)
        return cls(t_emb, pooled, np.concatenate(per))

    def to_state(self) -> dict[str, torch.Tensor]:
        return {
            "type_emb": torch.tensor(self.type_emb),
            "cls_pooled": torch.tensor(self.cls_pooled),
            "cls_name": torch.tensor(self.cls_name),
        }

    @classmethod
    def from_state(cls, state: dict[str, torch.Tensor]) -> Tables:
        return cls(*(state[k].float().numpy() for k in ("type_emb", "cls_pooled", "cls_name")))


_CLS_INDEX = {c: i for i, c in enumerate(CLASSES)}


def pair_features(
    tables: Tables,
    sent: np.ndarray,
    mention_emb: np.ndarray,
    mentions: Sequence[Mention],
    task: str,
    p: TaskParams,
) -> tuple[np.ndarray, np.ndarray]:
    """The compatibility scorer's input for one (description, candidate) pair: scalars and the product vector
    (the description's embedding times the candidate's composed embedding)."""
    ti = PARSED_TYPES.index(task)
    t = tables.type_emb[2 * ti + int(p.object_sliced)]
    parts = [t]
    scal = [float(sent @ t), float(p.object_sliced), float(len(mentions)) / 4, 1.0]
    scal += [1.0 if k == ti else 0.0 for k in range(len(PARSED_TYPES))]
    for a in ARGS:
        c = getattr(p, a)
        if not c or c not in _CLS_INDEX:
            scal += [0.0] * N_ARG
            continue
        k = _CLS_INDEX[c]
        parts.append(tables.cls_pooled[k])
        usual = any(m.cls == c for m in mentions)
        other = not usual and any(c in m.classes for m in mentions)
        name_cos = float((mention_emb @ tables.cls_name[k]).max()) if len(mentions) else 0.0
        scal += [
            1.0,
            float(usual),
            float(other),
            float(not usual and not other),
            float(sent @ tables.cls_pooled[k]),
        ]
        scal.append(name_cos)
    comp = np.sum(parts, 0)
    comp = comp / (np.linalg.norm(comp) + 1e-6)
    return np.array(scal, dtype=np.float32), (sent * comp).astype(np.float32)


class Compat(nn.Module):
    """g: how well a candidate goal fits a description, from ``pair_features``."""

    def __init__(self, hidden: int = 64, product: bool = True) -> None:
        super().__init__()
        self.product = product
        self.net = nn.Sequential(
            nn.Linear(N_SCALAR + (DIM if product else 0), hidden), nn.ReLU(), nn.Linear(hidden, 1)
        )

    def forward(self, scal: torch.Tensor, prod: torch.Tensor) -> torch.Tensor:
        x = torch.cat([scal, prod * 10.0], -1) if self.product else scal
        return self.net(x).squeeze(-1)


def final_features(confidences: Sequence[float], g: np.ndarray) -> np.ndarray:
    """The combiner's input per candidate: the parser's log score, against the best's, the rank, and g."""
    logs = np.array([math.log(max(c, 1e-12)) for c in confidences], dtype=np.float32)
    rows = []
    for r, (lc, gv) in enumerate(zip(logs, g, strict=True)):
        rank = [0.0] * 4
        rank[min(r, 3)] = 1.0
        rows.append([lc / 10, (lc - logs[0]) / 10, *rank, float(gv)])
    return np.array(rows, dtype=np.float32).reshape(len(confidences), N_FINAL)


class Reranker:
    """The compatibility scorer, its tables and the combiner's weights, loaded from ``rerank.pt``."""

    def __init__(self, tables: Tables, compat: Compat, combine: np.ndarray, top: int) -> None:
        self.tables = tables
        self.compat = compat.eval()
        self.combine = combine
        self.top = top

    @classmethod
    def load(cls, path: Path = WEIGHTS) -> Reranker:
        state = torch.load(path, map_location="cpu", weights_only=True)
        compat = Compat(int(state["hidden"]), bool(int(state.get("product", torch.tensor(1)))))
        compat.load_state_dict({k[7:]: v.float() for k, v in state.items() if k.startswith("compat.")})
        tables = Tables.from_state({k[7:]: v for k, v in state.items() if k.startswith("tables.")})
        return cls(tables, compat, state["combine"].float().numpy(), int(state["top"]))

    @torch.no_grad()
    def scores(
        self,
        sent: np.ndarray,
        mention_emb: np.ndarray,
        mentions: Sequence[Mention],
        readings: Sequence[Reading],
    ) -> np.ndarray:
        """The combined score of each of ``readings`` (best first by the parser)."""
        feats = [
            pair_features(self.tables, sent, mention_emb, mentions, r.task_type, r.params) for r in readings
        ]
        g = self.compat(
            torch.tensor(np.stack([f[0] for f in feats])), torch.tensor(np.stack([f[1] for f in feats]))
        ).numpy()
        return final_features([r.confidence for r in readings], g) @ self.combine

    def rerank(
        self, sent: np.ndarray, mention_emb: np.ndarray, mentions: Sequence[Mention], readings: list[Reading]
    ) -> list[Reading]:
        """``readings`` with the first ``top`` reordered by the combined score (the rest keep their order)."""
        if len(readings) < 2:
            return readings
        head = readings[: self.top]
        s = self.scores(sent, mention_emb, mentions, head)
        order = sorted(range(len(head)), key=lambda i: (-float(s[i]), i))
        # each reordered reading's confidence: its share of the combined scores' softmax, scaled to the parser's
        # total over them (so a sure parse stays sure); the readings after them are capped below the last one
        e = np.exp(s - s.max())
        mass = sum(r.confidence for r in head)
        out = [replace(head[i], confidence=float(mass * e[i] / e.sum())) for i in order]
        floor = out[-1].confidence
        return out + [replace(r, confidence=min(r.confidence, floor)) for r in readings[self.top :]]
