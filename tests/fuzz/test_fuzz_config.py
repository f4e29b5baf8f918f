"""Fuzz the configuration: YAML files for `--config` and values for `--set`, through `egoagent config`.

The default configuration damaged at any depth, YAML that is no mapping, alias bombs, deep nesting, `extends`
pointing anywhere (itself, a directory, a missing or binary file), binary and re-encoded files, and `--set`
overrides with any key and any YAML value.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from egoagent.config import DEFAULT_CONFIG

from .harness import fuzz, surface
from .strategies import NASTY, damaged_text, json_values, mutated, nested, text

DEFAULTS: dict[str, Any] = yaml.safe_load(DEFAULT_CONFIG.read_text())
KEYS = [f"{sec}.{key}" for sec, body in DEFAULTS.items() if isinstance(body, dict) for key in body]


def _bomb(levels: int) -> str:
    """The "billion laughs": each alias repeats the one before nine times (9**levels leaves, few bytes)."""
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 9)}]")
    return "\n".join(lines)


@st.composite
def config_files(draw: st.DrawFn) -> str | bytes:
    kind = draw(
        st.sampled_from(("mutated", "mutated", "mutated", "damaged", "bomb", "deep", "extends", "known"))
    )
    if kind == "mutated":
        doc = draw(mutated(copy.deepcopy(DEFAULTS)))
        return yaml.safe_dump(doc, allow_unicode=draw(st.booleans()))
    if kind == "damaged":
        return draw(damaged_text(DEFAULT_CONFIG.read_text()))
    if kind == "bomb":
        where = draw(
            st.sampled_from(("sim:\n  max_steps: *a{n}", "sim: *a{n}", "planner:\n  name: *a{n}", "x: *a{n}"))
        )
        n = draw(st.integers(2, 9))
        return _bomb(n) + "\n" + where.format(n=n - 1) + "\n"
    if kind == "deep":
        depth = draw(st.sampled_from((10, 1_000, 50_000)))
        return "sim:\n  max_steps: " + nested("[", "]", depth, "1") + "\n"
    if kind == "extends":
        target = draw(
            st.sampled_from(
                ("../default.yaml", "config.yaml", ".", "missing.yaml", "binary.yaml", "/dev/null", "a\x00b")
            )
        )
        target = draw(st.one_of(st.just(target), text))
        return yaml.safe_dump({"extends": target, "planner": {"timeout_s": draw(json_values)}})
    return draw(
        st.sampled_from(("", "[]", "1", "null", "~", "---\n...", "sim: 1", "sim:\n  - 1", "\t\tx", "a: b: c"))
    )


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
                (s.inputs / "dir.yaml").mkdir()
                s.write("binary.yaml", b"\x00\xff\xfe" * 10)
                argv += ["--config", str(s.write("config.yaml", data))]
            for o in sets:
                argv += ["--set", o]
            r = s.call(argv, codes=(0, 2), leaves=("dir.yaml",))
            if r.code == 0:
                assert yaml.safe_load(r.out).keys() == DEFAULTS.keys()

        one()
