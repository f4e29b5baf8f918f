"""`make bench-babyai`: egoagent on BabyAI's BossLevel and GoToImpUnlock (seeds 0-99), beside the BabyAI bot.

The bot (``minigrid.utils.baby_ai_bot.BabyAIBot``, which reads the verifier's resolved targets and the true grid
masked to what it has seen) runs on the same seeds in the same process, one episode at a time, each bounded by a
wall-clock limit: a ``replan`` that does not return in time is the bot's failure. Success is the environment's own
(a positive reward at termination) for both. Readable lines per level, then one JSON line (also written to
``results/bench/babyai.json``)::

    {"bench": "babyai", "levels": {"BossLevel": {"success_rate": ..., "mean_steps": ..., "bot_mean_steps": ...,
     "p50_s": ...}, ...}}

``mean_steps`` is egoagent's over every seed, ``bot_mean_steps`` the bot's over the seeds it solved, and the ratio
line compares the two on the seeds the bot solved. ``p50_s`` is egoagent's median wall time per episode, and
``unsolvable_seeds`` the seeds no agent can win (``egoagent.bench.babyai_solvable``, from the true grid).
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import statistics
import time
from typing import Any

from egoagent.bench.babyai_solvable import unsolvable_seeds
from egoagent.config import REPO_ROOT
from egoagent.processes import alarm

LEVELS = ("BossLevel", "GoToImpUnlock")
BOT_LIMIT_S = 20.0


class _Hang(Exception):
    pass


def bot_episode(level: str, seed: int, limit_s: float = BOT_LIMIT_S) -> tuple[bool, int, float]:
    """The BabyAI bot on one seed: (success, steps, wall seconds); a hang past ``limit_s`` or a crash fails."""
    import gymnasium as gym
    import minigrid  # noqa: F401 - registers the levels
    from minigrid.utils.baby_ai_bot import BabyAIBot

    env = gym.make(f"BabyAI-{level}-v0")
    with contextlib.redirect_stdout(io.StringIO()):
        env.reset(seed=seed)

    t0 = time.perf_counter()
    steps, won = 0, False
    try:
        with alarm(limit_s, _Hang):
            bot = BabyAIBot(env)
            while True:
                action = bot.replan()
                _obs, reward, terminated, truncated, _info = env.step(action)
                steps += 1
                if terminated or truncated:
                    won = bool(terminated and float(reward) > 0)
                    break
    except _Hang:
        won = False
    except Exception:  # noqa: BLE001 - the bot's own crash (an assertion in its planner) is its failure
        won = False
    finally:
        env.close()
    return won, steps, time.perf_counter() - t0


def run(levels: list[str], seeds: list[int], planner: str) -> dict[str, Any]:
    from egoagent.agent.episode import run_episode
    from egoagent.config import load_config
    from egoagent.domains.babyai.env import make_task

    cfg = load_config(None, ["env.name=babyai", f"planner.name={planner}"])
    out: dict[str, Any] = {}
    for level in levels:
        ours: list[tuple[bool, int, float]] = []
        bots: list[tuple[bool, int, float]] = []
        for seed in seeds:
            t = time.perf_counter()
            doc = run_episode(make_task(level, seed), cfg)
            wall = time.perf_counter() - t
            r = doc["result"]
            ours.append((bool(r["success"]), int(r["path_length"]), wall))
            bots.append(bot_episode(level, seed))
        solved_by_bot = [i for i, b in enumerate(bots) if b[0]]
        ours_mean = statistics.mean(o[1] for o in ours)
        bot_mean = statistics.mean(bots[i][1] for i in solved_by_bot) if solved_by_bot else float("nan")
        ours_same = statistics.mean(ours[i][1] for i in solved_by_bot) if solved_by_bot else float("nan")
        p50 = statistics.median(o[2] for o in ours)
        sr = sum(o[0] for o in ours) / len(ours)
        bot_sr = len(solved_by_bot) / len(bots)
        hangs = sum(1 for b in bots if not b[0] and b[2] >= BOT_LIMIT_S)
        print(
            f"{level:14s} egoagent: success {100 * sr:5.1f}%  mean steps {ours_mean:6.1f}  p50 {p50:.2f} s  "
            f"p90 {statistics.quantiles([o[2] for o in ours], n=10)[-1]:.2f} s"
        )
        print(
            f"{'':14s} bot:      success {100 * bot_sr:5.1f}%  mean steps {bot_mean:6.1f} (seeds it solved; "
            f"{hangs} hung past {BOT_LIMIT_S:g} s)"
        )
        print(
            f"{'':14s} ratio of mean steps on the seeds the bot solved: {ours_same:.1f} / {bot_mean:.1f} = "
            f"{ours_same / bot_mean:.2f}",
            flush=True,
        )
        bad = unsolvable_seeds(level, seeds)
        print(
            f"{'':14s} unsolvable for any agent (babyai_solvable): {len(bad)} seeds {bad}; highest possible "
            f"success {100 * (len(seeds) - len(bad)) / len(seeds):.1f}%",
            flush=True,
        )
        out[level] = {
            "success_rate": round(sr, 4),
            "mean_steps": round(ours_mean, 2),
            "bot_mean_steps": round(bot_mean, 2),
            "p50_s": round(p50, 3),
            "unsolvable_seeds": bad,
        }
    return out


def bot_only(levels: list[str], seeds: list[int]) -> dict[str, Any]:
    """The bot alone on each level (the anchor for ``make eval-babyai``'s table): success, mean steps over the
    seeds it solved, hangs, and each seed's (success, steps) so egoagent's runs can be compared seed by seed."""
    out: dict[str, Any] = {}
    for level in levels:
        runs = [bot_episode(level, s) for s in seeds]
        solved = [r for r in runs if r[0]]
        out[level] = {
            "success_rate": round(len(solved) / len(runs), 4),
            "mean_steps": round(statistics.mean(r[1] for r in solved), 2) if solved else None,
            "hangs": sum(1 for r in runs if not r[0] and r[2] >= BOT_LIMIT_S),
            "per_seed": {str(s): [r[0], r[1]] for s, r in zip(seeds, runs, strict=True)},
        }
        print(
            f"{level:16s} bot: success {100 * out[level]['success_rate']:5.1f}%  mean steps "
            f"{out[level]['mean_steps']}  hangs {out[level]['hangs']}",
            flush=True,
        )
    return out


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--levels", default=",".join(LEVELS))
    ap.add_argument("--seeds", type=int, default=100, help="seeds 0..N-1")
    ap.add_argument("--planner", default="fast-downward")
    ap.add_argument(
        "--bot-only", action="store_true", help="the bot alone (to results/bench/babyai_bot.json)"
    )
    args = ap.parse_args(argv)
    levels = [x.strip() for x in args.levels.split(",") if x.strip()]
    if args.bot_only:
        doc = {
            "bench": "babyai_bot",
            "seeds": args.seeds,
            "levels": bot_only(levels, list(range(args.seeds))),
        }
        path = REPO_ROOT / "results" / "bench" / "babyai_bot.json"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(doc) + "\n")
        print(json.dumps({k: v for k, v in doc.items() if k != "levels"} | {"file": str(path)}), flush=True)
        return
    print(
        f"bench-babyai: {', '.join(levels)}, seeds 0-{args.seeds - 1}, planner {args.planner}, minigrid 3.2.0"
    )
    figures = {"bench": "babyai", "levels": run(levels, list(range(args.seeds)), args.planner)}
    path = REPO_ROOT / "results" / "bench" / "babyai.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(figures, indent=2) + "\n")
    tmp.replace(path)
    print(json.dumps(figures), flush=True)


if __name__ == "__main__":
    main()
