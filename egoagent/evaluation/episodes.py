"""One evaluation episode as a suite, a task list or a set of levels and seeds names it, and the JSON-lines files
that hold them."""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from pydantic import BaseModel, ConfigDict, ValidationError

from egoagent.catalogue import alfred_goal
from egoagent.errors import UserError
from egoagent.task_params import TaskParams


class EpisodeSpec(BaseModel):
    """One episode of an environment (``env``, an id of ``egoagent.envs``) and its seed.

    ALFRED: floor plan, placement seed, start pose (None: the simulator picks it from the seed), task type and
    parameters, and the description the agent is given. Another environment names its task by ``task_type``
    alone (BabyAI: the level), which also groups the per-type metrics."""

    model_config = ConfigDict(extra="forbid")

    episode_id: str
    task_id: str
    env: str = "alfred"
    task_type: str
    floor_plan: str = ""
    seed: int
    params: TaskParams = TaskParams()
    description: str = ""
    start_pose: tuple[float, float, int, int] | None = None

    def task_params(self) -> TaskParams:
        return self.params

    def goal_pddl(self) -> str:
        """The ground-truth goal of the episode as PDDL."""
        return alfred_goal(self.task_type, self.task_params()).to_pddl()


def level_episodes(env: str, levels: list[str], seeds: list[int]) -> list[EpisodeSpec]:
    """Every level of ``env`` with every seed (``babyai/BossLevel/3``), levels in the order given."""
    return [
        EpisodeSpec(episode_id=f"{env}/{lv}/{s}", task_id=f"{lv}/{s}", env=env, task_type=lv, seed=s)
        for lv in levels
        for s in seeds
    ]


def parse_seeds(text: str) -> list[int]:
    """``0-99``, ``3``, ``0-4,10,20-21`` -> the seeds, in order, each once; ``UserError`` for anything else."""
    out: list[int] = []
    for part in (p.strip() for p in text.split(",")):
        lo, sep, hi = part.partition("-")
        try:
            a, b = int(lo), int(hi) if sep else int(lo)
        except ValueError:
            raise UserError(
                f"bad seed range {part!r} in --seeds {text!r}", "write e.g. 0-99 or 0,5,7-9"
            ) from None
        if a < 0 or b < a:
            raise UserError(
                f"bad seed range {part!r} in --seeds {text!r}", "write LOW-HIGH with 0 <= LOW <= HIGH"
            )
        out += [s for s in range(a, b + 1) if s not in out]
    return out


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
