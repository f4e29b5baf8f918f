"""The randomized kill test: the eval driver killed with SIGKILL at random moments of one run, each time resumed.

``kill_test`` runs ``egoagent eval`` (the real command, in its own process) once without interruption, then again
in another directory, killing the driver ``kills`` times at moments drawn from a seeded generator, each kill
followed by ``egoagent eval ... --resume``; the last resume runs to the end. It then checks that every episode has
exactly one record and one trace, that no temporary file and no process of the run is left (the workers die with
the driver, the planner servers when their worker's pipe closes; the planner scratch directories of killed
workers, which nothing can remove at a SIGKILL, are counted apart), and that the metrics, and every episode's
result, equal the uninterrupted run's. The kills are spread over the run's progress, not over wall time: kill i
waits until a number of episodes drawn from the i-th of ``kills`` equal shares of the run are done and a worker of
that driver runs one, then a moment drawn from 0 to one episode's mean time; where each landed (episodes done, and
the episodes running) is in the figures.
"""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
import uuid
from pathlib import Path
from typing import Any

from egoagent.bench import procs
from egoagent.bench.procs import check_run
from egoagent.evaluation.store import RunDir

RECORD_KEYS = ("success", "gc_met", "gc_total", "path_length", "failures", "failure_mode", "faults")
METRIC_KEYS = ("SR", "GC", "PLWSR", "PLWGC", "episodes", "errors", "per_type", "failures", "faults")
CLI = "from egoagent.cli import main; raise SystemExit(main())"


def eval_command(suite: str, limit: int | None, workers: int, out: Path, overrides: list[str]) -> list[str]:
    cmd = [sys.executable, "-c", CLI, "eval", "--suite", suite, "--gt-goal", "--workers", str(workers)]
    cmd += ["--limit", str(limit)] if limit else []
    for o in overrides:
        cmd += ["--set", o]
    return cmd + ["--out", str(out), "--resume"]


def _records(path: Path) -> int:
    folder = path / "records"
    return len(list(folder.glob("*.json"))) if folder.exists() else 0


def _results(path: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """The run's metrics (without the run's own facts: commit, times) and each episode's result."""
    metrics = json.loads((path / "metrics.json").read_text())
    per_episode = {r["episode_id"]: {k: r.get(k) for k in RECORD_KEYS} for r in RunDir(path).records()}
    return {k: metrics.get(k) for k in METRIC_KEYS}, per_episode


def kill_test(
    out: Path,
    kills: int = 20,
    seed: int = 0,
    suite: str = "valid_unseen",
    limit: int | None = 200,
    workers: int = 2,
    overrides: list[str] | None = None,
    timeout: float = 1800.0,
) -> dict[str, Any]:
    """Run the test in ``out`` (emptied first); its figures, with ``ok`` true when every check held."""
    overrides = ["sim.faults.enabled=true", "sim.faults.rate=0.05"] if overrides is None else overrides
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True)
    tag = uuid.uuid4().hex
    ref, killed = out / "reference", out / "killed"
    ref_tmp, killed_tmp = out / "tmp-reference", out / "tmp-killed"  # each run's private TMPDIR
    ref_tmp.mkdir()
    killed_tmp.mkdir()
    env = {**os.environ, procs.TAG_VAR: tag, "TMPDIR": str(killed_tmp)}

    t0 = time.perf_counter()
    p = _spawn(
        eval_command(suite, limit, workers, ref, overrides), env | {"TMPDIR": str(ref_tmp)}, out / "ref.log"
    )
    first = None
    while p.poll() is None:
        if first is None and _records(ref):
            first = time.perf_counter() - t0
        time.sleep(0.05)
    ref_s = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError(f"the uninterrupted run failed (exit {p.returncode}); see {out / 'ref.log'}")
    start_s = first if first is not None else ref_s
    from egoagent.evaluation.episodes import read_jsonl

    order = {e.episode_id: i for i, e in enumerate(read_jsonl(ref / "episodes.jsonl")[1])}
    n = len(order)
    # one worker's mean time for an episode, once started: the kill lands within about one episode of its target
    episode_s = max(0.05, (ref_s - start_s) * workers / max(1, n))
    rng = random.Random(seed)
    targets = kill_targets(rng, n, kills)

    log: list[dict[str, Any]] = []
    left_commands: list[str] = []  # what outlived a kill or the final run (their number: processes left)
    t1 = time.perf_counter()
    for i, target in enumerate(targets):
        p = _spawn(eval_command(suite, limit, workers, killed, overrides), env, out / "killed.log")
        before = _records(killed)
        reached = _progress(
            killed, target, time.time(), p
        )  # episodes done >= target, and one of ours running
        delay = rng.uniform(0.0, episode_s)
        try:
            p.wait(timeout=delay if reached else 0.0)
            log.append({"kill": i, "target": target, "killed": False, "exit": p.returncode})
            if p.returncode != 0:
                raise RuntimeError(f"a resumed run failed (exit {p.returncode}); see {out / 'killed.log'}")
            break  # the run finished before this kill: nothing left to interrupt
        except subprocess.TimeoutExpired:
            done, running = _records(killed), sorted(order.get(e, -1) for e in RunDir(killed).running_ids())
            os.kill(p.pid, signal.SIGKILL)  # the driver only: the rest must end by itself
            p.wait()
        left = procs.wait_gone(tag, timeout=15.0)
        left_commands += [cmd[:200] for cmd in left.values()]
        for pid in left:  # do not let a leak spoil the next round; it is counted above
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        log.append(
            {
                "kill": i,
                "target": target,
                "killed": True,
                "records_before": before,
                "done_at_kill": done,  # episodes with a record when the SIGKILL was sent
                "running_at_kill": running,  # the episodes (their index in the run) workers were running
                "after_s": round(delay, 2),
                "after": _records(killed),
            }
        )
        if time.perf_counter() - t1 > timeout:
            break
    p = _spawn(eval_command(suite, limit, workers, killed, overrides), env, out / "final.log")
    p.wait(timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError(f"the final resume failed (exit {p.returncode}); see {out / 'final.log'}")
    left_commands += [cmd[:200] for cmd in procs.wait_gone(tag, timeout=15.0).values()]

    episodes = read_jsonl(killed / "episodes.jsonl")[1]
    check = check_run(killed, episodes)
    ref_metrics, ref_eps = _results(ref)
    got_metrics, got_eps = _results(killed)
    temp_paths = [str(p) for p in procs.temp_files(ref, killed) + procs.private_tmp_left(ref_tmp)]
    temp = len(temp_paths)
    # A worker killed with its driver cannot remove its planner scratch directory (egoagent.planning.scratch):
    # counted apart, as what SIGKILL leaves, not what a run leaves.
    scratch = [p for p in procs.private_tmp_left(killed_tmp) if p.parent == killed_tmp]
    landed = [k for k in log if k["killed"]]
    figures = {
        "suite": suite,
        "episodes": len(episodes),
        "kills": len(landed),
        "kills_while_running": sum(1 for k in landed if k["running_at_kill"]),
        "kill_targets": targets,
        "done_at_kills": [k["done_at_kill"] for k in landed],
        "episode_s": round(episode_s, 2),
        "uninterrupted_s": round(ref_s, 1),
        "killed_run_s": round(time.perf_counter() - t1, 1),
        "records": check["records"],
        "lost": check["lost"],
        "duplicated": check["duplicated"],
        "strays": check["strays"],
        "temp_files_left": temp,
        "scratch_dirs_left_by_killed_workers": len(scratch),
        "processes_left": len(left_commands),
        "processes_left_commands": left_commands,
        "temp_files_left_paths": temp_paths,
        "metrics_equal": got_metrics == ref_metrics,
        "episodes_equal": got_eps == ref_eps,
        "episodes_differing": sorted(k for k in ref_eps if got_eps.get(k) != ref_eps[k])[:10],
        "log": log,
    }
    figures["ok"] = bool(
        figures["metrics_equal"]
        and figures["episodes_equal"]
        and check["records"] == len(episodes)
        and not (check["lost"] or check["duplicated"] or check["strays"] or temp or left_commands)
    )
    return figures


def kill_targets(rng: random.Random, episodes: int, kills: int) -> list[int]:
    """How many episodes are to be done at each kill: one drawn uniformly from each of ``kills`` equal shares of
    1 .. episodes - 1, so that the kills are random and spread over the whole run (a moment drawn from wall time
    fell near the start: each resumed driver first pays the workers' start-up)."""
    span = max(1, episodes - 1)
    out = []
    for i in range(kills):
        lo, hi = 1 + i * span // kills, (i + 1) * span // kills
        out.append(rng.randint(lo, max(lo, hi)))
    return out


def _progress(run: Path, target: int, since: float, p: subprocess.Popen[bytes], limit: float = 600.0) -> bool:
    """Wait until ``target`` episodes of the run are done and a worker of this driver runs one (a ``running/``
    marker newer than ``since``); False if the driver ended first."""
    deadline = time.monotonic() + limit
    while p.poll() is None and time.monotonic() < deadline:
        folder = run / "running"
        try:
            if (
                _records(run) >= target
                and folder.exists()
                and any(m.stat().st_mtime >= since for m in folder.iterdir())
            ):
                return True
        except FileNotFoundError:  # a marker removed while looking
            pass
        time.sleep(0.02)
    return p.poll() is None


def _spawn(cmd: list[str], env: dict[str, str], log: Path) -> subprocess.Popen[bytes]:
    """Start ``cmd`` with its output appended to ``log`` (the file is the child's alone once it runs)."""
    with open(log, "ab") as f:
        return subprocess.Popen(cmd, env=env, stdout=f, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)


def report_line(k: dict[str, Any]) -> str:
    return (
        f"kill test: {k['kills']} SIGKILLs of the driver over {k['episodes']} episodes, with "
        f"{', '.join(map(str, k['done_at_kills']))} episodes done at them ({k['kills_while_running']} while "
        f"episodes ran), each resumed: {k['records']} records, lost {k['lost']}, duplicated {k['duplicated']}, "
        f"temp files left {k['temp_files_left']} (and {k['scratch_dirs_left_by_killed_workers']} planner scratch "
        f"dirs of killed workers), processes left {k['processes_left']}, metrics equal to the uninterrupted "
        f"run's: {k['metrics_equal']} (every episode's result: {k['episodes_equal']}); uninterrupted "
        f"{k['uninterrupted_s']:.0f} s, killed and resumed {k['killed_run_s']:.0f} s"
    )
