"""Comparing a run without goal revision to one with it: changed, fixed and broken episodes."""

from __future__ import annotations

import json
from pathlib import Path

from egoagent.bench.language_revision import compare, main


def _run(root: Path, name: str, outcomes: dict[str, bool], revised: set[str]) -> Path:
    run = root / name
    (run / "records").mkdir(parents=True)
    (run / "traces").mkdir()
    for ep, ok in outcomes.items():
        key = ep.replace("/", "__")
        (run / "records" / f"{key}.json").write_text(json.dumps({"episode_id": ep, "success": ok}))
        res = {"success": ok} | ({"goal_revisions": [{"event": "goal_revised"}]} if ep in revised else {})
        (run / "traces" / f"{key}.json").write_text(json.dumps({"result": res}))
    return run


def test_changed_fixed_and_broken_are_counted_from_the_revised_episodes(tmp_path: Path) -> None:
    off = _run(tmp_path, "off", {"s/0": False, "s/1": True, "s/2": False, "s/3": True}, set())
    on = _run(tmp_path, "on", {"s/0": True, "s/1": False, "s/2": False, "s/3": False}, {"s/0", "s/1", "s/2"})
    c = compare(off, on)
    assert (c["changed"], c["fixed"], c["broke"], c["unrevised_but_different"]) == (3, 1, 1, 1)
    assert c["fixed_episodes"] == ["s/0"] and c["broken_episodes"] == ["s/1"]
    assert (c["sr_without"], c["sr_with"]) == (50.0, 25.0)


def test_a_directory_without_records_is_a_clear_error(tmp_path: Path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert main([str(tmp_path), str(tmp_path)]) == 2
    assert "holds no episode records" in capsys.readouterr().err
