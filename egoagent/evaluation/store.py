"""A run directory: its manifest, one atomically written record and trace per finished episode, and reading them back.

Layout of ``results/<run>/``: ``run.json`` (what is being run and with which config), ``episodes.jsonl`` (the
episode list), ``records/<episode>.json`` (one small result record per finished episode, written last: its presence
is what marks the episode done) and ``traces/<episode>.json`` (the full episode trace). Files are written to a
temporary name, flushed to disk and renamed, so a run killed at any moment leaves each episode either done or not
done, and a resumed run counts every episode exactly once.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import subprocess
from pathlib import Path
from typing import Any

from egoagent.config import REPO_ROOT
from egoagent.errors import UserError
from egoagent.evaluation.episodes import EpisodeSpec, read_jsonl, safe_name, write_jsonl
from egoagent.processes import pid_alive


def write_json_atomic(path: Path, doc: Any) -> None:
    """Write JSON to ``path`` so that readers only ever see the old file or the complete new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with open(tmp, "w") as f:
            json.dump(doc, f, indent=1, default=str)
            f.write("\n")
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except (
        BaseException
    ):  # a full disk, an I/O error, an interrupt: the old file stays and no temporary is left
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def git_commit() -> str | None:
    try:
        out = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=REPO_ROOT, capture_output=True, text=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() or None


def config_hash(config_doc: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(config_doc, sort_keys=True).encode()).hexdigest()[:16]


class RunDir:
    """The files of one evaluation run."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    @property
    def manifest_path(self) -> Path:
        return self.path / "run.json"

    def record_path(self, episode_id: str) -> Path:
        return self.path / "records" / f"{safe_name(episode_id)}.json"

    def trace_path(self, episode_id: str) -> Path:
        return self.path / "traces" / f"{safe_name(episode_id)}.json"

    def exists(self) -> bool:
        return self.manifest_path.exists()

    def manifest(self) -> dict[str, Any]:
        if not self.exists():
            raise UserError(
                f"{self.path} holds no evaluation run (no run.json)", "give a directory `egoagent eval` wrote"
            )
        return json.loads(self.manifest_path.read_text())

    def episodes(self) -> list[EpisodeSpec]:
        return read_jsonl(self.path / "episodes.jsonl")[1]

    def start(self, manifest: dict[str, Any], episodes: list[EpisodeSpec], resume: bool) -> None:
        """Create the run, or check that ``resume`` continues the very same run."""
        if self.exists():
            if not resume:
                raise UserError(
                    f"{self.path} already holds a run",
                    "pass --resume to continue it, or --out NEW_DIR for a fresh run",
                )
            old = self.manifest()
            if old.get("config_hash") != manifest["config_hash"]:
                raise UserError(
                    f"cannot resume {self.path}: it was run with a different configuration",
                    "resume with the same --config/--set, or use --out NEW_DIR",
                )
            if [e.episode_id for e in self.episodes()] != [e.episode_id for e in episodes]:
                raise UserError(
                    f"cannot resume {self.path}: it was run on a different episode list",
                    "resume with the same --suite/--tasks/--limit, or use --out NEW_DIR",
                )
            self.sweep_temporaries()
            return
        self.path.mkdir(parents=True, exist_ok=True)
        write_jsonl(self.path / "episodes.jsonl", episodes)
        write_json_atomic(self.manifest_path, manifest)

    def sweep_temporaries(self) -> list[Path]:
        """Remove what a killed writer left: temporaries of ``write_json_atomic`` whose process is gone (a SIGKILL
        between the write and the rename; the kill test left two in 20 kills). The file each was for is as it was,
        and its episode, having no record, runs again. A live process's temporary is left alone."""
        gone = []
        for folder in (self.path, self.path / "records", self.path / "traces"):
            for p in folder.glob(".*.tmp") if folder.is_dir() else []:
                pid = p.name.rsplit(".", 2)[-2]
                if pid.isdigit() and not pid_alive(int(pid)):
                    p.unlink(missing_ok=True)
                    gone.append(p)
        return gone

    def discard(self) -> None:
        """Undo :meth:`start` of a run that recorded nothing (its own two files, then the folders if empty)."""
        for name in ("run.json", "episodes.jsonl"):
            (self.path / name).unlink(missing_ok=True)
        for folder in (self.path / "running", self.path):
            with contextlib.suppress(OSError):
                folder.rmdir()

    def done_ids(self) -> set[str]:
        """Ids of the episodes whose record is on disk."""
        return {r["episode_id"] for r in self.records()}

    def records(self) -> list[dict[str, Any]]:
        """Every finished episode's record (one per episode id), in episode-list order where known."""
        folder = self.path / "records"
        found: dict[str, dict[str, Any]] = {}
        if folder.exists():
            for p in sorted(folder.glob("*.json")):
                try:
                    doc = json.loads(p.read_text())
                except (OSError, json.JSONDecodeError):
                    continue  # cannot happen with atomic writes; treat as not done
                found[doc["episode_id"]] = doc
        order = (
            {e.episode_id: i for i, e in enumerate(self.episodes())}
            if (self.path / "episodes.jsonl").exists()
            else {}
        )
        return sorted(found.values(), key=lambda r: (order.get(r["episode_id"], len(order)), r["episode_id"]))

    def mark_running(self, episode_id: str, running: bool) -> None:
        """A marker while a worker runs the episode, so a dead worker's episode can be told from queued ones."""
        marker = self.path / "running" / safe_name(episode_id)
        if running:
            marker.parent.mkdir(parents=True, exist_ok=True)
            marker.write_text(episode_id)
        else:
            marker.unlink(missing_ok=True)

    def running_ids(self) -> set[str]:
        folder = self.path / "running"
        return {p.read_text() for p in folder.iterdir()} if folder.exists() else set()

    def clear_running(self) -> None:
        for episode_id in self.running_ids():
            self.mark_running(episode_id, False)

    def save_episode(self, record: dict[str, Any], trace: dict[str, Any]) -> None:
        """Trace first, then the record that marks the episode done."""
        write_json_atomic(self.trace_path(record["episode_id"]), trace)
        write_json_atomic(self.record_path(record["episode_id"]), record)
