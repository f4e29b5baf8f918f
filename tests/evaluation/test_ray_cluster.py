"""The Ray backend on a two-node cluster simulated on this machine (``ray.cluster_utils.Cluster``): episodes spread
over both nodes, and removing one node mid-run loses and duplicates nothing.

The cluster (1 CPU per node, no dashboard, its files in its own temporary directory) is built for this test and
shut down in the fixture's finaliser.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections import Counter
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from eval_fakes import HERE, episodes, fake_episode, fake_task

from egoagent.config import Config
from egoagent.evaluation.runner import run_batch

pytestmark = pytest.mark.slow


@pytest.fixture
def two_nodes(tmp_path: Path) -> Iterator[tuple[Any, Any]]:
    ray = pytest.importorskip("ray")
    from ray.cluster_utils import Cluster

    tmp = tempfile.mkdtemp(prefix="egoray-", dir="/tmp")  # short: Ray's socket paths must fit in 107 bytes
    cluster = None
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("RAY_TMPDIR", tmp)
        mp.setenv("RAY_USAGE_STATS_ENABLED", "0")
        mp.setenv("PYTHONPATH", os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")]))
        mp.setenv("EVAL_FAKE_DELAY", "0.4")
        mp.setenv("EVAL_FAKE_LOG", str(tmp_path / "log"))
        try:
            cluster = Cluster(
                initialize_head=True, head_node_args={"num_cpus": 1, "include_dashboard": False}
            )
            worker = cluster.add_node(num_cpus=1)
            ray.init(address=cluster.address, log_to_driver=False)
            yield cluster, worker
        finally:
            ray.shutdown()
            if cluster is not None:
                cluster.shutdown()
            shutil.rmtree(tmp, ignore_errors=True)


def test_two_nodes_share_the_episodes_and_losing_one_loses_nothing(
    tmp_path: Path, two_nodes: tuple[Any, Any]
) -> None:
    cluster, worker = two_nodes
    cfg = Config()
    cfg.eval.gt_goal, cfg.eval.backend = True, "ray"
    seen: list[dict[str, Any]] = []
    removed_after: list[int] = []

    def on_done(record: dict[str, Any]) -> None:
        seen.append(record)
        if not removed_after and len({r["node"] for r in seen}) == 2:
            # both nodes have run an episode, and each actor holds its next one: the worker node goes away now
            cluster.remove_node(worker)
            removed_after.append(len(seen))

    res = run_batch(
        episodes(12), cfg, tmp_path / "run", episode_fn=fake_episode, make_task=fake_task, on_done=on_done
    )
    assert removed_after and removed_after[0] < 10, "episodes ran on both nodes early in the run"
    ids = [r["episode_id"] for r in res.records]
    assert sorted(ids) == sorted(f"fake/{i}" for i in range(12)) and res.ran == 12
    assert len(seen) == 12  # each episode reported once
    assert sum(res.nodes.values()) == 12 and len(res.nodes) == 2
    survivor = next(n for n in res.nodes if seen[-1]["node"] == n)
    after = seen[removed_after[0] + 1 :]  # (the next record may be one the worker node sent just before)
    assert all(r["node"] == survivor for r in after)  # after the removal, only the head node runs episodes
    retried = [r for r in res.records if r["retried"]]
    assert len(retried) == 1 and retried[0]["node"] == survivor  # the episode the removed node was running
    # run again, not given up as a dead worker's (seed 7's episode raises, on either attempt)
    assert "died" not in (retried[0]["error"] or ""), retried[0]
    runs = Counter((tmp_path / "log").read_text().split())
    assert set(runs) == {f"fake-{i}" for i in range(12)}
    assert sum(runs.values()) in (12, 13)  # only the lost episode ran twice (once, if it had not started yet)
