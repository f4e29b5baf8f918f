"""`egoagent scenes list|show|render` and `egoagent tasks sample`: browse, see and generate on the floor plans."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from egoagent.errors import UserError
from egoagent.evaluation.replay import trace_env  # also the run report's: `trace video`'s environment
from egoagent.sim.api import Pose
from egoagent.sim.scenes import Scene, list_scenes, load_scene

MAP_CELL = 0.25


def text_map(scene: Scene) -> str:
    """A top-down map: '.' reachable floor, a letter per receptacle (at its centre), and the legend."""
    xs = [p[0] for p in scene.reachable] + [r.position[0] for r in scene.receptacles]
    zs = [p[1] for p in scene.reachable] + [r.position[2] for r in scene.receptacles]
    x0, z0 = min(xs), min(zs)
    w = round((max(xs) - x0) / MAP_CELL) + 1
    h = round((max(zs) - z0) / MAP_CELL) + 1
    grid = [[" "] * w for _ in range(h)]
    for x, z in scene.reachable:
        grid[round((z - z0) / MAP_CELL)][round((x - x0) / MAP_CELL)] = "."
    symbols = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"
    legend = []
    for i, r in enumerate(scene.receptacles):
        s = symbols[i % len(symbols)]
        grid[round((r.position[2] - z0) / MAP_CELL)][round((r.position[0] - x0) / MAP_CELL)] = s
        p = r.pose
        legend.append(
            f"  {s}  {r.id:42s} reach from x={p.x:+.2f} z={p.z:+.2f} rot={p.rotation} horizon={p.horizon}"
            + ("  (placed by egoagent.sim.furnish)" if r.id in scene.placed else "")
        )
    rows = ["".join(row) for row in reversed(grid)]  # +z up
    head = f"{scene.name} ({scene.room}): {len(scene.reachable)} reachable positions, {len(scene.receptacles)} receptacles"
    return "\n".join(
        [head, "(north = +z up, east = +x right, 0.25 m per character)", *rows, "receptacles:", *legend]
    )


def save_png(scene: Scene, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 7))
    ax.scatter(
        [p[0] for p in scene.reachable],
        [p[1] for p in scene.reachable],
        s=6,
        c="lightgray",
        label="reachable",
    )
    for r in scene.receptacles:
        ax.plot(r.position[0], r.position[2], "s", ms=5, color="tab:blue")
        ax.annotate(r.cls, (r.position[0], r.position[2]), fontsize=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    ax.set_title(f"{scene.name} ({scene.room})")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def parse_pose(text: str, scene: Scene) -> Pose:
    """``X,Z,ROT,HOR`` as a pose on the floor plan's reachable grid, or a UserError naming what is wrong."""
    from egoagent.sim.geometry import HEADINGS, HORIZON_MAX, HORIZON_MIN, HORIZON_STEP, cell, geometry

    parts = [p.strip() for p in text.split(",")]
    try:
        x, z, rot, hor = float(parts[0]), float(parts[1]), int(parts[2]), int(parts[3])
        if len(parts) != 4:
            raise ValueError
    except (ValueError, IndexError):
        raise UserError(
            f"--pose {text!r} is not X,Z,ROT,HOR", "write e.g. --pose 0.75,-1.75,180,30"
        ) from None
    if rot % 360 not in HEADINGS:
        raise UserError(f"--pose heading {rot} is not one of 0, 90, 180, 270", "turns are 90 degrees")
    if not (HORIZON_MIN <= hor <= HORIZON_MAX and hor % HORIZON_STEP == 0):
        raise UserError(
            f"--pose horizon {hor} is not a camera horizon",
            f"use a multiple of {HORIZON_STEP} in [{HORIZON_MIN}, {HORIZON_MAX}]",
        )
    c = cell(x, z)
    if c not in geometry(scene.name).cells or abs(c[0] * 0.25 - x) > 1e-6 or abs(c[1] * 0.25 - z) > 1e-6:
        raise UserError(
            f"--pose {x},{z} is not a reachable position of {scene.name}",
            f"see `egoagent scenes show {scene.name}` for its 0.25 m grid",
        )
    return Pose(c[0] * 0.25, c[1] * 0.25, rot % 360, hor)


def write_render(name: str, pose_text: str, out: Path, task_file: Path | None, seed: int) -> None:
    import cv2

    from egoagent.sim.api import TaskSpec
    from egoagent.sim.geometry import geometry
    from egoagent.sim.render import Renderer, side_by_side
    from egoagent.sim.world import World

    scene = load_scene(name)
    pose = parse_pose(pose_text, scene)
    if out.parent and not out.parent.exists():
        raise UserError(
            f"directory {out.parent} does not exist", "give --out a path in an existing directory"
        )
    if out.suffix.lower() != ".png":
        raise UserError(f"--out {out} is not a .png file", "give --out a path ending in .png")
    if task_file is not None:
        if not task_file.exists():
            raise UserError(f"task file {task_file} does not exist")
        try:
            task = TaskSpec.model_validate_json(task_file.read_text())
        except ValueError:
            raise UserError(
                f"task file {task_file} is not a valid task", "write one with `egoagent tasks sample`"
            ) from None
        if task.floor_plan != scene.name:
            raise UserError(f"task file {task_file} is on {task.floor_plan}, not {scene.name}")
        world_doc = task.world
    else:
        from egoagent.sim import vocab
        from egoagent.sim.tasks import TASK_TYPES, sample_task

        kinds = [t for t in TASK_TYPES if scene.room in vocab.ALL_GOALS_VALID.get(t, ())]
        world_doc = sample_task(scene.name, kinds[0], seed).world if kinds else {}
    world = World(geometry(scene.name), world_doc, pose)
    frames = Renderer().render(world)
    img = side_by_side(frames)
    if not cv2.imwrite(str(out), cv2.cvtColor(img, cv2.COLOR_RGB2BGR)):
        raise UserError(f"could not write {out}")
    things = sum(1 for i, c in frames.pixel_counts().items() if i >= 16 and c >= 10)
    typer.echo(
        f"wrote {out} ({img.shape[1]}x{img.shape[0]}: RGB | depth | instances; {things} things in view)"
    )


def trace_video(trace: Path, out: Path, strip: int) -> None:
    import json

    from egoagent.sim.camera_video import write_video

    if not trace.exists():
        raise UserError(f"trace {trace} does not exist")
    try:
        doc = json.loads(trace.read_text())
    except (ValueError, UnicodeDecodeError):
        raise UserError(
            f"{trace} is not a JSON trace", "give a trace written by `egoagent run --trace`"
        ) from None
    n, differ = write_video(doc, out, trace_env, strip)
    typer.echo(
        f"wrote {out} ({n} frames)" + (f"; {differ} steps replayed with another outcome" if differ else "")
    )


def _trace_group(app: typer.Typer) -> typer.Typer | None:
    """The `trace` command group (registered by run_cmds), to add `trace video` to."""
    for g in app.registered_groups:
        if g.name == "trace" and g.typer_instance is not None:
            return g.typer_instance
    return None


def register(app: typer.Typer) -> None:
    group = _trace_group(app)
    if group is not None:

        @group.command("video")
        def video(
            trace: Annotated[Path, typer.Argument(help="a trace written by `egoagent run --trace`")],
            out: Annotated[Path, typer.Option("--out", help="episode.mp4, episode.gif, or a PNG strip")],
            strip: Annotated[int, typer.Option("--strip", help="steps in a PNG strip")] = 6,
        ) -> None:
            """Replay an episode: egocentric RGB beside a top-down map (path, pose, detections, plan step)."""
            trace_video(trace, out, strip)

    scenes = typer.Typer(help="The 120 ALFRED floor plans.", no_args_is_help=True)
    tasks = typer.Typer(help="Generate tasks on the floor plans.", no_args_is_help=True)
    app.add_typer(scenes, name="scenes")
    app.add_typer(tasks, name="tasks")

    @scenes.command("list")
    def scenes_list() -> None:
        """Print every floor plan with its room type and size."""
        for name in list_scenes():
            s = load_scene(name)
            typer.echo(
                f"{name:14s} {s.room:11s} {len(s.reachable):4d} positions {len(s.receptacles):3d} receptacles"
            )

    @scenes.command("show")
    def scenes_show(
        name: str,
        png: Annotated[Path | None, typer.Option("--png", help="also draw the map to this PNG file")] = None,
    ) -> None:
        """Print a top-down map of a floor plan with its receptacles."""
        scene = load_scene(name)
        typer.echo(text_map(scene))
        if png is not None:
            if png.parent and not png.parent.exists():
                raise UserError(
                    f"directory {png.parent} does not exist", "give --png a path in an existing directory"
                )
            save_png(scene, png)
            typer.echo(f"wrote {png}")

    @scenes.command("render")
    def scenes_render(
        name: str,
        pose: Annotated[
            str, typer.Option("--pose", help="X,Z,ROT,HOR: a reachable position, heading, horizon")
        ],
        out: Annotated[Path, typer.Option("--out", help="PNG file: RGB | depth | instances side by side")],
        task: Annotated[
            Path | None,
            typer.Option("--task", help="a task JSON whose world to draw (default: a sampled one)"),
        ] = None,
        seed: Annotated[int, typer.Option("--seed", help="seed of the sampled placement")] = 0,
    ) -> None:
        """Render the egocentric view from a pose: RGB, depth and instance frames side by side."""
        write_render(name, pose, out, task, seed)

    @tasks.command("sample")
    def tasks_sample(
        type_: Annotated[str, typer.Option("--type", help="task type, e.g. pick_heat_then_place_in_recep")],
        scene: Annotated[str, typer.Option("--scene", help="floor plan, e.g. FloorPlan1")],
        seed: Annotated[int, typer.Option("--seed", help="random seed")] = 0,
    ) -> None:
        """Sample a solvable task and print it as JSON (TaskSpec)."""
        from egoagent.sim.tasks import sample_task

        typer.echo(sample_task(scene, type_, seed).model_dump_json(indent=2))
