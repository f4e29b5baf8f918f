"""What the fuzzer found, each kept as a plain test: the input, and the one-line answer it must get now."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from egoagent.cli import main
from egoagent.planning.dispatch import DEFAULT_DOMAIN
from egoagent.planning.strips import MAX_COMPILED_FACTS, NotStrips, to_strips

from .harness import Hang, bounded
from .test_fuzz_plan import PROBLEMS

LONG = "x" * 300  # a name longer than a file system takes (255 bytes): os.stat raises ENAMETOOLONG


def _one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert main(argv) == 2, argv
    err = [x for x in capsys.readouterr().err.splitlines() if x.strip()]
    assert len(err) == 1 and err[0].startswith("error: "), (argv, err)
    return err[0]


@pytest.mark.parametrize(
    "argv",
    [
        ["plan", f"{LONG}.pddl", str(DEFAULT_DOMAIN)],
        ["plan", str(DEFAULT_DOMAIN), LONG],
        ["trace", "show", LONG],
        ["trace", "validate", f"{LONG}.json"],
        ["config", "--config", f"{LONG}.yaml"],
        ["run", "--task", f"{LONG}.json"],
        ["parse", "--batch", LONG],
    ],
    ids=["plan-domain", "plan-problem", "trace-show", "trace-validate", "config", "run-task", "parse-batch"],
)
def test_a_file_name_too_long_is_one_line(
    argv: list[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Each of these raised OSError (errno 36) from a Path.exists or is_file check, with a traceback."""
    monkeypatch.chdir(tmp_path)
    assert "file name too long" in _one_line_error(capsys, argv)


def test_a_config_extending_a_name_too_long(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The input the config surface stopped on: `extends:` a 300-character name."""
    p = tmp_path / "config.yaml"
    p.write_text(f"extends: {LONG}\nplanner:\n  timeout_s: null\n")
    assert "file name too long" in _one_line_error(capsys, ["config", "--config", str(p)])


def _places(n: int) -> str:
    """The move problem with ``n`` more places, each named in the initial state (so that pruning keeps them)."""
    objs = " ".join(f"loc_x{i}" for i in range(n))
    facts = " ".join(f"(atLocation loc_x{i})" for i in range(n))
    return (
        PROBLEMS[0]
        .replace("(:objects", f"(:objects {objs} - location", 1)
        .replace("(:init", f"(:init {facts}", 1)
    )


def test_the_strips_compilation_refuses_a_quadratic_blow_up(tmp_path: Path) -> None:
    """pyperplan on a problem of 2,000 places: the compilation wrote (neq-location-location ?a ?b) for every pair
    (4 million facts), 47 s with `--timeout 5`, outside the call's deadline. It is refused before it starts."""
    from egoagent.planning.pddl import load_domain, load_problem

    (tmp_path / "p.pddl").write_text(_places(2_000))
    spec = load_problem(tmp_path / "p.pddl")
    with pytest.raises(NotStrips, match=r"would add about 4,00\d,\d+ initial facts"):
        to_strips(load_domain(DEFAULT_DOMAIN), spec.objects, spec.init, spec.goal)
    (tmp_path / "q.pddl").write_text(_places(100))  # a big floor plan still compiles
    spec = load_problem(tmp_path / "q.pddl")
    _, _, init, _ = to_strips(load_domain(DEFAULT_DOMAIN), spec.objects, spec.init, spec.goal)
    assert len(init) < MAX_COMPILED_FACTS


def test_plan_with_pyperplan_on_thousands_of_places_says_why(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "p.pddl").write_text(_places(2_000))
    argv = ["plan", str(DEFAULT_DOMAIN), str(tmp_path / "p.pddl"), "--planner", "pyperplan", "--timeout", "5"]
    assert main(argv) == 1
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("error: bad problem: compiling it to STRIPS would add about"), first


def test_a_hang_is_not_caught_as_the_code_s_own_error() -> None:
    """The planner's dispatch turns any Exception into an error status; a hang must get through it."""
    with pytest.raises(Hang):
        with bounded(0.05):
            try:
                time.sleep(5)
            except Exception:  # noqa: BLE001 - what the code under test does
                pass


def test_a_batch_line_ends_at_a_newline_only(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """read_text() ended a line at a lone carriage return too: a fuzzed batch of 40 lines, its long ones full of
    \\r, was read as 2,200 descriptions (60 s, past the hang limit) with line numbers no editor shows."""
    p = tmp_path / "batch.txt"
    p.write_bytes(b"put a mug in the sink\rthe\r\r\rx\r\nlook at a vase under the lamp\n\n")
    assert main(["parse", "--batch", str(p)]) == 0
    assert len(capsys.readouterr().out.splitlines()) == 3  # the lines between newlines, \r\n's \r dropped
