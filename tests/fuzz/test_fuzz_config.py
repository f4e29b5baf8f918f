"""Fuzz the configuration: YAML files for `--config` and values for `--set`, through `egoagent config`.

The default configuration damaged at any depth, YAML that is no mapping, alias bombs, deep nesting, `extends`
pointing anywhere (itself, a directory, a missing or binary file), binary and re-encoded files, and `--set`
overrides with any key and any YAML value.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from egoagent.config import DEFAULT_CONFIG

from .harness import fuzz, surface
from .strategies import NASTY, damaged_text, json_values, mutated, nested, text

# `make fuzz` runs the surfaces on two workers (`--dist loadgroup`), in two groups of about equal CPU time at
# 10,000 inputs: plan, task and the fresh processes; parse, config and trace
pytestmark = pytest.mark.xdist_group("fuzz-b")

DEFAULT_TEXT = DEFAULT_CONFIG.read_text()
DEFAULTS: dict[str, Any] = yaml.safe_load(DEFAULT_TEXT)
_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml's writer: the inputs are made faster
KEYS = [f"{sec}.{key}" for sec, body in DEFAULTS.items() if isinstance(body, dict) for key in body]


def _bomb(levels: int) -> str:
    """The "billion laughs": each alias repeats the one before nine times (9**levels leaves, few bytes)."""
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]")
    return "\n".join(lines)


_KINDS = st.sampled_from(("mutated", "mutated", "mutated", "damaged", "bomb", "deep", "extends", "known"))
_MUTATED = mutated(DEFAULTS)  # mutated() copies what it changes
_DAMAGED = damaged_text(DEFAULT_TEXT)
_BOMB_AT = st.sampled_from(("sim:\n  max_steps: *a{n}", "sim: *a{n}", "planner:\n  name: *a{n}", "x: *a{n}"))
_BOMB_LEVELS = st.integers(2, 9)
_DEPTHS = st.sampled_from((10, 1_000, 50_000))
_TARGETS = st.sampled_from(
    ("../default.yaml", "config.yaml", ".", "missing.yaml", "binary.yaml", "dir.yaml", "/dev/null", "a\x00b")
)
_KNOWN = st.sampled_from(
    ("", "[]", "1", "null", "~", "---\n...", "sim: 1", "sim:\n  - 1", "\t\tx", "a: b: c")
)
_BOOL = st.booleans()


@st.composite
def config_files(draw: st.DrawFn) -> str | bytes:
    kind = draw(_KINDS)
    if kind == "mutated":
        return yaml.dump(draw(_MUTATED), Dumper=_DUMPER, allow_unicode=draw(_BOOL))
    if kind == "damaged":
        return draw(_DAMAGED)
    if kind == "bomb":
        where = draw(_BOMB_AT)
        n = draw(_BOMB_LEVELS)
        return _bomb(n) + "\n" + where.format(n=n - 1) + "\n"
    if kind == "deep":
        return "sim:\n  max_steps: " + nested("[", "]", draw(_DEPTHS), "1") + "\n"
    if kind == "extends":
        target = draw(text) if draw(_BOOL) else draw(_TARGETS)
        return yaml.dump({"extends": target, "planner": {"timeout_s": draw(json_values)}}, Dumper=_DUMPER)
    return draw(_KNOWN)


ODD_VALUES = (
    "[1, 2]",
    "{a: 1}",
    "*x",
    "!!python/object:os.system",
    "1e999",
    "-1",
    "0",
    "yes",
    "~",
    "9" * 5000,
)
known_key = st.builds(
    "{}={}".format, st.sampled_from(KEYS), st.one_of(text, st.sampled_from(ODD_VALUES), json_values.map(str))
)
overrides = st.lists(
    st.one_of(
        known_key,
        known_key,
        known_key,
        known_key,
        st.builds("{}={}".format, text, text),
        text,
        st.sampled_from(NASTY),
    ),
    max_size=3,
)


def test_config_surface(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    with surface("config", capsys, tmp_path) as s:

        @fuzz()
        @given(data=st.one_of(st.none(), config_files()), sets=overrides)
        def one(data: str | bytes | None, sets: list[str]) -> None:
            s.fresh_inputs()
            argv = ["config"]
            if data is not None:
                s.fixture("dir.yaml", None)
                s.fixture("binary.yaml", b"\x00\xff\xfe" * 10)
                argv += ["--config", str(s.write("config.yaml", data))]
            for o in sets:
                argv += ["--set", o]
            r = s.call(argv, codes=(0, 2))
            if r.code == 0:
                assert yaml.safe_load(r.out).keys() == DEFAULTS.keys()

        one()
