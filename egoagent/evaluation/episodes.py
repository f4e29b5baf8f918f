"""One evaluation episode as a suite or task list names it, and the JSON-lines files that hold them."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from pydantic import BaseModel, ConfigDict, ValidationError

from egoagent.errors import UserError
from egoagent.goals import TaskParams, alfred_goal
from egoagent.sim.api import TaskSpecParams


class EpisodeSpec(BaseModel):
    """Where and what: floor plan, placement seed, start pose (None: the simulator picks it from the seed), task
    parameters and the description the agent is given."""

    model_config = ConfigDict(extra="forbid")

    episode_id: str
    task_id: str
    task_type: str
    floor_plan: str
    seed: int
    params: TaskSpecParams
    description: str = ""
    start_pose: tuple[float, float, int, int] | None = None

    def task_params(self) -> TaskParams:
        return TaskParams(**self.params.model_dump())

    def goal_pddl(self) -> str:
        """The ground-truth goal of the episode as PDDL."""
        return alfred_goal(self.task_type, self.task_params()).to_pddl()


def safe_name(episode_id: str) -> str:
    """A file name for an episode id (``smoke/3`` -> ``smoke__3``)."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in episode_id.replace("/", "__"))


def write_jsonl(path: Path, episodes: Iterable[EpisodeSpec], header: dict | None = None) -> None:
    """Write episodes one a line (after an optional ``{"header": ...}`` line), atomically."""
    lines = [json.dumps({"header": header}, sort_keys=True)] if header else []
    lines += [e.model_dump_json() for e in episodes]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("\n".join(lines) + "\n")
    tmp.replace(path)


def read_jsonl(path: Path) -> tuple[dict, list[EpisodeSpec]]:
    """The header (or {}) and the episodes of a file written by :func:`write_jsonl`."""
    header: dict = {}
    out: list[EpisodeSpec] = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            doc = json.loads(line)
            if "header" in doc and len(doc) == 1:
                header = doc["header"]
                continue
            out.append(EpisodeSpec.model_validate(doc))
        except (json.JSONDecodeError, ValidationError) as e:
            raise UserError(f"{path}:{n} is not a valid episode: {str(e).splitlines()[0]}") from None
    return header, out
