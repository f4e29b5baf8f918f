"""`egoagent scenes render`: the side-by-side PNG, and one-line errors (exit 2) for a bad pose or output."""

from __future__ import annotations

from pathlib import Path

import cv2
import pytest

from egoagent.cli import main


def test_scenes_render_writes_three_frames_side_by_side(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "view.png"
    assert main(["scenes", "render", "FloorPlan1", "--pose", "0.75,-1.75,180,30", "--out", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    img = cv2.imread(str(out))
    assert img is not None and img.shape == (300, 900, 3)
    assert img[:, :300].std() > 5 and img[:, 300:600].std() > 1  # something drawn in RGB and in depth


@pytest.mark.parametrize(
    ("pose", "says"),
    [
        ("0.8,-1.75,180,30", "not a reachable position"),
        ("40,40,0,0", "not a reachable position"),
        ("0.75,-1.75,45,30", "heading"),
        ("0.75,-1.75,180,20", "horizon"),
        ("0.75,-1.75", "X,Z,ROT,HOR"),
    ],
)
def test_a_bad_pose_is_one_line_and_exit_2(
    pose: str, says: str, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    assert main(["scenes", "render", "FloorPlan1", "--pose", pose, "--out", str(tmp_path / "v.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert says in err and len(err.splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "v.png").exists()
