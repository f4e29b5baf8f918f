"""`egoagent scenes list|show` and `egoagent tasks sample`: browse the floor plans and generate tasks."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from egoagent.errors import UserError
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


def register(app: typer.Typer) -> None:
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

    @tasks.command("sample")
    def tasks_sample(
        type_: Annotated[str, typer.Option("--type", help="task type, e.g. pick_heat_then_place_in_recep")],
        scene: Annotated[str, typer.Option("--scene", help="floor plan, e.g. FloorPlan1")],
        seed: Annotated[int, typer.Option("--seed", help="random seed")] = 0,
    ) -> None:
        """Sample a solvable task and print it as JSON (TaskSpec)."""
        from egoagent.sim.tasks import sample_task

        typer.echo(sample_task(scene, type_, seed).model_dump_json(indent=2))
