"""ALFRED's object classes and the English names people use for them: the lexicon the parser finds mentions with.

Class names are exactly ALFRED's (``alfworld/gen/constants.py``, MIT licence). The surface names are general
knowledge of how people name household things, written by hand; plurals are generated. The tables are data, in
``egoagent/data/language/lexicon.json`` (read once, by ``lexicon_data``); this module is the name finder.
"""

from __future__ import annotations

import functools
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

LEXICON_FILE = Path(__file__).resolve().parent.parent / "data" / "language" / "lexicon.json"


@functools.cache
def lexicon_data() -> dict[str, Any]:
    """The lexicon's data file, read once: class sets, names, ambiguous names, plural rules and word lists."""
    data: dict[str, Any] = json.loads(LEXICON_FILE.read_text())
    return data


def _words(key: str) -> frozenset[str]:
    return frozenset(lexicon_data()[key])


def _classes(key: str) -> frozenset[str]:
    return frozenset(lexicon_data()["class_sets"][key])


# Objects an ALFRED task can ask to pick up (object_target), movable receptacles (mrecep_target), receptacles a
# task can end in (parent_target) and the lamps of the look-at task (toggle_target); facts from ALFRED.
PICKUPABLE: frozenset[str] = _classes("pickupable")
MOVABLE_RECEPTACLES: frozenset[str] = _classes("movable_receptacles")
RECEPTACLES: frozenset[str] = _classes("receptacles")
LAMPS: frozenset[str] = _classes("lamps")
SLICEABLE: frozenset[str] = _classes("sliceable")
HEATABLE: frozenset[str] = _classes("heatable")
COOLABLE: frozenset[str] = _classes("coolable")
CLEANABLE: frozenset[str] = _classes("cleanable")
# Appliances used on the way (not goal arguments of their task type): where heating, cooling, cleaning happen.
INSTRUMENTS: frozenset[str] = _classes("instruments")

# Class -> names, the first ones most usual. A name listed under two classes is ambiguous: the first class listed
# with it (in AMBIGUOUS) is the default reading, the others are alternatives.
NAMES: dict[str, tuple[str, ...]] = {c: tuple(n) for c, n in lexicon_data()["names"].items()}
# Names several classes answer to: default reading first, then the alternatives.
AMBIGUOUS: dict[str, tuple[str, ...]] = {n: tuple(c) for n, c in lexicon_data()["ambiguous"].items()}

_IRREGULAR: dict[str, str] = dict(lexicon_data()["irregular_plurals"])
_UNCOUNTABLE_PREFIX: tuple[str, ...] = tuple(lexicon_data()["uncountable_prefixes"])


def plural(name: str) -> str:
    """English plural of a (possibly multi-word) name: ``butter knife`` -> ``butter knives``."""
    if name in _IRREGULAR:
        return _IRREGULAR[name]
    if name.startswith(_UNCOUNTABLE_PREFIX):
        head, _, rest = name.partition(" of ")
        return f"{plural(head)} of {rest}"
    words = name.split()
    last = words[-1]
    if last in _IRREGULAR:
        p = _IRREGULAR[last]
    elif re.search(r"(s|x|z|ch|sh)$", last):
        p = last + "es"
    elif re.search(r"[^aeiou]y$", last):
        p = last[:-1] + "ies"
    elif last.endswith("fe"):
        p = last[:-2] + "ves"
    else:
        p = last + "s"
    return " ".join(words[:-1] + [p])


@dataclass(frozen=True)
class Mention:
    """A name of a known class in the text: character span, the classes it may mean (default first), plural."""

    start: int
    end: int
    text: str
    classes: tuple[str, ...]
    plural: bool

    @property
    def cls(self) -> str:
        return self.classes[0]


def _build_lexicon() -> dict[tuple[str, ...], tuple[tuple[str, ...], bool]]:
    lex: dict[tuple[str, ...], tuple[tuple[str, ...], bool]] = {}
    for cls, names in NAMES.items():
        for name in names:
            classes = AMBIGUOUS.get(name, (cls,))
            for form, is_pl in ((name, False), (plural(name), True)):
                key = tuple(form.split())
                if key not in lex or (not is_pl and lex[key][1]):
                    lex[key] = (classes, is_pl and form != name)
    return lex


LEXICON = _build_lexicon()
_PICKABLE_FOR_MERGE = PICKUPABLE - MOVABLE_RECEPTACLES
_MAX_WORDS = max(len(k) for k in LEXICON)
_WORD = re.compile(r"([a-z0-9]+)(?:'[a-z]*)?")


def words(text: str) -> list[tuple[str, int, int]]:
    """Lower-case words with their character spans; a possessive or contraction ending ("toilet's") is dropped.

    The spans index ``text`` itself: a character whose lower case is longer ("İ" is "i" and a dot) is left as it
    is, so that lower-casing does not shift the spans after it.
    """
    lower = "".join(c if len(c.lower()) != 1 else c.lower() for c in text)
    return [(m.group(1), m.start(1), m.end(1)) for m in _WORD.finditer(lower)]


_KNOWN_WORDS = frozenset(w for key in LEXICON for w in key)
# Everyday words a typo corrector must leave alone (they are one letter away from a name: place/plate, pick/sink).
COMMON_WORDS: frozenset[str] = _words("common_words")


def _edit1(a: str, b: str, limit: int) -> int:
    """Levenshtein distance of a and b, or limit + 1 if it exceeds limit."""
    if abs(len(a) - len(b)) > limit:
        return limit + 1
    prev = list(range(len(b) + 1))
    for i, ca in enumerate(a, 1):
        cur = [i] + [0] * len(b)
        for j, cb in enumerate(b, 1):
            cur[j] = min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (ca != cb))
        if min(cur) > limit:
            return limit + 1
        prev = cur
    return prev[-1]


@functools.lru_cache(maxsize=8192)
def correct(word: str) -> str:
    """A misspelt name ("tomatoe", "refridgerator", "countertp") -> the known word it is closest to, else itself."""
    if word in _KNOWN_WORDS or word in COMMON_WORDS or len(word) < 5 or not word.isalpha():
        return word
    limit = 1 if len(word) < 8 else 2
    # a verb form ("scrubbed", "polishing") is not a misspelt name that lacks its ending ("scrubber")
    ending = next((e for e in ("ed", "ing") if word.endswith(e)), "")
    best: list[tuple[int, str]] = []
    for k in _KNOWN_WORDS:
        if len(k) >= 4 and k[0] == word[0] and k.endswith(ending):
            d = _edit1(word, k, limit)
            if d <= limit:
                best.append((d, k))
    if not best:
        return word
    best.sort()
    ties = {LEXICON.get((k,), ((k,), False))[0] for d, k in best if d == best[0][0]}
    if len(ties) > 1:
        return word  # names of different classes equally close: do not guess
    return best[0][1]


# Words that may stand between the words of a name without changing what it names: colours, materials, shapes
# ("the small black table" is a small table, "a large metal spoon" a large spoon). At most two are passed over.
INNER_MODIFIERS: frozenset[str] = _words("inner_modifiers")
_MAX_INNER = 2
MATERIAL_NAMES: frozenset[str] = _words("material_names")


def _match_at(toks: list[tuple[str, int, int]], i: int) -> tuple[int, tuple[tuple[str, ...], bool]] | None:
    """The longest name starting at token ``i``: (index of its last token, lexicon entry), or None. A name's
    words are matched as they stand first; failing a name of two or more words, colour, material and shape words
    between its words are passed over."""
    for n in range(min(_MAX_WORDS, len(toks) - i), 0, -1):
        hit = LEXICON.get(tuple(t[0] for t in toks[i : i + n]))
        if hit is not None:
            if n > 1 or toks[i][0] in INNER_MODIFIERS:
                return i + n - 1, hit
            break
    else:
        hit = None
    # the words of the name with the modifiers inside it left out: "small [black] table"
    seq, j, skipped = [i], i + 1, 0
    while j < len(toks) and len(seq) < _MAX_WORDS:
        if toks[j][0] in INNER_MODIFIERS and skipped < _MAX_INNER:
            skipped += 1
        else:
            seq.append(j)
        j += 1
    for n in range(len(seq), 1, -1):
        if seq[n - 1] - i + 1 == n:
            break  # no modifier passed over: tried above
        loose = LEXICON.get(tuple(toks[k][0] for k in seq[:n]))
        if loose is not None:
            return seq[n - 1], loose
    return (i, hit) if hit is not None else None


def find_mentions(text: str) -> list[Mention]:
    """Every known name in ``text`` (typos of names corrected), longest match first, left to right, not overlapping."""
    toks = [(correct(w), a, b) for w, a, b in words(text)]
    out: list[Mention] = []
    i = 0
    while i < len(toks):
        found = _match_at(toks, i)
        if found is None:
            i += 1
            continue
        last, hit = found
        # a material that is also a name ("glass", "paper") right before another name is what that thing is made
        # of: "a glass bowl" is a bowl, "a paper plate" a plate
        if last == i and toks[i][0] in MATERIAL_NAMES and i + 1 < len(toks) and _match_at(toks, i + 1):
            i += 1
            continue
        start, end = toks[i][1], toks[last][2]
        out.append(Mention(start, end, text[start:end], hit[0], hit[1]))
        i = last + 1
    return _merge_containers(text, out)


# Words for a generic container that people name by what it holds ("a bottle of lotion", "a can of spray"): the
# content names the class. A bowl, box, cup or plate "of" something is a movable receptacle carrying it instead.
_CONTAINER_HEADS: frozenset[str] = _words("container_heads")
_OF = re.compile(r"^\s+of\s+(the\s+|some\s+)?$")


def _merge_containers(text: str, ms: list[Mention]) -> list[Mention]:
    """ "<bottle|can|jar|container> of <name>" -> one mention of the named content's classes (when it is a thing
    one picks up), spanning both names: "a bottle of cleaning spray" is a SprayBottle, not a glass bottle."""
    out: list[Mention] = []
    i = 0
    while i < len(ms):
        a = ms[i]
        b = ms[i + 1] if i + 1 < len(ms) else None
        if (
            b is not None
            and a.text.lower().split()[-1] in _CONTAINER_HEADS
            and _OF.match(text[a.end : b.start].lower())
            and b.cls in _PICKABLE_FOR_MERGE
        ):
            out.append(Mention(a.start, b.end, text[a.start : b.end], b.classes, a.plural))
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def without_names(text: str, mentions: list[Mention]) -> str:
    """``text`` with the named things blanked out, so that a cue word inside a name ("cleaning spray", "ice
    cream scoop") does not count as said."""
    out = list(text)
    for m in mentions:
        out[m.start : m.end] = " " * (m.end - m.start)
    return "".join(out)


_COMPAT = Path(__file__).resolve().parent.parent / "data" / "language" / "receptacle_objects.json"


@functools.lru_cache(maxsize=1)
def receptacle_objects() -> dict[str, frozenset[str]]:
    """Which object classes each receptacle class may hold in ALFRED (its ``VAL_RECEPTACLE_OBJECTS``, MIT)."""
    d = json.loads(_COMPAT.read_text())["receptacle_objects"]
    return {r: frozenset(v) for r, v in d.items()}


def fits(obj: str, recep: str) -> bool:
    """Can ``obj`` be put in or on ``recep`` in ALFRED (true for classes the table does not list)."""
    table = receptacle_objects()
    return recep not in table or obj in table[recep]


def all_classes() -> frozenset[str]:
    """Every class the lexicon can name."""
    return frozenset(NAMES)
