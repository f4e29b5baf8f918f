"""Fuzz `egoagent parse` with generated descriptions: empty, very long, any unicode, and batch files of them.

Descriptions are made of task words (so that many read as a task), any unicode, the nasty strings, and lengths
around and far beyond the parser's limit; `--batch` files mix such lines with binary. A description is read
(exit 0) or refused (exit 2, one line); a batch file answers one JSON object per line it holds.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from egoagent.language.parser import MAX_CHARS

from .harness import fuzz, surface
from .strategies import NASTY, text

# `make fuzz` runs the surfaces on two workers (`--dist loadgroup`), in two groups of about equal CPU time at
# 10,000 inputs: plan, task and the fresh processes; parse, config and trace
pytestmark = pytest.mark.xdist_group("fuzz-b")

WORDS = (
    "put",
    "a",
    "the",
    "heated",
    "chilled",
    "clean",
    "sliced",
    "apple",
    "potato",
    "mug",
    "in",
    "on",
    "fridge",
    "microwave",
    "counter",
    "sink",
    "cabinet",
    "two",
    "lamp",
    "look",
    "at",
    "under",
    "then",
    "and",
    "knife",
    "with",
    "drawer",
    ".",
    ",",
)
sentences = st.lists(st.one_of(st.sampled_from(WORDS), text), min_size=1, max_size=25).map(" ".join)
long_text = st.builds(
    lambda n, piece: (piece * (n // max(1, len(piece)) + 1))[:n],
    # at the limit, read (a description of 1,000 characters takes the parser about 0.15 s), or past it, refused
    # at once; one in nine at the limit, so that the refusals, which cost nothing, are most of them
    st.sampled_from((MAX_CHARS, *[MAX_CHARS + 1, 4_000, 16_000, 200_000] * 2)),
    st.one_of(sentences, st.text(min_size=1, max_size=10)),
)
BATCH_LINES = 40  # the most lines of a generated batch file
descriptions = st.one_of(
    sentences,
    sentences,
    sentences,
    st.text(max_size=200),
    long_text,
    st.sampled_from(("", " ", "\n", "\t", ".", "?", *NASTY)),
)


def test_parse_surface(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with surface("parse", capsys, tmp_path) as s:

        @fuzz()
        @given(
            description=descriptions,
            as_json=st.booleans(),
            batch=st.one_of(st.none(), st.lists(descriptions, max_size=4), st.binary(max_size=64)),
        )
        def one(description: str, as_json: bool, batch: list[str] | bytes | None) -> None:
            s.fresh_inputs()
            if batch is None:
                argv = ["parse", *(["--json"] if as_json else []), "--", description]
                r = s.call(argv, codes=(0, 2))
                if r.code == 0 and as_json:
                    assert isinstance(json.loads(r.out), dict)
                return
            data = batch if isinstance(batch, bytes) else "\n".join(batch)
            if isinstance(data, str) and data.count("\n") > BATCH_LINES:
                # a long description made of a piece holding a newline is thousands of lines: each a
                # description parsed in turn (linear, but past the hang limit under load), so kept to a few
                data = "\n".join(data.split("\n")[:BATCH_LINES])
            p = s.write("batch.txt", data)
            if data == b"":  # a name no file system takes (255 bytes at most)
                p = s.inputs / ("x" * 300)
            r = s.call(["parse", "--batch", str(p)], codes=(0, 2))
            if r.code == 0:
                answers = [json.loads(x) for x in r.out.splitlines()]
                # a line ends at a newline only (a \r before it is dropped)
                lines = [x.removesuffix("\r") for x in p.read_bytes().decode().split("\n")]
                assert len(answers) == len(lines) - (lines[-1] == "")

        one()
