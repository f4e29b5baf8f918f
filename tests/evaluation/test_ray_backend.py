"""The Ray backend on a local cluster: the same records and traces as the process pool, dead actors cost a retry,
and without Ray the command says how to install it.

One local Ray cluster (2 CPUs, no dashboard, its files in its own temporary directory) serves the whole module and
is shut down at its end. Its workers import the test helpers through PYTHONPATH.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from eval_fakes import HERE, episodes, fake_episode, fake_task

from egoagent.cli import main
from egoagent.config import Config
from egoagent.errors import UserError
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.store import RunDir

TIMING = {"times", "planner_time", "wall_s", "worker", "finished", "node"}  # may differ between backends


def without_timing(doc: Any) -> Any:
    """``doc`` without timing and placement fields, at any depth; a trace's config without its ``eval`` part
    (which names the backend)."""
    if isinstance(doc, dict):
        return {k: without_timing(v) for k, v in doc.items() if k not in TIMING}
    if isinstance(doc, list):
        return [without_timing(v) for v in doc]
    return doc


def episode_docs(run: RunDir) -> dict[str, tuple[Any, Any]]:
    out = {}
    for record in run.records():
        trace = json.loads(run.trace_path(record["episode_id"]).read_text())
        if isinstance(trace.get("config"), dict):
            trace["config"].pop("eval", None)
        out[record["episode_id"]] = (without_timing(record), without_timing(trace))
    return out


def ray_config(**eval_keys: Any) -> Config:
    cfg = Config()
    cfg.eval.gt_goal = True
    cfg.eval.backend = "ray"
    for k, v in eval_keys.items():
        setattr(cfg.eval, k, v)
    return cfg


@pytest.fixture(scope="module")
def local_ray() -> Iterator[None]:
    ray = pytest.importorskip("ray")
    tmp = tempfile.mkdtemp(prefix="egoray-", dir="/tmp")  # short: Ray's socket paths must fit in 107 bytes
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("RAY_TMPDIR", tmp)
        mp.setenv("RAY_USAGE_STATS_ENABLED", "0")
        mp.setenv("PYTHONPATH", os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]))
        mp.setenv("EVAL_FAKE_MARKS", tmp)
        ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False)
        try:
            yield
        finally:
            ray.shutdown()
            shutil.rmtree(tmp, ignore_errors=True)


def test_without_ray_the_backend_says_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` now raises ImportError
    out = tmp_path / "r"
    assert main(["eval", "--suite", "smoke", "--gt-goal", "--backend", "ray", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "pip install 'egoagent[ray]'" in err and "Traceback" not in err
    with pytest.raises(UserError, match="egoagent\\[ray\\]"):
        run_batch(episodes(2), ray_config(), out, episode_fn=fake_episode, make_task=fake_task)
    assert not out.exists()  # nothing written


def test_fake_episodes_on_ray_are_the_pools(tmp_path: Path, local_ray: None) -> None:
    eps = episodes(8)  # seed 7 raises: an error record on both backends
    pool_cfg = ray_config()
    pool_cfg.eval.backend = "pool"
    run_batch(eps, pool_cfg, tmp_path / "pool", workers=2, episode_fn=fake_episode, make_task=fake_task)
    res = run_batch(eps, ray_config(), tmp_path / "ray", episode_fn=fake_episode, make_task=fake_task)
    assert res.ran == 8 and sum(res.nodes.values()) == 8
    assert episode_docs(res.run) == episode_docs(RunDir(tmp_path / "pool"))
    assert {r["worker"] for r in res.records} != {os.getpid()}  # the actors ran them, not the driver
    assert len({r["worker"] for r in res.records}) <= 2  # 8 episodes in at most 2 actor processes: kept warm
    again = run_batch(
        eps, ray_config(), tmp_path / "ray", resume=True, episode_fn=fake_episode, make_task=fake_task
    )
    assert again.ran == 0 and again.skipped == 8


def _dies(task, config, *, goal_text=None):  # type: ignore[no-untyped-def]
    """Seed 2 kills its worker the first time only; seed 4 every time."""
    mark = Path(os.environ["EVAL_FAKE_MARKS"]) / f"died-{task.task_id}"
    if task.seed == 4 or (task.seed == 2 and not mark.exists()):
        mark.touch()
        os._exit(3)
    return fake_episode(task, config)


@pytest.mark.slow  # three actors die and are replaced: a new process each
def test_a_dead_actor_costs_only_the_retry_of_its_episode(tmp_path: Path, local_ray: None) -> None:
    res = run_batch(episodes(6), ray_config(), tmp_path / "d", episode_fn=_dies, make_task=fake_task)
    ids = [r["episode_id"] for r in res.records]
    assert sorted(ids) == sorted(f"fake/{i}" for i in range(6)) and len(ids) == len(set(ids)) == res.ran
    by_seed = {r["seed"]: r for r in res.records}
    assert by_seed[2]["retried"] is True and by_seed[2]["attempt"] == 2 and by_seed[2]["success"] is True
    assert by_seed[4]["failure_mode"] == "error" and "died" in by_seed[4]["error"]
    assert all(not by_seed[s]["retried"] for s in (1, 3, 5, 6))
    assert Counter(r["success"] for r in res.records) == Counter({True: 2, False: 4})  # seeds 2 and 6 succeed


@pytest.mark.slow
def test_smoke_suite_on_ray_matches_the_pool_episode_by_episode(
    tmp_path: Path, local_ray: None, capsys: pytest.CaptureFixture[str]
) -> None:
    common = ["eval", "--suite", "smoke", "--gt-goal", "--workers", "2"]
    assert main([*common, "--out", str(tmp_path / "pool")]) == 0
    assert main([*common, "--backend", "ray", "--out", str(tmp_path / "ray")]) == 0
    out = capsys.readouterr().out
    assert "14 episode(s) run" in out and "1 node(s) ran them" in out and ": 14 episode(s)" in out
    pool, ray_run = episode_docs(RunDir(tmp_path / "pool")), episode_docs(RunDir(tmp_path / "ray"))
    assert len(pool) == 14 and list(ray_run) == list(pool)
    for episode_id, docs in pool.items():
        assert ray_run[episode_id] == docs, episode_id
    assert (
        json.loads((tmp_path / "ray" / "metrics.json").read_text())["SR"]
        == json.loads((tmp_path / "pool" / "metrics.json").read_text())["SR"]
    )


def test_actors_beyond_the_clusters_cpus_wait_and_take_no_episode(tmp_path: Path, local_ray: None) -> None:
    res = run_batch(
        episodes(5), ray_config(ray_actors=3), tmp_path / "a", episode_fn=fake_episode, make_task=fake_task
    )
    assert res.ran == 5 and len({r["worker"] for r in res.records}) <= 2  # the cluster has 2 CPUs


class BrokenParser:
    def parse(self, text: str) -> None:
        raise RuntimeError("size mismatch in the checkpoint")


def test_a_language_module_that_cannot_load_stops_the_run_before_any_record(
    tmp_path: Path, local_ray: None
) -> None:
    cfg = ray_config(gt_goal=False)
    with pytest.raises(UserError, match="language module cannot be loaded.*size mismatch"):
        run_batch(
            episodes(3),
            cfg,
            tmp_path / "b",
            episode_fn=fake_episode,
            make_task=fake_task,
            parser=BrokenParser(),
        )
    assert not (tmp_path / "b").exists()


def test_the_pool_marks_a_rerun_episode_too(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("EVAL_FAKE_MARKS", str(tmp_path))
    cfg = ray_config()
    cfg.eval.backend = "pool"
    res = run_batch(episodes(4), cfg, tmp_path / "p", workers=1, episode_fn=_dies, make_task=fake_task)
    by_seed = {r["seed"]: r for r in res.records}
    assert by_seed[2]["retried"] is True and by_seed[2]["attempt"] == 2 and by_seed[2]["success"] is True
    assert by_seed[4]["failure_mode"] == "error" and by_seed[4]["attempt"] == 2
    assert not by_seed[1]["retried"] and not by_seed[3]["retried"]
