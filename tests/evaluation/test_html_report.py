"""`egoagent report RUN_DIR --html`: the page's figures are metrics.json's, every episode is listed with its trace,
and the failed ones are shown in detail, bounded by --details (strips for camera runs, plans and steps otherwise)."""

from __future__ import annotations

import base64
import json
import re
import urllib.parse
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
from eval_fakes import episodes, fake_episode, fake_task
from html_page import Element, parse

from egoagent.cli import main
from egoagent.config import Config
from egoagent.evaluation import html_report
from egoagent.evaluation.html_report import pick_failed, write_html
from egoagent.evaluation.report import write_reports
from egoagent.evaluation.runner import manifest_for
from egoagent.evaluation.store import RunDir
from egoagent.evaluation.worker import WorkerState, execute


def traced_episode(task: Any, config: object, *, goal_text: str | None = None) -> dict[str, Any]:
    """``fake_episode`` with plans and steps shaped as the agent writes them; seeds 3 and 9 fail on a bad mask."""
    trace = fake_episode(task, config, goal_text=goal_text)
    trace["iterations"] = [
        {"index": i, "mode": "solve", "plan": [f"move p_{i} p_{i + 1}", "pickupobject apple_1"],
         "call": {"status": "solved", "reason": ""}, "steps_before": 2 * i}
        for i in range(20)
    ]  # fmt: skip
    trace["steps"] = [
        {"index": i + 1, "plan_step": "move p_0 p_1", "action": "MoveAhead", "target": None, "success": True,
         "error": None}
        for i in range(60)
    ] + [{"plan_step": "pickupobject apple_1", "action": None, "success": False, "error": "Apple_1 not in view"}]  # fmt: skip
    if not trace["result"]["success"] and task.seed in (3, 9):
        trace["result"]["failure_mode"] = "bad_mask"
    trace["result"]["reason"] = "goal achieved" if trace["result"]["success"] else "the planner gave up"
    trace["result"]["faults"] = {"move_blocked": task.seed % 3, "detection_missed": 2 if task.seed > 4 else 0}
    return trace


def make_run(path: Path, n: int = 10, perception: str = "oracle") -> RunDir:
    """A run directory as `egoagent eval` leaves it (records, traces, metrics.json), its episodes run in this
    process by the evaluation's own ``execute`` (no worker processes: cheap)."""
    cfg = Config()
    cfg.eval.gt_goal = True
    cfg.agent.perception = perception  # type: ignore[assignment]
    eps = episodes(n)
    run = RunDir(path)
    run.start(manifest_for("fake", "fake episodes", cfg, eps), eps, resume=False)
    state = WorkerState(cfg, run, traced_episode, fake_task)
    for spec in eps:
        run.save_episode(*execute(spec, state))
    write_reports(run)
    return run


def cells(row: Element) -> dict[str, str]:
    return {td.attrs["data-col"]: td.text for td in row.find("td") if "data-col" in td.attrs}


def test_the_page_shows_metrics_json_and_every_episode(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    run = make_run(tmp_path / "run")
    page_path = tmp_path / "run" / "report.html"
    assert main(["report", str(run.path), "--html", str(page_path)]) == 0
    assert "wrote" in capsys.readouterr().out
    metrics = json.loads((run.path / "metrics.json").read_text())
    text = page_path.read_text()
    page = parse(text)

    for key in ("SR", "GC", "PLWSR", "PLWGC"):
        assert page.one("div", data_metric=key).find("div")[1].text == f"{metrics[key]:.2f}"
    assert page.one("div", data_metric="episodes").find("div")[1].text == str(metrics["episodes"])
    assert page.one("div", data_metric="failed").find("div")[1].text == str(metrics["failures"]["failed"])
    assert page.one("div", data_metric="errors").find("div")[1].text == str(metrics["errors"]) != "0"

    per_type = page.one("table", id="per-type").find("tr")
    shown = {r.attrs["data-type"]: cells(r) for r in per_type if "data-type" in r.attrs}
    assert set(shown) == set(metrics["per_type"])
    for t, m in metrics["per_type"].items():
        assert shown[t] == {
            **{c: f"{m[c]:.2f}" for c in ("SR", "GC", "PLWSR", "PLWGC")},
            "episodes": str(m["episodes"]),
            "failed": str(sum(m["failures"].values())),
        }
        for col in ("SR", "GC"):
            bar = page.one("rect", data_type=t, data_col=col)
            assert float(bar.attrs["data-value"]) == pytest.approx(m[col], abs=0.005)

    modes = {r.attrs["data-mode"]: cells(r) for r in page.find("tr") if "data-mode" in r.attrs}
    counts = metrics["failures"]["counts"]
    assert set(modes) == {k for k, v in counts.items() if v}  # the modes no episode failed by are left out
    for k, c in modes.items():
        assert c == {"count": str(counts[k]), "percent": f"{metrics['failures']['percent'][k]:.2f}"}

    faults = {r.attrs["data-fault"]: cells(r) for r in page.one("table", id="faults").find("tr") if r.attrs}
    assert faults == {m: {k: str(n) for k, n in v.items()} for m, v in metrics["faults"]["modes"].items()}
    assert faults["move_blocked"]["injected"] != "0"

    body = page.one("table", id="episodes").find("tbody")[0].find("tr")
    records = run.records()
    assert [r.find("td")[0].text for r in body] == [r["episode_id"] for r in records]
    assert sum(r.attrs["data-failed"] == "1" for r in body) == metrics["failures"]["failed"]
    for row in body:  # each episode's trace, by a link relative to the page
        href = row.find("a")[-1].attrs["href"]
        assert (
            not href.startswith(("/", "file:")) and (page_path.parent / urllib.parse.unquote(href)).is_file()
        )

    # self-contained: nothing is fetched from anywhere
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", text)
    assert "<script src" not in text and "@import" not in text and "url(" not in text


def test_failed_episodes_in_detail_are_bounded_and_taken_from_each_mode(tmp_path: Path) -> None:
    run = make_run(tmp_path / "run", n=12)  # seeds 1..12: odd ones fail, 7 raises; 3 and 9 by a bad mask
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    failed = [r for r in run.records() if not r["success"]]
    picked = pick_failed(run.records(), 3)
    assert [r["failure_mode"] for r in picked] == ["object_not_found", "bad_mask", "error"]
    every = [r["task_id"] for r in pick_failed(run.records(), 100)]  # a round over the modes, then the next
    assert every == ["fake-0", "fake-2", "fake-6", "fake-4", "fake-8", "fake-10"]

    summary = write_html(run, metrics, tmp_path / "page.html", details=3)
    assert (summary.detailed, summary.strips, summary.failed) == (3, 0, len(failed))
    page = parse((tmp_path / "page.html").read_text())
    cards = page.find("article")
    assert [c.attrs["id"] for c in cards] == [f"ep-{r['episode_id'].replace('/', '-')}" for r in picked]
    links = {
        a.attrs["href"] for a in page.one("table", id="episodes").find("a") if a.attrs["href"].startswith("#")
    }
    assert links == {f"#{c.attrs['id']}" for c in cards}  # the table links to each card
    steps = cards[0].one("pre").text
    assert "Apple_1 not in view" in steps and steps.count("ok ") == html_report.LAST_STEPS - 1
    assert "8 iterations left out" in cards[0].text and "the planner gave up" in cards[0].text
    assert "raise --details" in page.text

    assert (
        "RuntimeError: boom in episode fake-6" in cards[2].one("details").text
    )  # the raised episode's traceback

    write_html(run, metrics, tmp_path / "none.html", details=0)
    assert parse((tmp_path / "none.html").read_text()).find("article") == []


def test_camera_runs_show_each_failed_episodes_strip(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run = make_run(tmp_path / "run", n=8, perception="gt-frames")
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    calls: list[tuple[str, int]] = []
    ok, png = cv2.imencode(".png", np.full((20, 30, 3), 200, np.uint8))
    assert ok

    def fake_strip(trace: dict[str, Any], frames: int) -> bytes:
        calls.append((trace["task"]["task_id"], frames))
        if trace["task"]["task_id"] == "fake-2":
            raise RuntimeError("cannot replay this one")
        return png.tobytes()

    monkeypatch.setattr(html_report, "strip_png", fake_strip)
    summary = write_html(run, metrics, tmp_path / "page.html", details=3, strip_frames=4)
    assert calls == [("fake-0", 4), ("fake-2", 4), ("fake-6", 4)]  # failed ones only, at most --details
    assert (summary.detailed, summary.strips, summary.strip_errors) == (3, 2, 1)
    page = parse((tmp_path / "page.html").read_text())
    imgs = page.find("img")
    assert len(imgs) == 2
    assert base64.b64decode(imgs[0].attrs["src"].removeprefix("data:image/png;base64,")) == png.tobytes()
    broken = page.one("article", id="ep-fake-2")
    assert "cannot replay this one" in broken.text and broken.find("pre")  # the plans and steps instead


def test_html_needs_one_run_and_a_directory_that_exists(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    make_run(tmp_path / "runs" / "a", n=2)
    make_run(tmp_path / "runs" / "b", n=2)
    assert main(["report", str(tmp_path / "runs"), "--html", str(tmp_path / "x.html")]) == 2
    assert (
        main(["report", str(tmp_path / "runs" / "a"), str(tmp_path / "runs" / "b"), "--html", "x.html"]) == 2
    )
    assert main(["report", str(tmp_path / "runs" / "a"), "--html", str(tmp_path / "no" / "x.html")]) == 2
    assert (
        main(["report", str(tmp_path / "runs" / "a"), "--html", str(tmp_path / "x.html"), "--strip", "0"])
        == 2
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert "one run" in err[0] and "does not exist" in err[2]
    assert not any("Traceback" in e for e in err) and not (tmp_path / "x.html").exists()


@pytest.mark.parametrize("ci", ["true", ""])
def test_without_chromium_the_browser_test_skips_but_fails_under_ci(
    ci: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    import browser

    monkeypatch.setattr(browser.shutil, "which", lambda name: None)
    monkeypatch.setenv("CI", ci)
    with pytest.raises(pytest.fail.Exception if ci else pytest.skip.Exception, match="chromium"):
        browser.require_browser()
