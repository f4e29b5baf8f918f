"""Generated inputs shared by the surfaces: JSON values, text that breaks things, damage done to a valid file."""

from __future__ import annotations

import json
from typing import Any

from hypothesis import strategies as st

# Text that has tripped up printers and parsers: rich markup, escapes, controls, bidi, NUL, a BOM, long words.
NASTY = (
    "[bold]",
    "[/]",
    "[/bold]",
    "[link=file:///etc/passwd]x[/link]",
    "[red",
    "]",
    "\x1b[31m",
    "\r",
    "\t",
    "\x00",
    "\u202e",
    "\ufeff",
    "\U0001f600",
    "é",
    "ß",
    "İ",
    "\u0301",
    "%s",
    "{}",
    "{0}",
    "$(rm -rf /)",
    "../../etc/passwd",
    "nan",
    "-",
    "--help",
    "--",
    "x" * 300,
)

text = st.one_of(
    st.text(max_size=40), st.sampled_from(NASTY), st.lists(st.sampled_from(NASTY), max_size=5).map("".join)
)
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    text,
)
json_values = st.recursive(
    scalars, lambda c: st.one_of(st.lists(c, max_size=4), st.dictionaries(text, c, max_size=4)), max_leaves=12
)


# Strategies are built once, here: one built inside a draw is validated again on every input (hypothesis's
# recursive_property), which cost more than many of the calls under test.
_TENTH = st.integers(0, 9)
_BOOL = st.booleans()
_ONE_TO_THREE = st.integers(1, 3)
_ACTIONS = st.sampled_from(("replace", "recurse", "recurse", "drop", "add"))
_HOW = st.sampled_from(("truncate", "splice", "unbalance", "unicode", "bytes", "repeat", "empty", "same"))
_BRACKETS = st.sampled_from("()[]{}\"'")
_ONE_TO_FOUR = st.integers(1, 4)
_SOME_UNICODE = st.text(min_size=1, max_size=20)
_SOME_BYTES = st.binary(min_size=1, max_size=64)
_TWO_TO_FOUR = st.integers(2, 4)
_EMPTY = st.sampled_from(("", " ", "\n", "\ufeff", "\x00"))
_DUMPS = st.sampled_from(("plain", "plain", "indent", "utf16", "bom"))


def _index(draw: st.DrawFn, n: int) -> int:
    return draw(st.integers(0, n - 1))


@st.composite
def mutated(draw: st.DrawFn, base: Any, depth: int = 0) -> Any:
    """``base`` with a few of its values replaced, keys dropped or added, at any depth."""
    if depth > 6 or not isinstance(base, dict | list) or draw(_TENTH) == 0:
        return draw(json_values) if draw(_BOOL) else base
    items = list(base.items()) if isinstance(base, dict) else list(enumerate(base))
    out = dict(base) if isinstance(base, dict) else list(base)
    for _ in range(draw(_ONE_TO_THREE)):
        if not items:
            break
        k, v = items[_index(draw, len(items))]
        action = draw(_ACTIONS)
        if action == "replace":
            out[k] = draw(json_values)
        elif action == "recurse":
            out[k] = draw(mutated(v, depth + 1))
        elif action == "drop" and isinstance(out, dict):
            out.pop(k, None)
        elif action == "add" and isinstance(out, dict):
            out[draw(text)] = draw(json_values)
    return out


@st.composite
def damaged_text(draw: st.DrawFn, base: str) -> str | bytes:
    """``base`` truncated, spliced, with brackets unbalanced or unicode put in, or replaced by bytes."""
    how = draw(_HOW)
    if how == "truncate":
        return base[: draw(st.integers(0, max(0, len(base) - 1)))]
    if how == "splice":
        i = draw(st.integers(0, len(base)))
        j = draw(st.integers(i, min(len(base), i + 200)))
        return base[:i] + draw(text) + base[j:]
    if how == "unbalance":
        s = base
        for _ in range(draw(_ONE_TO_FOUR)):
            i = draw(st.integers(0, len(s)))
            s = s[:i] + draw(_BRACKETS) + s[i:]
        return s
    if how == "unicode":
        i = draw(st.integers(0, len(base)))
        return base[:i] + draw(_SOME_UNICODE) + base[i:]
    if how == "bytes":
        raw = base.encode()
        i = draw(st.integers(0, len(raw)))
        return raw[:i] + draw(_SOME_BYTES) + raw[i:]
    if how == "repeat":
        return base * draw(_TWO_TO_FOUR)
    if how == "empty":
        return draw(_EMPTY)
    return base


def nested(opening: str, closing: str, depth: int, inner: str = "") -> str:
    return opening * depth + inner + closing * depth


def dumps(doc: Any, draw: st.DrawFn) -> str | bytes:
    """A JSON text of ``doc``, in one of the ways a file might hold it."""
    how = draw(_DUMPS)
    s = json.dumps(doc, indent=1 if how == "indent" else None)
    if how == "utf16":
        return s.encode("utf-16")
    if how == "bom":
        return "\ufeff" + s
    return s
