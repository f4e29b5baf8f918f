"""Which BabyAI seeds no agent can solve: a check on minigrid's true grid, for benchmarks only (never the agent).

A seed counts as solvable when every object its mission names (type and colour; location words are ignored) can be
reached from the start: a breadth-first search over the grid that stops at walls and at locked doors whose key it
has not reached, then starts again with the keys it did reach (lying free or inside a box), until no new key turns
up. A door the mission says to open must also be unlocked or have its key reached. It over-approximates what an agent can do (objects are passable, since they can be moved aside), so a seed it
calls unsolvable is unsolvable for any agent: the environment's success check can never fire there.

``python -m egoagent.bench.babyai_solvable --level GoToImpUnlock --seeds 100`` prints the unsolvable seeds;
``--run DIR`` (an ``egoagent eval --env babyai`` run, as ``make eval-babyai`` writes) prints each level's success
over all its seeds and over the seeds some agent can solve.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
from pathlib import Path
from typing import Any

from egoagent import graphs


def _descs(instr: Any) -> list[tuple[Any, bool]]:
    """Every object description of a (possibly compound) BabyAI instruction, each with whether it must be opened."""
    out = []
    for attr in ("instr_a", "instr_b"):
        if hasattr(instr, attr):
            out += _descs(getattr(instr, attr))
    opens = type(instr).__name__ == "OpenInstr"
    for attr in ("desc", "desc_move", "desc_fixed"):
        if hasattr(instr, attr):
            out.append((getattr(instr, attr), opens))
    return out


def _in_grid(grid: Any, c: tuple[int, int]) -> list[tuple[int, int]]:
    """The four cells next to ``c`` that lie in the grid."""
    out = ((c[0] + 1, c[1]), (c[0] - 1, c[1]), (c[0], c[1] + 1), (c[0], c[1] - 1))
    return [n for n in out if 0 <= n[0] < grid.width and 0 <= n[1] < grid.height]


def reachable_objects(env: Any) -> tuple[list[Any], set[str]]:
    """The world objects reachable from the agent's start, opening locked doors only with keys reached first, and
    the colours of the keys reached."""
    base = env.unwrapped
    grid = base.grid
    start = tuple(base.agent_pos)
    keys: set[str] = set()

    def walkable(c: tuple[int, int]) -> list[tuple[int, int]]:
        """The cells next to ``c`` the agent can walk onto: no wall, no locked door whose key it has not reached."""
        out = []
        for n in _in_grid(grid, c):
            cell = grid.get(*n)
            if cell is None or not (
                cell.type == "wall" or (cell.type == "door" and cell.is_locked and cell.color not in keys)
            ):
                out.append(n)
        return out

    while True:
        reached = graphs.distances([start], walkable)
        # what it comes to: every cell it walks onto and every locked door it stands before, each with its content
        touched = {n for c in reached for n in _in_grid(grid, c)} - {start}
        found: list[Any] = []
        new_keys: set[str] = set()
        for x, y in sorted(touched):
            cell = grid.get(x, y)
            if cell is None or cell.type == "wall":
                continue
            found.append(cell)
            inner = getattr(cell, "contains", None)
            for thing in (cell, inner):
                if thing is not None and thing.type == "key":
                    new_keys.add(thing.color)
            if inner is not None:
                found.append(inner)
        if new_keys <= keys:
            return found, keys
        keys |= new_keys


def solvable(env: Any) -> bool:
    """True unless some object the mission names can never be reached (see the module docstring)."""
    found, keys = reachable_objects(env)
    return all(
        any(
            d.type == o.type
            and (d.color is None or d.color == o.color)
            and not (opens and getattr(o, "is_locked", False) and o.color not in keys)
            for o in found
        )
        for d, opens in _descs(env.unwrapped.instrs)
    )


def unsolvable_seeds(level: str, seeds: list[int]) -> list[int]:
    """The seeds of ``BabyAI-<level>-v0`` among ``seeds`` that no agent can solve."""
    import gymnasium as gym
    import minigrid  # noqa: F401 - registers the levels

    env = gym.make(f"BabyAI-{level}-v0")
    bad = []
    for seed in seeds:
        with contextlib.redirect_stdout(io.StringIO()):  # level generation prints "Sampling rejected"
            env.reset(seed=seed)
        if not solvable(env):
            bad.append(seed)
    env.close()
    return bad


def run_table(run: Path) -> str:
    """A markdown table of an eval run's BabyAI levels: seeds, success over all of them, the unsolvable seeds and
    success over the solvable ones, level by level in name order."""
    by_level: dict[str, dict[int, bool]] = {}
    for f in sorted((run / "records").glob("*.json")):
        r = json.loads(f.read_text())
        if r.get("env") == "babyai":
            by_level.setdefault(str(r["task_type"]), {})[int(r["seed"])] = bool(r["success"])
    rows = [
        "| Level | Seeds | Success % | Unsolvable seeds | Success % over solvable seeds |",
        "|---|---:|---:|---|---:|",
    ]
    for level, runs in by_level.items():
        bad = set(unsolvable_seeds(level, sorted(runs)))
        ok = [s for s in runs if s not in bad]
        over = 100 * sum(runs[s] for s in ok) / len(ok) if ok else float("nan")
        rows.append(
            f"| {level} | {len(runs)} | {100 * sum(runs.values()) / len(runs):.1f} | "
            f"{', '.join(map(str, sorted(bad))) or 'none'} | {over:.1f} |"
        )
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--level", default="GoToImpUnlock", help="a BabyAI level name, e.g. GoToImpUnlock")
    ap.add_argument("--seeds", type=int, default=100, help="seeds 0..N-1")
    ap.add_argument("--run", type=Path, default=None, help="an eval run directory: its levels' table")
    args = ap.parse_args(argv)
    if args.run is not None:
        if not (args.run / "records").is_dir():
            print(
                f"error: {args.run} holds no eval records; give the --out directory of egoagent eval --env babyai"
            )
            raise SystemExit(2)
        print(run_table(args.run))
        return
    bad = unsolvable_seeds(args.level, list(range(args.seeds)))
    print(f"{args.level}, seeds 0-{args.seeds - 1}: {len(bad)} unsolvable for any agent: {bad}")
    print(f"highest success rate any agent can reach: {100 * (args.seeds - len(bad)) / args.seeds:.1f}%")


if __name__ == "__main__":
    main()
