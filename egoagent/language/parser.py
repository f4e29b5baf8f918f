"""Parse a free-form task description into an ALFRED task type, its parameters and the PDDL goal.

``load_parser()`` loads the MiniLM encoder and the trained heads once; ``Parser.parse(text)`` finds the object names
the vocabulary knows, asks the heads for the task type, sliced and each name's role, and picks the best consistent
reading (each required parameter filled by a name of a fitting class). Other readings come back as alternatives.
A universal or negative description ("put every egg in the fridge", "make sure no drawer is open") is read by the
rules of ``egoagent.language.universal`` instead, ahead of the model.

Parsing is linear in the text: a description longer than ``MAX_CHARS`` characters is refused (``UserError``) before
any work is done on it, each step after that does a bounded amount of work per word or per name, and each role is
filled from at most ``_ROLE_CANDIDATES`` names, so the search over readings does not grow with the text.
"""

from __future__ import annotations

import functools
import itertools
import math
import re

import numpy as np
import torch

from egoagent.catalogue import TaskParams, alfred_goal
from egoagent.errors import UserError
from egoagent.language.config import LanguageConfig
from egoagent.language.context import best_reading
from egoagent.language.generate import PARSED_TYPES, ROLES
from egoagent.language.model import (
    CUES,
    DIM,
    SAID_BY_USE,
    STATE_WORDS,
    Encoder,
    Featurized,
    HeadEnsemble,
    Heads,
    featurize,
)
from egoagent.language.precheck import MAX_CHARS as MAX_CHARS  # re-exported: the limit's old home
from egoagent.language.precheck import check_description as check_description
from egoagent.language.precheck import check_readable
from egoagent.language.readings import ParseResult, Reading
from egoagent.language.rerank import WEIGHTS as RERANK_WEIGHTS
from egoagent.language.rerank import Reranker
from egoagent.language.universal import read_universal
from egoagent.language.unknown_names import UnknownNames
from egoagent.language.vocab import (
    CLEANABLE,
    COMMON_WORDS,
    COOLABLE,
    HEATABLE,
    LAMPS,
    MOVABLE_RECEPTACLES,
    PICKUPABLE,
    RECEPTACLES,
    SLICEABLE,
    Mention,
    fits,
    without_names,
)

# Which roles each task type fills, and which classes may fill them.
_ROLE_PARAM = {
    "object": "object_target",
    "object2": "object2_target",
    "parent": "parent_target",
    "mrecep": "mrecep_target",
    "toggle": "toggle_target",
}
_TYPE_ROLES: dict[str, tuple[str, ...]] = {
    "look_at_obj_in_light": ("object", "toggle"),
    "pick_and_place_with_movable_recep": ("object", "mrecep", "parent"),
    "pick_two_diff_obj_and_place": ("object", "object2", "parent"),
}
_FITS = {
    "object": PICKUPABLE,
    "object2": PICKUPABLE,
    "parent": RECEPTACLES,
    "mrecep": MOVABLE_RECEPTACLES,
    "toggle": LAMPS,
}
_COMBINED = {
    "pick_clean_and_heat_then_place_in_recep": ("clean", "heat"),
    "pick_clean_and_cool_then_place_in_recep": ("clean", "cool"),
    "pick_heat_and_cool_then_place_in_recep": ("heat", "cool"),
}
_SINGLE = {
    "pick_heat_then_place_in_recep": "heat",
    "pick_cool_then_place_in_recep": "cool",
    "pick_clean_then_place_in_recep": "clean",
}
_CHANGEABLE = {"heat": HEATABLE, "cool": COOLABLE, "clean": CLEANABLE}
_APPLIANCES = {
    "heat": {"Microwave", "StoveBurner"},
    "cool": {"Fridge"},
    "clean": {"SinkBasin", "BathtubBasin"},
}
_MISFIT = 0.05  # a reading that puts an object where ALFRED never puts it counts this much less
_CONTEXT_MARGIN = (
    1.5  # the rooms must favour another reading of an ambiguous name this much to overrule its usual one
)
# A look-at reading needs a word of looking or of light ("examine", "lamp", "turn on"): without one, a sentence
# whose place the vocabulary lacks ("put a towel near the television") is not a look-at task.
_LOOK_OR_LIGHT = re.compile(CUES["look"] + "|" + CUES["light"])
# English's "a <container> with/holding <thing> (in it)": the container carries the thing. Between the two names
# only articles, counts, adjectives and "slice of" may stand (at most three words, none a conjunction or place word).
_CARRIES = re.compile(
    r"^\s*(with|containing|holding|carrying|filled with|that (has|holds|contains|carries)|which (has|holds|contains))"
    r"((\s+(?!(and|then|to|in|on|into|onto|from|at|by|near|next)\b)[\w'-]+){0,3})?\s*$"
)
# How many names, the likeliest by the role head, may fill each role: the readings searched stay a few dozen.
_ROLE_CANDIDATES = 4
_CARRIES_WEIGHT = 0.1  # how much less another task type counts when a container is said to carry the object
# How much a reading counts for each role no name fills (the lamp is often left unsaid: "in the light").
_UNNAMED = {"toggle": 0.5}
_UNNAMED_ROLE = 0.1
# A name the role head all but rules out of a role does not fill it (the role is left unnamed instead): forced in,
# every reading would score next to nothing and the choice among them would be arbitrary.
_RULED_OUT = 1e-4
_UNNAMED_ORDER = ("object", "object2", "mrecep", "parent", "toggle")
_ART = r"(\s+(a|an|the|your|one|some))?(\s+(?!(and|then|to|in|on|into|onto|from|at|by|near|next|with)\b)[a-z'-]+)?"
# "<thing> (slice) in a <container> in/on the <place>": the container is a stop on the way, so it carries the thing.
_IN_CONTAINER = re.compile(
    r"^(\s+(slices?|pieces?|wedges?|chunks?|halves|half))?\s+(in|on|into|onto|inside|inside of|on top of)"
    + _ART
    + r"\s*$"
)
_THEN_PLACE = re.compile(r"^\s*,?\s*(in|on|into|onto|inside|to|on top of|in to|over to)" + _ART + r"\s*$")
# "<thing> and <container>" (or the other way round) taken to one place: the container carries the thing.
_AND = re.compile(r"^\s*,?\s*(and|&|plus|as well as|along with|together with)(\s+(a|an|the|some|one))?\s*$")
# "under the sink" as a destination is the cabinet below it (the same for a counter).
_UNDER = re.compile(r"\b(under|underneath|beneath|below)\s+(the\s+|a\s+)?$")
_UNDER_FIXTURES = {"SinkBasin", "CounterTop", "BathtubBasin"}
# "the drawer of the desk", "the shelf in the cabinet": the second name says which drawer or shelf is meant.
_PART_OF = re.compile(r"^\s+(of|in|on|under|beneath|below|inside)(\s+(the|a|an|your))?\s*$")
_PARTS = {"Drawer", "Shelf", "Cabinet"}
_KNIVES = {"Knife", "ButterKnife"}
_OBJECT2 = ROLES.index("object2")
_CUT = re.compile(CUES["slice"])
_CHANGE_UNDONE = 0.3  # how much less the plain placing counts when the text says a state change
_OWN_APPLIANCE = 0.2  # how much less a reading counts whose final place is the appliance of its own change
_OWN = {"heat": "Microwave", "cool": "Fridge"}  # (a cleaned thing may well end in a sink or a tub)
_KNIFE_AS_TOOL = 0.1  # how much less a knife counts as the object when the text cuts a named sliceable thing
_PRIOR_OVERRULES = False  # whether the rooms' class frequencies alone may overrule a name's usual reading
# "put a pan in the fridge and take it out": the appliance is left again, so it is a stop on the way (the change is
# made there) and not the final place, which the text leaves unsaid
_LEFT_AGAIN = re.compile(
    r"^[\s,]*(and\s+|then\s+|and then\s+)?(take|get|pull|remove|bring|lift)\s+(it|them|the\s+[a-z]+)\s+"
    r"(back\s+)?out\b"
)
_CHANGE_OF = {"Fridge": "cool", "Microwave": "heat"}
# "... from the tub, then put it back": with no other place said, back where it came from
_PUT_BACK = re.compile(r"\b(put|place|set|bring|return|take)\s+(it|them)\s+back\s*([.!;,]|$)")
_FROM = re.compile(r"\b(from|off|out of)\s+(the\s+|a\s+|an\s+|your\s+)?$")
# you set a mug "under the coffee maker": that is putting it in the machine
_UNDER_MACHINE = {"CoffeeMachine"}
# Classes like a named one (glosses' cosine at least this), at most this many, each counting this much less, are
# alternative readings of the name for perception to settle
_ALIKE_SIMILARITY = 0.6
_ALIKE_CLASSES = 2
_ALIKE_WEIGHT = 0.02
# How many ways of filling each task type's roles with names are read: the best one, and the next ones as
# alternative readings ("the knife on the plate": which is moved) for the scene to settle.
_ASSIGNMENTS = 3
_LEFT_OUT = 0.2  # how much less a reading counts that moves one of two things the text joins by "and"


def _unnamed_candidates(task: str, role: str, vals: dict[str, str], named: list[str]) -> list[str]:
    """The classes an unnamed role may take, given the classes already chosen for the task's other roles: they
    fit ALFRED's receptacle table, can undergo the task's change, and are none of the things named."""
    obj, parent = vals.get("object_target"), vals.get("parent_target")
    holder = vals.get("mrecep_target") or parent
    taken = set(named) | set(vals.values())
    if role == "toggle":
        return sorted(LAMPS)
    if role in ("object", "object2"):
        pool = _CHANGEABLE.get(_SINGLE.get(task, ""), PICKUPABLE)
        out = [c for c in sorted(pool) if c not in taken and (holder is None or fits(c, holder))]
    elif role == "mrecep":
        out = [
            c
            for c in sorted(MOVABLE_RECEPTACLES - taken)
            if (obj is None or fits(obj, c)) and (parent is None or fits(c, parent))
        ]
    else:  # the final place: not a movable receptacle nor the appliance the change is made with
        inner = vals.get("mrecep_target") or obj
        skip = (
            _APPLIANCES.get(_SINGLE.get(task, ""), set()) | MOVABLE_RECEPTACLES | {"Toaster", "CoffeeMachine"}
        )
        out = [c for c in sorted(RECEPTACLES - taken - skip) if inner is None or fits(inner, c)]
    return out or sorted(_FITS[role])


# The state-change verbs of five letters or more, by change: a word one slip away from one of them (a letter
# wrong, missing, added, or two swapped: "rinesd", "claened") says that change, unless it is a known word.
_STATE_FORMS = {
    "heat": "heated heating warmed warming microwaved microwaving cooked cooking".split(),
    "cool": "cooled cooling chill chilled chilling refrigerate refrigerated freeze frozen colder".split(),
    "clean": "clean cleaned cleaning washed washing rinse rinsed rinsing scrubbed scrubbing".split(),
}
_FORM_KIND = {w: k for k, ws in _STATE_FORMS.items() for w in ws}


def _one_slip(a: str, b: str) -> bool:
    """Whether ``a`` and ``b`` differ by one edit or one swap of neighbouring letters (and are not equal)."""
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return len(diff) == 1 or (
            len(diff) == 2
            and diff[1] == diff[0] + 1
            and a[diff[0]] == b[diff[1]]
            and a[diff[1]] == b[diff[0]]
        )
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    i = next((j for j in range(len(short)) if short[j] != long_[j]), len(short))
    return short[i:] == long_[i + 1 :]


def changes_said(unnamed: str, low: str = "") -> dict[str, bool]:
    """Which state changes a text says: by the cue words outside its names (``unnamed``: the names blanked out),
    by a slip of one of them, or by the use of the appliance (``low``: the text in lower case, names in place)."""
    said = {k: bool(r.search(unnamed) or SAID_BY_USE[k].search(low)) for k, r in STATE_WORDS.items()}
    for w in set(re.findall(r"[a-z]{5,}", unnamed)):
        if w in COMMON_WORDS or w in _FORM_KIND:
            continue
        kinds = {k for f, k in _FORM_KIND.items() if _one_slip(w, f)}
        if len(kinds) == 1:
            said[kinds.pop()] = True
    return said


def _holds(container: Mention, thing: Mention) -> bool:
    return (
        container.cls in MOVABLE_RECEPTACLES
        and thing.cls in PICKUPABLE
        and thing.cls != container.cls
        and any(fits(o, c) for o in thing.classes for c in container.classes)
    )


def _carrier(text: str, ms: list[Mention]) -> int | None:
    """The mention index of a movable receptacle the text says carries a pickable thing, or None: "a mug with a
    pencil (in it)", "a pencil in a mug on the desk", "a mug and a pencil (to the desk)"."""
    low = text.lower()

    def place_after(j: int) -> bool:  # a fixed receptacle is named next: where the two go
        return j + 1 < len(ms) and ms[j + 1].cls in RECEPTACLES and ms[j + 1].cls not in MOVABLE_RECEPTACLES

    for i in range(len(ms) - 1):
        a, b = ms[i], ms[i + 1]
        if _holds(a, b) and _CARRIES.match(low[a.end : b.start]):
            return i
        if (
            _holds(b, a)
            and _IN_CONTAINER.match(low[a.end : b.start])
            and place_after(i + 1)
            and _THEN_PLACE.match(low[b.end : ms[i + 2].start])
        ):
            return i + 1
        if _AND.match(low[a.end : b.start]) and place_after(i + 1):
            if _holds(a, b):
                return i
            if _holds(b, a):
                return i + 1
    return None


def _conjoined_things(text: str, ms: list[Mention], cut: bool) -> frozenset[tuple[int, int]]:
    """Pairs of names (both ways) of two different things to pick up joined by "and" ("a book and a tissue box"),
    neither a container that could carry the other, nor a knife beside a thing the text cuts (the tool)."""
    low = text.lower()
    out = set()
    for i in range(len(ms) - 1):
        a, b = ms[i], ms[i + 1]
        if (
            a.cls in PICKUPABLE
            and b.cls in PICKUPABLE
            and a.cls != b.cls
            and not _holds(a, b)
            and not _holds(b, a)
            and not (cut and {a.cls, b.cls} & _KNIVES)
            and _AND.match(low[a.end : b.start])
        ):
            out |= {(i, i + 1), (i + 1, i)}
    return frozenset(out)


def _landmarks(text: str, ms: list[Mention]) -> list[int]:
    """Names that only say which drawer, shelf or cabinet is meant ("the bottom drawer of the desk")."""
    low = text.lower()
    return [
        i + 1
        for i in range(len(ms) - 1)
        if ms[i].cls in _PARTS
        and ms[i + 1].cls in RECEPTACLES
        and ms[i + 1].cls not in _PARTS | MOVABLE_RECEPTACLES
        and _PART_OF.match(low[ms[i].end : ms[i + 1].start])
    ]


def _under_fixture(text: str, m: Mention) -> bool:
    """Whether the place named is "under the sink" (or counter): the cabinet below it is meant."""
    return m.cls in _UNDER_FIXTURES and bool(_UNDER.search(text[max(0, m.start - 24) : m.start].lower()))


def _type_roles(task_type: str) -> tuple[str, ...]:
    return _TYPE_ROLES.get(task_type, ("object", "parent"))


def _passes_through(task: str, ms: list[Mention], picks: dict[str, int]) -> bool:
    """Whether the object goes by the appliance of the task's change on its way (it is named, not as the goal)."""
    used = set(picks.values())
    return any(m.cls in _APPLIANCES[_SINGLE[task]] and i not in used for i, m in enumerate(ms))


def _neg_role_p(p_role: np.ndarray, role: int, i: int) -> float:
    """The sort key of a name for a role: its role probability, highest first."""
    return -float(p_role[i, role])


def _compatible(role: str, cls: str, picks: dict[str, int], ms: list[Mention]) -> bool:
    """Whether ``cls`` in ``role`` fits some reading of the other picked names (ALFRED's receptacle table)."""

    def others(r: str) -> tuple[str, ...]:
        i = picks.get(r, -1)
        return ms[i].classes if i >= 0 else ()

    if role in ("object", "object2"):
        holder = others("mrecep") or others("parent")
        return not holder or any(fits(cls, h) for h in holder)
    if role == "mrecep":
        ok_obj = not others("object") or any(fits(o, cls) for o in others("object"))
        return ok_obj and (not others("parent") or any(fits(cls, p) for p in others("parent")))
    if role == "parent":
        inner = others("mrecep") or others("object")
        return not inner or any(fits(o, cls) for o in inner)
    return True


class Parser:
    """Description -> ParseResult with the loaded encoder and heads."""

    def __init__(
        self,
        encoder: Encoder,
        heads: Heads | HeadEnsemble,
        config: LanguageConfig,
        reranker: Reranker | None = None,
    ) -> None:
        self.encoder = encoder
        self.heads = (heads if isinstance(heads, HeadEnsemble) else HeadEnsemble([heads])).eval()
        self.config = config
        self.reranker = reranker

    @functools.cached_property
    def unknown(self) -> UnknownNames | None:
        """Names the lexicon lacks, matched to classes by their glosses, built on first use (None: off)."""
        if not self.config.unknown_names or getattr(self.encoder, "tokenizer", None) is None:
            return None  # off, or no encoder to match with (a parser built around given head outputs)
        return UnknownNames(self.encoder.tokenizer, self.encoder.model)

    def parse(self, text: str) -> ParseResult:
        """The best reading of ``text``; ``UserError`` if it is empty or names nothing the vocabulary knows."""
        return self.parse_many([text])[0]

    def parse_many(self, texts: list[str]) -> list[ParseResult]:
        mentions = [check_readable(t) for t in texts]
        if self.unknown is not None:
            # beside a name the lexicon knows, a phrase it lacks may name another thing ("the fruit in the fridge")
            mentions = [self.unknown.find(t, ms) for t, ms in zip(texts, mentions, strict=True)]
        # "put every egg in the fridge", "make sure no drawer is open": read by rules, ahead of the model
        universal = [read_universal(t, ms) for t, ms in zip(texts, mentions, strict=True)]
        rest = [i for i, u in enumerate(universal) if u is None]
        feats = featurize(self.encoder, [texts[i] for i in rest], [mentions[i] for i in rest]) if rest else []
        decided = {}
        for i, f in zip(rest, feats, strict=True):
            p_type, p_sliced, p_role = self.heads.predict(f.sent, mentions[i], f.mentions)
            decided[i] = self._decide(texts[i], mentions[i], p_type, p_sliced, p_role, f)
        return [decided[i] if u is None else self._result(texts[i], u) for i, u in enumerate(universal)]

    def _result(self, text: str, readings: list[Reading]) -> ParseResult:
        """The parse of ``text`` from its readings, best first."""
        best = readings[0]
        return ParseResult(
            text,
            best.task_type,
            best.params,
            alfred_goal(best.task_type, best.params),
            best.confidence,
            tuple(readings[1 : 1 + self.config.top_k]),
            tuple(readings[1 : 1 + max(self.config.hypotheses, self.config.top_k)]),
        )

    def _decide(
        self,
        text: str,
        ms: list[Mention],
        p_type: np.ndarray,
        p_sliced: float,
        p_role: np.ndarray,
        feats: Featurized | None = None,
    ) -> ParseResult:
        readings = self._readings(text, ms, p_type, p_sliced, p_role)
        if self.reranker is not None and feats is not None:
            # the reranker reorders the likeliest readings by how well each goal fits the description
            readings = self.reranker.rerank(feats.sent[:DIM], feats.mentions[:, :DIM], ms, readings)
        return self._result(text, readings)

    def _readings(
        self, text: str, ms: list[Mention], p_type: np.ndarray, p_sliced: float, p_role: np.ndarray
    ) -> list[Reading]:
        """Every consistent reading of ``text``, best first (each distinct goal once, at its best score);
        ``UserError`` if there is none."""
        readings: list[Reading] = []
        low = text.lower()
        unnamed = without_names(low, ms)
        said = changes_said(unnamed, low)
        left = [
            i for i, m in enumerate(ms) if m.cls in _CHANGE_OF and _LEFT_AGAIN.match(low[m.end : m.end + 40])
        ]
        if left:
            p_role = p_role.copy()
            for i in left:
                said[_CHANGE_OF[ms[i].cls]] = True
                p_role[i] = np.eye(len(ROLES))[ROLES.index("other")]
        looks = bool(_LOOK_OR_LIGHT.search(low)) or any(m.cls in LAMPS for m in ms)
        carrier = _carrier(text, ms)
        cut = bool(_CUT.search(unnamed))
        if carrier is not None:
            mov = PARSED_TYPES.index("pick_and_place_with_movable_recep")
            p_type = np.where(np.arange(len(p_type)) == mov, max(p_type[mov], 0.5), p_type * _CARRIES_WEIGHT)
            p_type = p_type / p_type.sum()
            p_role = p_role.copy()
            p_role[carrier] = np.eye(len(ROLES))[ROLES.index("mrecep")]
        if any(said.values()):
            # a reading that leaves out a change the text says ("put a wet sponge on the counter") counts less
            simple = PARSED_TYPES.index("pick_and_place_simple")
            p_type = p_type.copy()
            p_type[simple] *= _CHANGE_UNDONE
            p_type = p_type / p_type.sum()
        pairs = _conjoined_things(text, ms, cut)
        if pairs and carrier is None:
            # "a book and a tissue box" taken to one place: two different things are moved (the other readings
            # count as much less as when a container carries the thing)
            two = PARSED_TYPES.index("pick_two_diff_obj_and_place")
            p_type = np.where(np.arange(len(p_type)) == two, max(p_type[two], 0.5), p_type * _CARRIES_WEIGHT)
            p_type = p_type / p_type.sum()
        # a place said by where the thing came from ("put it back") or by "under the coffee maker"
        places = [
            i
            for i, m in enumerate(ms)
            if m.cls in _UNDER_MACHINE and _UNDER.search(low[max(0, m.start - 24) : m.start])
        ]
        if _PUT_BACK.search(low):
            sources = [
                i for i, m in enumerate(ms) if m.cls in RECEPTACLES and _FROM.search(low[: m.start][-24:])
            ]
            places += sources[:1]
        if places:
            p_role = p_role.copy()
            p_role[places] = np.eye(len(ROLES))[ROLES.index("parent")]
        marks = _landmarks(text, ms)
        if marks:
            p_role = p_role.copy()
            p_role[marks] = np.eye(len(ROLES))[ROLES.index("other")]
        # the likeliest task types the text allows (a type whose change is unsaid, or that the names cannot fill,
        # is passed over and the next one read instead)
        read_types = 0
        for ti in np.argsort(-p_type):
            if read_types == self.config.top_k + 2:
                break
            task = PARSED_TYPES[int(ti)]
            if task == "look_at_obj_in_light" and not looks:
                continue
            if task in _COMBINED and not all(said[k] for k in _COMBINED[task]):
                continue
            assigned = self._assignments(task, ms, p_role, cut, pairs, frozenset(left), _ASSIGNMENTS)
            if not assigned:
                continue
            picks, score = assigned[0]
            if task in _SINGLE and not said[_SINGLE[task]] and not _passes_through(task, ms, picks):
                continue
            read_types += 1
            for picks, score in assigned:
                if task in _SINGLE and not said[_SINGLE[task]] and not _passes_through(task, ms, picks):
                    continue
                readings += self._fill(text, task, ms, picks, score * float(p_type[ti]), p_sliced)
        if not readings:
            names = ", ".join(m.text for m in ms)
            raise UserError(
                f"cannot read a task from {text.strip()!r}: it names {names} but no object to move and where to",
                'say what to pick up and where it goes, e.g. "put a mug in the sink"',
            )
        readings.sort(key=lambda r: -r.confidence)
        first: dict[tuple[str, TaskParams], Reading] = {}
        for reading in readings:
            key = (reading.task_type, reading.params)
            if key not in first:
                first[key] = reading
            elif reading.said and not first[key].said:  # a goal the text also says another way is said
                first[key] = Reading(*key, first[key].confidence)
        return list(first.values())

    def _fill(
        self, text: str, task: str, ms: list[Mention], picks: dict[str, int], score: float, p_sliced: float
    ) -> list[Reading]:
        """The readings of one way of filling ``task``'s roles (``picks``: role -> name index, -1 unnamed): the
        classes each name is read as (and the other classes it may mean, as alternatives), sliced or not."""
        vals: dict[str, str] = {}
        alts: dict[str, list[tuple[str, float]]] = {}
        # (role, class): a class alike the one named, not said by the text
        alike: set[tuple[str, str]] = set()
        named = [m.cls for m in ms]
        # the named roles first, then the unnamed ones, whose classes must fit what was named
        for r, i in sorted(picks.items(), key=lambda x: (x[1] < 0, _UNNAMED_ORDER.index(x[0]))):
            if i < 0:
                ranked = best_reading(_unnamed_candidates(task, r, vals, named), named)
                vals[_ROLE_PARAM[r]] = ranked[0][0]
                alts[r] = ranked[1:3]
                continue
            cands = [c for c in ms[i].classes if c in _FITS[r]]
            fitting = [c for c in cands if _compatible(r, c, picks, ms)]
            cands = fitting or cands
            others = [c for j, c in enumerate(named) if j != i]
            ranked = best_reading(cands, others)
            # the usual reading of the name stands unless the other things named favour another one enough
            # (how common each class is in the rooms ranks the alternatives but does not overrule the name)
            evidence = dict(best_reading(cands, others, prior=_PRIOR_OVERRULES))
            top = max(cands, key=lambda c: evidence[c])
            choice = top if evidence[top] >= _CONTEXT_MARGIN * evidence[cands[0]] else cands[0]
            if r == "parent" and _under_fixture(text, ms[i]) and "Cabinet" not in named:
                ranked = [("Cabinet", 1.0), *ranked]
                choice = "Cabinet"
            vals[_ROLE_PARAM[r]] = choice
            alts[r] = [(c, p) for c, p in ranked if c != choice]
            if self.unknown is not None:
                # classes like the one named, that fit the role: a person may name one by the other's name
                # ("the pan" for a pot); far less likely, kept for what the agent perceives to settle
                like = [
                    (c, sim)
                    for c, sim in self.unknown.alike(choice, _ALIKE_SIMILARITY)
                    if c in _FITS[r] and c not in named and _compatible(r, c, picks, ms)
                ][:_ALIKE_CLASSES]
                alike |= {(r, c) for c, _ in like}
                alts[r] += [(c, _ALIKE_WEIGHT * sim) for c, sim in like]
        obj = vals.get("object_target")
        sliced = task != "look_at_obj_in_light" and obj in SLICEABLE and p_sliced > 0.5
        p_said = p_sliced if sliced else 1 - p_sliced if obj in SLICEABLE else 1.0
        changes = _COMBINED.get(task, (_SINGLE[task],) if task in _SINGLE else ())
        if any(vals.get("parent_target") == _OWN.get(k) for k in changes):
            # ALFRED's tasks never end in the appliance of their own change: the thing goes there and on;
            # "... put it in the fridge, then back in the microwave" is cooled, not heated
            score *= _OWN_APPLIANCE
        conf = score * p_said
        readings = [Reading(task, TaskParams(object_sliced=sliced, **vals), conf)]
        if obj in SLICEABLE and task != "look_at_obj_in_light":
            # the other reading of sliced, for what the text leaves unsaid ("bring a tomato": whole or a slice)
            readings.append(Reading(task, TaskParams(object_sliced=not sliced, **vals), score * (1 - p_said)))
        # The other classes an ambiguous name may mean ("lamp": DeskLamp or FloorLamp).
        for r, options in alts.items():
            for alt, p_alt in options:
                vals2 = dict(vals, **{_ROLE_PARAM[r]: alt})
                said = (r, alt) not in alike
                readings.append(Reading(task, TaskParams(object_sliced=sliced, **vals2), conf * p_alt, said))
        return readings

    @staticmethod
    def _assignments(
        task: str,
        ms: list[Mention],
        p_role: np.ndarray,
        cut: bool = False,
        pairs: frozenset[tuple[int, int]] = frozenset(),
        stops: frozenset[int] = frozenset(),
        k: int = 1,
    ) -> list[tuple[dict[str, int], float]]:
        """The ``k`` best ways of filling the task type's roles with names (one name per role, classes fitting),
        best first, with their scores. Names in ``stops`` (an appliance the text leaves again) fill no role."""
        roles = _type_roles(task)
        found: list[tuple[dict[str, int], float]] = []
        idx = range(len(ms))
        # a knife named beside a sliceable thing the text cuts is the tool, not the thing moved
        cuts = cut and any(m.cls in SLICEABLE for m in ms)
        # each role from the few names of a fitting class the role head likes best for it
        pools = [
            sorted(
                (
                    i
                    for i in idx
                    if ms[i].cls in _FITS[r] and i not in stops and p_role[i, ROLES.index(r)] >= _RULED_OUT
                ),
                key=functools.partial(_neg_role_p, p_role, ROLES.index(r)),
            )[:_ROLE_CANDIDATES]
            for r in roles
        ]
        for combo in itertools.product(*pools):
            if len(set(combo)) < len(combo):
                continue
            picks = dict(zip(roles, combo, strict=True))
            cls = {r: ms[i].cls for r, i in picks.items()}
            if cls["object"] in (cls.get("parent"), cls.get("mrecep")) or (
                "mrecep" in cls and cls["mrecep"] == cls["parent"]
            ):
                continue
            if task == "pick_two_diff_obj_and_place" and cls["object"] == cls["object2"]:
                continue
            score = math.prod(float(p_role[i, ROLES.index(r)]) for r, i in picks.items())
            if not all(any(_compatible(r, c, picks, ms) for c in ms[i].classes) for r, i in picks.items()):
                score *= _MISFIT
            if cls["object"] in _KNIVES and cuts and task != "look_at_obj_in_light":
                score *= _KNIFE_AS_TOOL
            if "object2" not in picks:
                # a reading that leaves out a thing the role head reads as a second, different object to move
                # ("a book and a credit card") counts that much less
                used = set(combo)
                score *= 1.0 - max((float(p_role[j, _OBJECT2]) for j in idx if j not in used), default=0.0)
                # and one that leaves out a thing the text joins to the object by "and" counts less still
                if any((picks["object"], j) in pairs for j in idx if j not in used):
                    score *= _LEFT_OUT
            # pick_two: both object names ("a pencil ... another pencil") count as the object
            found.append((picks, score))
        if not found:
            # A role no name fills: people leave out what the task type implies ("wash the fork", "turn on the
            # lamp", "examine the book in the light"). The role stays unnamed (-1) and is filled later with the
            # likeliest class that fits; such a reading counts for less than one whose every role is named.
            for combo in itertools.product(*[[*pool, -1] for pool in pools]):
                named_idx = [i for i in combo if i >= 0]
                if not named_idx or len(set(named_idx)) < len(named_idx):
                    continue
                picks = dict(zip(roles, combo, strict=True))
                cls = {r: ms[i].cls for r, i in picks.items() if i >= 0}
                if len(set(cls.values())) < len(cls) and task != "pick_two_obj_and_place":
                    continue
                score = math.prod(
                    float(p_role[i, ROLES.index(r)]) if i >= 0 else _UNNAMED.get(r, _UNNAMED_ROLE)
                    for r, i in picks.items()
                )
                if not all(
                    any(_compatible(r, c, picks, ms) for c in ms[i].classes)
                    for r, i in picks.items()
                    if i >= 0
                ):
                    score *= _MISFIT
                found.append((picks, score))
        found.sort(key=lambda x: -x[1])  # stable: of equal scores, the first found stays first, as before
        return found[:k]


@functools.lru_cache(maxsize=4)
def _load(config_json: str) -> Parser:
    from egoagent.language.train import WEIGHTS

    config = LanguageConfig.model_validate_json(config_json)
    torch.set_num_threads(config.threads)
    if not WEIGHTS.exists():
        raise UserError(f"the language heads {WEIGHTS} are missing", "run make train-language")
    state = torch.load(WEIGHTS, map_location="cpu", weights_only=True)
    heads = HeadEnsemble.from_state(state, len(PARSED_TYPES), len(ROLES))
    reranker = None
    if config.rerank:
        if not RERANK_WEIGHTS.exists():
            raise UserError(
                f"the reranker {RERANK_WEIGHTS} is missing",
                "run python -m egoagent.language.train_rerank, or set language.rerank=false",
            )
        reranker = Reranker.load(RERANK_WEIGHTS)
    return Parser(Encoder(), heads, config, reranker)


def load_parser(config: LanguageConfig | None = None) -> Parser:
    """The parser for ``config`` (default settings if None), loaded once and cached."""
    return _load((config or LanguageConfig.model_validate({})).model_dump_json())
