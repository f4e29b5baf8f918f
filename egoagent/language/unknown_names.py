"""Names the lexicon lacks: a noun phrase that names no known class, matched to classes by what they are.

People name things by words no lexicon lists in full: a kind ("the fruit"), a rarer synonym, what the thing is
for ("the thing you water plants with"). ``UnknownNames.find(text, mentions)`` takes each noun phrase after a
determiner that overlaps no name the lexicon found, encodes it with the frozen MiniLM encoder (mean-pooled, as a
sentence on its own), and compares it with each class's names and glosses (``glosses.GLOSSES``) and with what a
room holds that no task names (``glosses.NOT_TARGETS``: a window, the floor). A phrase whose best class is near
enough, and nearer than any of those, becomes a mention of its nearest classes (best first), which the parser
then reads like any other name: the role head says what it does in the text, the receptacle table and the rooms'
co-occurrence rank its classes, and the other classes are kept as alternative readings for perception to settle.

The gloss embeddings are computed once, when the matcher is built; a phrase's embedding is cached, so a parse
encodes only the few phrases it has not met before.
"""

from __future__ import annotations

import functools
import re

import numpy as np
import torch

from egoagent.language.glosses import GLOSSES, NOT_TARGETS
from egoagent.language.model import CUES, mean_pooled
from egoagent.language.vocab import COMMON_WORDS, NAMES, Mention, words

# Words that end a noun phrase (prepositions, conjunctions, pronouns, adverbs of place) or are not part of one.
_BOUNDARY = frozenset(
    """in into on onto to from with at by near next under underneath beneath inside of off out over beside besides
    behind above below then and or nor before after for that which who whom whose so until till it its it's is are
    was were be been being while where when back up down away there here you your i we he she they them him her
    as but using across between toward towards through around against along atop upon without within than if
    please now again also just then once first finally afterwards quickly carefully""".split()
)
_DETERMINERS = frozenset("the a an some your this these those another".split())
# Phrases that are a place in the room or a part of something, not a thing: not worth encoding.
_NOT_THINGS = frozenset(
    """room left right side top bottom middle front back end way floor wall corner area edge center centre door
    time rest other same first second third last one ones next spot place surface ground kitchen bathroom
    bedroom house home hallway goal task job step aim objective purpose instructions water air hand hands""".split()
)
# Parts of a thing (a lid, a handle, the foot of the bed) and pieces of one (a slice): not a thing of a class.
_PARTS = frozenset("lid handle knob cover base foot head leg arm seat door bar tray".split())
# A word that says a state change, a piece or a count ("the heated slice", "a cold piece") says nothing of the class.
_NOT_NAME = re.compile("|".join(CUES[k] for k in ("heat", "cool", "clean", "slice", "two")))
# Heads that say nothing of the thing but a clause after them does: "the thing you water plants with".
_GENERIC = frozenset("thing things item items object objects stuff".split())
_MAX_WORDS = 3
_MAX_CLAUSE = 5
# A phrase matches a class whose best cosine (over the class's names and glosses) is at least this, and within
# this margin of the best class to be kept as an alternative (at most this many classes).
MIN_SIMILARITY = 0.5
ALT_MARGIN = 0.06
MAX_CLASSES = 3
# Only the first names of a class are embedded beside its glosses (the rest are variants of them).
_NAMES_PER_CLASS = 4


def noun_phrases(text: str, mentions: list[Mention]) -> list[tuple[int, int]]:
    """Character spans of the noun phrases after a determiner that overlap no known name: up to three words, up
    to a boundary word or punctuation; a generic head ("the thing") takes the clause after it."""
    toks = words(text)
    taken = [(m.start, m.end) for m in mentions]

    def named(a: int, b: int) -> bool:
        return any(a < e and s < b for s, e in taken)

    out: list[tuple[int, int]] = []
    i = 0
    while i < len(toks):
        if toks[i][0] not in _DETERMINERS:
            i += 1
            continue
        j = i + 1
        phrase: list[int] = []
        clause = False
        while j < len(toks):
            w, a, b = toks[j]
            gap = text[toks[j - 1][2] : a]
            if gap.strip(" -'"):  # punctuation between the words ends the phrase
                break
            if named(a, b):
                phrase = []  # the phrase holds a known name: the lexicon reads it
                break
            limit = _MAX_WORDS + (_MAX_CLAUSE if clause else 0)
            if len(phrase) >= limit:
                break
            if w in _BOUNDARY and not clause:
                break
            if (
                w in _BOUNDARY
                and clause
                and w not in ("you", "that", "which", "to", "for", "with", "from", "used")
            ):
                break
            phrase.append(j)
            if w in _GENERIC:
                clause = True
            j += 1
        # the words that could name a thing: none of a state, piece, count, part, place or everyday word
        content = [
            k for k in phrase if not _NOT_NAME.fullmatch(toks[k][0]) and toks[k][0] not in COMMON_WORDS
        ]
        if clause and content:
            content = phrase  # "the thing you drink from": the clause says what it is
        if content and not all(toks[k][0] in _NOT_THINGS | _GENERIC | _PARTS for k in content):
            out.append((toks[content[0]][1], toks[content[-1]][2]))
        i = max(j, i + 1)
    return out


class UnknownNames:
    """Matches noun phrases the lexicon lacks to ALFRED classes by the frozen encoder's embeddings."""

    def __init__(self, tokenizer, model) -> None:  # noqa: ANN001 (the encoder's Hugging Face objects)
        self.tokenizer, self.model = tokenizer, model
        texts: list[str] = []
        owner: list[int] = []
        self.classes = sorted(GLOSSES)
        for k, c in enumerate(self.classes):
            for t in (*NAMES[c][:_NAMES_PER_CLASS], *GLOSSES[c]):
                texts.append(t)
                owner.append(k)
        n_cls = len(self.classes)
        for t in NOT_TARGETS:
            texts.append(t)
            owner.append(n_cls)
        emb = self._encode(texts)
        self._emb = emb
        self._owner = np.array(owner)
        self._n = n_cls + 1
        # each class as the mean of its names' and glosses' embeddings: which classes are alike
        cent = np.stack([emb[self._owner == k].mean(0) for k in range(n_cls)])
        cent /= np.linalg.norm(cent, axis=1, keepdims=True)
        self._alike = cent @ cent.T
        self._index = {c: k for k, c in enumerate(self.classes)}

    def alike(self, cls: str, min_similarity: float) -> list[tuple[str, float]]:
        """The other classes whose glosses are near ``cls``'s (cosine at least ``min_similarity``), nearest first:
        what a person may call by ``cls``'s name ("pan" for a pot, "drawer" for a cabinet)."""
        k = self._index.get(cls)
        if k is None:
            return []
        row = self._alike[k]
        return [
            (self.classes[j], float(row[j])) for j in np.argsort(-row) if j != k and row[j] >= min_similarity
        ]

    @torch.inference_mode()
    def _encode(self, texts: list[str]) -> np.ndarray:
        enc = self.tokenizer(texts, return_tensors="pt", padding=True, truncation=True, max_length=48)
        return mean_pooled(self.model(**enc).last_hidden_state, enc["attention_mask"]).astype(np.float32)

    @functools.lru_cache(maxsize=4096)  # noqa: B019 (one matcher per loaded parser, kept for the process)
    def classes_of(self, phrase: str) -> tuple[tuple[str, float], ...]:
        """The classes ``phrase`` names, nearest first with their cosines; empty if it names none."""
        sims = self._emb @ self._encode([phrase])[0]
        best = np.full(self._n, -1.0, dtype=np.float32)
        np.maximum.at(best, self._owner, sims)
        cls_best, not_target = best[:-1], float(best[-1])
        top = float(cls_best.max())
        if top < MIN_SIMILARITY or not_target >= top:
            return ()
        order = np.argsort(-cls_best)[:MAX_CLASSES]
        return tuple((self.classes[k], float(cls_best[k])) for k in order if cls_best[k] >= top - ALT_MARGIN)

    def find(self, text: str, mentions: list[Mention]) -> list[Mention]:
        """``mentions`` with a mention added for each noun phrase the lexicon lacks that names a class, in order."""
        extra = []
        for a, b in noun_phrases(text, mentions):
            phrase = re.sub(r"\s+", " ", text[a:b].lower())
            hits = self.classes_of(phrase)
            if hits:
                last = phrase.split()[-1]
                plural = last.endswith("s") and not last.endswith("ss") and len(last) > 3
                extra.append(Mention(a, b, text[a:b], tuple(c for c, _ in hits), plural))
        if not extra:
            return mentions
        return sorted([*mentions, *extra], key=lambda m: m.start)
