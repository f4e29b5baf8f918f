"""`egoagent report` with its output in a pipe: the tables are laid out wider than 80 columns, nothing is cut."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from egoagent.config import Config
from egoagent.evaluation.runner import run_batch
from tests.evaluation.eval_fakes import episodes, fake_episode, fake_task

REPO = Path(__file__).resolve().parents[2]
NAME = "a_run_whose_name_alone_takes_more_than_half_of_an_eighty_column_terminal"


def test_egoagent_report_piped_keeps_rows_whole(tmp_path: Path) -> None:
    cfg = Config()
    cfg.eval.gt_goal = True
    run_batch(episodes(4), cfg, tmp_path / NAME, name=NAME, episode_fn=fake_episode, make_task=fake_task)
    env = {k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES")}
    egoagent = str(Path(sys.executable).with_name("egoagent"))
    p = subprocess.run(
        [egoagent, "report", str(tmp_path / NAME)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        stdin=subprocess.DEVNULL,
    )
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    row = [x for x in lines if NAME in x and "50.00" in x]  # the overall row: name, SR 50, ..., 4 episodes
    assert len(row) == 1 and row[0].split()[-1] == "4", p.stdout
    assert max(len(x.rstrip()) for x in lines) > 80 and "…" not in p.stdout
    heading = [x for x in lines if x.startswith("4 of 4 episodes")]
    assert len(heading) == 1 and heading[0].rstrip().endswith("Figures in percent."), p.stdout
