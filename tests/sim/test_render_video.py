"""`egoagent trace video`: an episode's trace replays exactly and is drawn as RGB beside a top-down map."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import pytest

from egoagent.cli import main
from egoagent.cli.sim_cmds import trace_env
from egoagent.sim.camera_video import replay

pytestmark = pytest.mark.slow  # runs an episode and replays it three times


@pytest.fixture(scope="module")
def trace_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("video") / "trace.json"
    code = main(
        [
            "run",
            "--task",
            "pick_and_place_simple:Apple:CounterTop",
            "--scene",
            "FloorPlan1",
            "--seed",
            "1",
            "--trace",
            str(out),
        ]
    )
    assert code == 0
    return out


def test_the_replay_is_the_recorded_episode(trace_file: Path) -> None:
    doc = json.loads(trace_file.read_text())
    steps = list(replay(doc, trace_env))
    assert len(steps) == len(doc["steps"]) + 1
    assert all(s.matches for s in steps)
    assert steps[-1].rgb.shape == (300, 300, 3)


def test_png_strip_and_gif(trace_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "strip.png"
    assert main(["trace", "video", str(trace_file), "--out", str(png), "--strip", "4"]) == 0
    img = cv2.imread(str(png))
    assert img is not None and img.shape[1] == 2 * 600 and img.shape[0] == 2 * 344
    gif = tmp_path / "ep.gif"
    assert main(["trace", "video", str(trace_file), "--out", str(gif)]) == 0
    assert gif.stat().st_size > 10_000 and "wrote" in capsys.readouterr().out


def test_bad_input_is_one_line_and_exit_2(
    trace_file: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["trace", "video", str(trace_file), "--out", str(tmp_path / "x.avi")]) == 2
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema_version": 1, "steps": "x"}')
    assert main(["trace", "video", str(bad), "--out", str(tmp_path / "x.png")]) == 2
    assert main(["trace", "video", str(tmp_path / "none.json"), "--out", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and not any("Traceback" in e for e in err)


def test_a_step_with_no_action_replays_without_moving(trace_file: Path) -> None:
    """The agent logs a skill it gave up before acting (target not in view) as a step with no action; the replay
    draws it without sending anything (it failed on `None` before)."""
    doc = json.loads(trace_file.read_text())
    given_up = {
        "plan_step": "openObject p_1 fridge_1",
        "action": None,
        "success": False,
        "error": "not in view",
    }
    k = len(doc["steps"]) // 2
    doc["steps"].insert(k, given_up)
    steps = list(replay(doc, trace_env))  # steps[i] is the frame after the i-th step
    assert len(steps) == len(doc["steps"]) + 1 and all(s.matches for s in steps)
    assert steps[k + 1].action is None and not steps[k + 1].ok and steps[k + 1].pose == steps[k].pose
