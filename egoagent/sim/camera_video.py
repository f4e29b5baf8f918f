"""An episode replayed through the camera: its trace's task and actions run again, each step drawn as the egocentric
RGB frame beside a top-down map (the agent's path, its pose, what it detects), written as mp4, GIF or a PNG strip.

The replay takes the environment the trace's own config makes (perception mode included: the caller builds it, since
the simulator does not know the layers above it) and sends the recorded actions in order; the simulator is
deterministic, so the episode is the same one. A step whose outcome differs from the record is counted and reported
(a trace from another version of egoagent, say).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from egoagent.errors import UserError
from egoagent.sim.api import Action, Pose, TaskSpec
from egoagent.sim.render import GRID, base_colour, static_scene

PANEL = 300
BAND = 44  # pixels of text under the two panels
FPS = 4


@dataclass
class ReplayStep:
    index: int
    action: str | None
    target: str | None
    ok: bool
    plan_step: str | None
    pose: Pose
    rgb: np.ndarray
    detections: list[tuple[float, float]]  # (x, z) of what is detected now
    matches: bool  # the outcome is the recorded one


def _simulator(env: Any) -> Any:
    """The HouseholdEnv under the environment's wrappers."""
    from egoagent.sim.env import HouseholdEnv

    cur = env
    for _ in range(8):
        if isinstance(cur, HouseholdEnv):
            return cur
        nxt = vars(cur).get("sim") or vars(cur).get("env")
        if nxt is None:
            break
        cur = nxt
    raise UserError("the trace's environment has no household simulator to draw", "replay an ALFRED trace")


def _perceived(env: Any) -> Any:
    """The wrapper that reports what perception detects (a ``detections()`` method), or None (ground truth)."""
    cur = env
    for _ in range(8):
        if callable(getattr(type(cur), "detections", None)):
            return cur
        nxt = vars(cur).get("sim") or vars(cur).get("env")
        if nxt is None:
            return None
        cur = nxt
    return None


# The environment a trace's config document makes (the caller's: the config and the perception wrappers stand above
# the simulator); it raises UserError on a config that does not validate.
EnvFactory = Callable[[Any], Any]


def replay(trace: dict[str, Any], make_env: EnvFactory) -> Iterator[ReplayStep]:
    """Run the trace's episode again, step by step, in the environment ``make_env`` makes of its config."""
    from pydantic import ValidationError

    try:
        config = trace["config"]
        task = TaskSpec.model_validate(trace["task"])
        steps = list(trace["steps"])
    except (KeyError, TypeError, ValidationError) as e:
        first = str(e).splitlines()[0]
        raise UserError(
            f"the trace cannot be replayed: {first}", "give a trace written by `egoagent run`"
        ) from None
    env = make_env(config)
    env.reset(task)
    sim = _simulator(env)
    sim.render = True
    perceived = _perceived(env)

    def shot(i: int, s: dict[str, Any] | None, ok: bool, matches: bool) -> ReplayStep:
        w = sim.world
        if perceived is not None:
            dets = [(d.position[0], d.position[2]) for d in perceived.detections() if d.position is not None]
        else:
            boxes = sim._renderer.model(w).boxes if sim._renderer is not None else {}
            seen = [o.object_id for o in sim._observe(None, True, "").objects]
            dets = [
                (float((boxes[t][0][0] + boxes[t][1][0]) / 2), float((boxes[t][0][2] + boxes[t][1][2]) / 2))
                for t in seen
                if t in boxes
            ]
        return ReplayStep(
            i,
            s.get("action") if s else None,
            s.get("target") if s else None,
            ok,
            str(s.get("plan_step")) if s and s.get("plan_step") else None,
            w.pose,
            sim.frames().rgb,
            dets,
            matches,
        )

    yield shot(0, None, True, True)
    for i, s in enumerate(steps, 1):
        if not s.get("action"):  # a skill the agent gave up before sending an action (its target not in view)
            yield shot(i, s, False, not s.get("success", False))
            continue
        _, fb = env.step(Action(str(s.get("action")), s.get("target")))
        yield shot(i, s, fb.success, fb.success == bool(s.get("success", True)))


class TopDown:
    """The floor plan from above: reachable floor, walls, furniture, receptacles; the path and pose drawn on it."""

    def __init__(self, scene: str) -> None:
        st = static_scene(scene)
        cells = set(st.wall_cells) | set(st.mass_cells)
        reach = {(round(x / GRID), round(z / GRID)) for x, z in st.scene.reachable}
        allc = cells | reach
        self.x0 = min(c[0] for c in allc) - 1
        self.z0 = min(c[1] for c in allc) - 1
        span = max(max(c[0] for c in allc) - self.x0, max(c[1] for c in allc) - self.z0) + 2
        self.scale = PANEL / (span * GRID)
        img = np.full((PANEL, PANEL, 3), 30, np.uint8)
        for c in reach:
            self._cell(img, c, (205, 205, 205))
        for c in st.mass_cells:
            self._cell(img, c, (120, 110, 100))
        for c in st.wall_cells:
            self._cell(img, c, (70, 70, 70))
        for b in st.boxes.values():
            col = tuple(int(v * 255) for v in base_colour(b.cls))
            p0, p1 = self.px(b.lo[0], b.lo[2]), self.px(b.hi[0], b.hi[2])
            cv2.rectangle(
                img, (min(p0[0], p1[0]), min(p0[1], p1[1])), (max(p0[0], p1[0]), max(p0[1], p1[1])), col, 1
            )
        self.base = img

    def px(self, x: float, z: float) -> tuple[int, int]:
        """Pixel of world (x, z): +x right, +z up."""
        u = (x / GRID - self.x0 + 0.5) * GRID * self.scale
        v = PANEL - (z / GRID - self.z0 + 0.5) * GRID * self.scale
        return int(round(u)), int(round(v))

    def _cell(self, img: np.ndarray, c: tuple[int, int], col: tuple[int, int, int]) -> None:
        a = self.px((c[0] - 0.5) * GRID, (c[1] + 0.5) * GRID)
        b = self.px((c[0] + 0.5) * GRID, (c[1] - 0.5) * GRID)
        cv2.rectangle(img, a, b, col, -1)

    def draw(self, path: list[Pose], pose: Pose, dets: list[tuple[float, float]]) -> np.ndarray:
        img = self.base.copy()
        pts = np.array([self.px(p.x, p.z) for p in path], np.int32)
        if len(pts) > 1:
            cv2.polylines(img, [pts], False, (40, 110, 230), 2)
        for x, z in dets:
            cv2.circle(img, self.px(x, z), 3, (40, 200, 60), -1)
        th = np.radians(pose.rotation)
        tip = self.px(pose.x + 0.3 * np.sin(th), pose.z + 0.3 * np.cos(th))
        cv2.arrowedLine(img, self.px(pose.x, pose.z), tip, (230, 40, 40), 2, tipLength=0.5)
        return img


def compose(step: ReplayStep, top: TopDown, path: list[Pose], total: int) -> np.ndarray:
    """One RGB frame of the video: egocentric view | top-down map, and two lines of text."""
    frame = np.full((PANEL + BAND, 2 * PANEL, 3), 255, np.uint8)
    frame[:PANEL, :PANEL] = step.rgb
    frame[:PANEL, PANEL:] = top.draw(path, step.pose, step.detections)
    if step.index == 0:
        act = "start"
    elif step.action is None:
        act = "no action sent FAILED"
    else:
        act = f"{step.action}({step.target or ''})" + ("" if step.ok else " FAILED")
    line1 = f"step {step.index}/{total}  {act}"
    line2 = f"plan: {step.plan_step}" if step.plan_step else ""
    cv2.putText(frame, line1[:80], (6, PANEL + 17), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(
        frame, line2[:80], (6, PANEL + 37), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (60, 60, 60), 1, cv2.LINE_AA
    )
    return frame


def write_video(
    trace: dict[str, Any], out: Path, make_env: EnvFactory, strip_frames: int = 6
) -> tuple[int, int]:
    """Write the episode to ``out`` (.mp4, .gif, or .png for a strip of ``strip_frames`` steps), replayed in the
    environment ``make_env`` makes of the trace's config; returns (frames drawn, steps whose outcome differed from
    the record)."""
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif", ".png"):
        raise UserError(f"--out {out} is not .mp4, .gif or .png", "name the output episode.mp4, .gif or .png")
    if out.parent and not out.parent.exists():
        raise UserError(
            f"directory {out.parent} does not exist", "give --out a path in an existing directory"
        )
    task = trace.get("task") if isinstance(trace, dict) else None
    if not isinstance(task, dict) or "floor_plan" not in task:
        raise UserError("the trace has no ALFRED task to replay", "give a trace written by `egoagent run`")
    top = TopDown(str(task["floor_plan"]))
    total = len(trace.get("steps") or [])
    path: list[Pose] = []
    frames: list[np.ndarray] = []
    differ = 0
    for st in replay(trace, make_env):
        path.append(st.pose)
        differ += not st.matches
        frames.append(compose(st, top, path, total))
    tmp = out.with_name(out.stem + ".part" + out.suffix)
    if suffix == ".mp4":
        h, w = frames[0].shape[:2]
        fourcc = cv2.VideoWriter_fourcc(*"mp4v")  # type: ignore[attr-defined]
        vw = cv2.VideoWriter(str(tmp), fourcc, FPS, (w, h))
        if not vw.isOpened():
            raise UserError("opencv cannot write mp4 here", "write a GIF instead: --out episode.gif")
        for f in frames:
            vw.write(cv2.cvtColor(f, cv2.COLOR_RGB2BGR))
        vw.release()
    elif suffix == ".gif":
        from PIL import Image

        imgs = [Image.fromarray(f).resize((f.shape[1] // 2, f.shape[0] // 2)) for f in frames]
        imgs[0].save(tmp, save_all=True, append_images=imgs[1:], duration=1000 // FPS, loop=0, format="GIF")
    else:
        picks = np.linspace(0, len(frames) - 1, min(strip_frames, len(frames))).round().astype(int)
        rows = [frames[i] for i in picks]
        cols = 2
        while len(rows) % cols:
            rows.append(np.full_like(frames[0], 255))
        grid = np.concatenate(
            [np.concatenate(rows[r : r + cols], axis=1) for r in range(0, len(rows), cols)], axis=0
        )
        if not cv2.imwrite(str(tmp), cv2.cvtColor(grid, cv2.COLOR_RGB2BGR)):
            raise UserError(f"could not write {out}")
    tmp.replace(out)
    return len(frames), differ
