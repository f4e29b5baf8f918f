"""A part of `make ablations`: one preset on every 5th episode of the `ablation` subset (28 episodes, 4 per task
type), through the same runner and reports as `egoagent eval --suite ablation --config PRESET`.

    python scripts/ablation_every_fifth.py PRESET [WORKERS] [OUT_ROOT]

PRESET names a file of configs/ablations/ (e.g. learned_base); the run goes to OUT_ROOT/PRESET (default
results/ablations-learned-3) and resumes there."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from egoagent.config import load_config
from egoagent.evaluation.report import markdown_report, write_reports
from egoagent.evaluation.runner import run_batch
from egoagent.evaluation.suites import load_suite


def main(argv: list[str]) -> None:
    preset = argv[0] if argv else ""
    if not preset or not Path(f"configs/ablations/{preset}.yaml").is_file():
        print(
            f"error: no preset configs/ablations/{preset or 'PRESET'}.yaml; name one of configs/ablations/ "
            "(e.g. learned_base): python scripts/ablation_every_fifth.py PRESET [WORKERS] [OUT_ROOT]",
            file=sys.stderr,
        )
        sys.exit(2)
    workers = argv[1] if len(argv) > 1 else "1"
    root = Path(argv[2]) if len(argv) > 2 else Path("results/ablations-learned-3")
    episodes = [e for i, e in enumerate(load_suite("ablation")) if i % 5 == 0]
    cfg = load_config(f"configs/ablations/{preset}.yaml", [f"eval.workers={workers}"])
    t0 = time.perf_counter()
    res = run_batch(
        episodes, cfg, root / preset, name=preset, source="suite ablation, every 5th episode", resume=True
    )
    print(markdown_report(write_reports(res.run), preset))
    print(
        f"{res.ran} episode(s) run in {time.perf_counter() - t0:.0f} s, {res.skipped} already done",
        flush=True,
    )


if __name__ == "__main__":
    main(sys.argv[1:])
