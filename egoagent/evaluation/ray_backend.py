"""The Ray backend of ``run_batch``: episodes run in Ray actors that stay warm, and the driver alone writes the run.

Each actor holds one worker state (config, episode and task functions) and loads the language module when it
starts; the first actor up is the run's preflight. Its process keeps the planner server and any model up across
episodes, as a pool worker does. The driver hands each actor one episode at a time (with a second one queued, a
dead actor's lost episodes could not be told apart: the reply of one that finished can die with it), gives it the
next one before it saves the last one's record and trace, and writes them through the same ``RunDir`` as the
process pool. When an actor dies (its process or its whole node), its episode goes back to the front of the queue
for the other actors, and its next record says it was retried; a new actor replaces the dead one where there is
room, and is used once it answers. An episode whose actor died twice while running it is recorded as an error, as
with the pool.

No address starts a local cluster with ``eval.workers`` CPUs, stopped at the end; ``auto`` or ``HOST:PORT`` joins
a running one (``ray start``), which is left running.
"""

from __future__ import annotations

import contextlib
import logging
import os
import signal
import socket
import time
from collections import Counter, deque
from collections.abc import Callable
from typing import Any

from egoagent.errors import UserError
from egoagent.evaluation.episodes import EpisodeSpec
from egoagent.evaluation.worker import (
    WorkerState,
    execute,
    failed_trace,
    make_record,
    preflight,
    stop_for_preflight,
)
from egoagent.extras import require

QUEUED_PER_ACTOR = 1  # so that the episode of an actor that died is the one it was running
CONNECT_TIMEOUT_S = 10.0
# Give up when no actor has been able to run for this long (the cluster lost its nodes).
NO_ACTOR_WAIT_S = 600.0


def require_ray() -> None:
    """A one-line error that says how to install Ray, if it cannot be imported."""
    require("ray", "--backend ray")


def connect(address: str | None, cpus: int) -> bool:
    """Start a local cluster with ``cpus`` CPUs (no address) or join one; True if this call started Ray here. An
    already initialised Ray (a caller that connected itself) is used as it is."""
    require_ray()
    import ray

    if ray.is_initialized():
        return False
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")  # nothing is sent anywhere
    quiet: dict[str, Any] = {"log_to_driver": False, "logging_level": logging.WARNING}
    if not address:
        ray.init(address="local", num_cpus=cpus, include_dashboard=False, **quiet)
        return True
    _check_reachable(address)
    if os.environ.get("PYTHONHASHSEED"):  # the workers of a joined cluster do not inherit the driver's
        quiet["runtime_env"] = {"env_vars": {"PYTHONHASHSEED": os.environ["PYTHONHASHSEED"]}}
    try:
        ray.init(address=address, **quiet)
    except (ConnectionError, RuntimeError, ValueError) as e:
        raise UserError(
            f"cannot join the Ray cluster at {address!r} ({_first_line(e)})",
            "start one with `ray start --head` (README: Running on a cluster), or drop --address for a local one",
        ) from None
    return True


def _check_reachable(address: str) -> None:
    """A HOST:PORT that nothing answers on is a one-line error now (Ray itself would retry for minutes)."""
    host, sep, port = address.rpartition(":")
    if not sep or not port.isdigit() or "://" in address:
        return  # `auto`, or a form Ray resolves itself
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as e:
        raise UserError(
            f"no Ray cluster answers at {address} ({e.strerror or type(e).__name__})",
            "start one with `ray start --head` (README: Running on a cluster), or drop --address for a local one",
        ) from None


class EpisodeActor:
    """One warm worker: runs episodes one at a time and returns their record and trace (it writes nothing)."""

    def __init__(self, state: WorkerState) -> None:
        import ray

        signal.signal(signal.SIGINT, signal.SIG_IGN)  # the driver handles Ctrl-C
        self.state = state
        self.node = f"{ray.util.get_node_ip_address()}/{ray.get_runtime_context().get_node_id()[:8]}"
        from egoagent.evaluation.worker import default_episode_fn

        if state.episode_fn is default_episode_fn:  # import the agent once, when the actor starts
            import egoagent.agent.episode  # noqa: F401
            import egoagent.planning.dispatch  # noqa: F401

    def ready(self) -> str | None:
        """Load the language module (it stays loaded); the error text if it cannot be loaded."""
        return preflight(self.state)

    def run(self, spec: EpisodeSpec, attempt: int) -> tuple[dict[str, Any], dict[str, Any]]:
        record, trace = execute(spec, self.state, attempt)
        record["node"] = self.node
        return record, trace


def _first_line(e: BaseException) -> str:
    lines = [line for line in str(e).splitlines() if line.strip()]
    return lines[-1].strip() if lines else type(e).__name__


def _lost_record(
    spec: EpisodeSpec, state: WorkerState, kind: str, message: str, attempt: int
) -> tuple[dict, dict]:
    err = {"type": kind, "message": message, "traceback": ""}
    trace = failed_trace(spec, None, state.config, "other", err, 0.0)
    return make_record(spec, trace, {}, err, 0.0, attempt), trace


def run_on_ray(
    todo: list[EpisodeSpec],
    state: WorkerState,
    *,
    fresh: bool,
    workers: int | None,
    on_done: Callable[[dict[str, Any]], None] | None,
) -> tuple[int, dict[str, int]]:
    """Run ``todo`` on Ray and save each episode in ``state.run``; (episodes run now, episodes by node)."""
    import ray

    try:
        started = connect(state.config.eval.address, workers or state.config.eval.workers)
    except UserError:
        if fresh:
            state.run.discard()  # nothing recorded: the same command works once the cluster is up
        raise
    actors: list[Any] = []
    try:
        n = state.config.eval.ray_actors or int(ray.cluster_resources().get("CPU", 1))
        remote = ray.remote(num_cpus=1, max_restarts=0, max_task_retries=0)(EpisodeActor)

        def new_actor() -> Any:
            actor = remote.options(scheduling_strategy="SPREAD").remote(state)
            actors.append(actor)  # killed at the end, with the others
            return actor

        for _ in range(max(1, min(n, len(todo)))):
            new_actor()
        return _Driver(list(actors), new_actor, state, on_done, fresh).run(todo)
    finally:
        for actor in actors:
            with contextlib.suppress(Exception):
                ray.kill(actor)
        if started:
            ray.shutdown()


class _Driver:
    """The scheduling loop: hand episodes to idle actors, save what comes back, re-queue what a dead actor held."""

    def __init__(
        self,
        actors: list[Any],
        new_actor: Callable[[], Any],
        state: WorkerState,
        on_done: Callable[[dict[str, Any]], None] | None,
        fresh: bool,
    ):
        from ray.exceptions import ObjectLostError, OwnerDiedError, RayActorError, WorkerCrashedError

        self.lost_errors = (RayActorError, WorkerCrashedError, ObjectLostError, OwnerDiedError)
        self.actors, self.new_actor, self.state, self.on_done = actors, new_actor, state, on_done
        self.fresh = fresh
        self.deaths = state.attempts  # episode id -> deaths of an actor while running it
        self.queue: deque[EpisodeSpec] = deque()
        self.held: list[deque[Any]] = [deque() for _ in actors]  # per actor, its episodes' refs in order
        self.refs: dict[Any, tuple[int, EpisodeSpec]] = {}
        self.pings: dict[Any, int] = {}  # ready() calls of actors that have not answered yet
        self.down: set[int] = set()  # slots whose actor has not answered yet (new, or replacing a dead one)
        self.why = "its actors died"
        self.saved: set[str] = set()
        self.nodes: Counter[str] = Counter()

    def run(self, todo: list[EpisodeSpec]) -> tuple[int, dict[str, int]]:
        import ray

        self.queue.extend(todo)
        for i, actor in enumerate(self.actors):  # an actor gets episodes once it has started (it may never)
            self.down.add(i)
            self.pings[actor.ready.remote()] = i
        idle_since = time.monotonic()
        while self.queue or self.refs:
            if not self.refs and not self.pings:
                if self.fresh and not self.saved:
                    self.state.run.discard()  # nothing recorded: the same command works once it is fixed
                raise UserError(
                    f"no Ray actor is left that can run episodes ({self.why})",
                    "every node needs the same egoagent (`pip install -e '.[ray]'`); finished episodes are "
                    "saved: run the same command with --resume",
                )
            ready, _ = ray.wait([*self.refs, *self.pings], num_returns=1, timeout=30.0)
            if not ready:
                if self.refs:
                    idle_since = time.monotonic()
                elif time.monotonic() - idle_since > NO_ACTOR_WAIT_S:
                    raise UserError(
                        f"no Ray actor could run for {NO_ACTOR_WAIT_S:.0f} s (the cluster lost its nodes?)",
                        "finished episodes are saved: check the cluster, then run the same command with --resume",
                    )
                continue
            ref = ready[0]
            if ref in self.pings:
                self._back(self.pings.pop(ref), ref)
            elif ref in self.refs:
                self._finished(ref)
            idle_since = time.monotonic()
        return len(self.saved), dict(self.nodes)

    def _feed(self, i: int) -> None:
        while i not in self.down and self.queue and len(self.held[i]) < QUEUED_PER_ACTOR:
            spec = self.queue.popleft()
            ref = self.actors[i].run.remote(spec, 1 + self.deaths.get(spec.episode_id, 0))
            self.held[i].append(ref)
            self.refs[ref] = (i, spec)

    def _back(self, i: int, ping: Any) -> None:
        import ray

        try:
            problem = ray.get(ping)
        except self.lost_errors as e:
            self.why = _first_line(e)
            return  # this actor cannot start: its slot takes no more episodes
        if problem:
            if not self.saved and not self.refs:  # the first actor up: nothing has run, stop before anything
                stop_for_preflight(self.state.run, self.fresh, problem)
            self.why = f"the language module cannot be loaded ({problem})"
            return
        self.down.discard(i)
        self._feed(i)

    def _save(self, spec: EpisodeSpec, record: dict[str, Any], trace: dict[str, Any]) -> None:
        if spec.episode_id in self.saved:  # a result that came back twice is counted once
            return
        self.state.run.save_episode(record, trace)
        self.saved.add(spec.episode_id)
        self.nodes[str(record.get("node", "driver"))] += 1
        if self.on_done:
            self.on_done(record)

    def _finished(self, ref: Any) -> None:
        import ray
        from ray.exceptions import RayTaskError

        i, spec = self.refs[ref]
        try:
            record, trace = ray.get(ref)
        except self.lost_errors:
            self._actor_died(i)
            return
        except RayTaskError as e:
            # The episode code cannot raise (execute records what it raises): this is Ray's own failure.
            msg = f"RayTaskError: {str(e).splitlines()[0] if str(e) else ''}"
            record, trace = _lost_record(
                spec, self.state, "RayTaskError", msg, 1 + self.deaths.get(spec.episode_id, 0)
            )
        self.refs.pop(ref)
        self.held[i].remove(ref)
        self._feed(i)  # the actor goes on while the driver writes
        self._save(spec, record, trace)

    def _actor_died(self, i: int) -> None:
        """Keep what the actor finished, blame its first unfinished episode (it was running), re-queue the rest."""
        import ray

        lost: list[EpisodeSpec] = []
        for ref in list(self.held[i]):
            _, spec = self.refs.pop(ref)
            result = None
            if ray.wait([ref], timeout=0)[0]:
                with contextlib.suppress(Exception):
                    result = ray.get(ref)
            if result is not None:
                self._save(spec, *result)
            else:
                lost.append(spec)
        self.held[i].clear()
        if lost:
            spec = lost[0]
            self.deaths[spec.episode_id] = self.deaths.get(spec.episode_id, 0) + 1
            if self.deaths[spec.episode_id] >= 2:
                msg = "the Ray worker running this episode died (its process or its node), twice"
                self._save(
                    spec, *_lost_record(spec, self.state, "WorkerDied", msg, self.deaths[spec.episode_id])
                )
                lost = lost[1:]
        self.queue.extendleft(reversed(lost))  # retried first, in their order
        self.down.add(i)
        with contextlib.suppress(Exception):
            ray.kill(self.actors[i])
        self.actors[i] = self.new_actor()  # placed where there is room; used once it answers
        self.pings[self.actors[i].ready.remote()] = i
        for j in range(len(self.actors)):  # the others take the re-queued episodes now
            self._feed(j)
