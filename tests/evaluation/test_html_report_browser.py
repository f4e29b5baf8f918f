"""The run report in a real headless Chromium: it loads with no console error, shows metrics.json's figures and the
failed episodes' strips, and its episode table sorts and filters.

The run is real: four smoke episodes through the camera (gt-frames) under a 40-step limit, so that some fail and
their strips are drawn by the replay behind `egoagent trace video`. Skips without Chromium, except under CI.
"""

from __future__ import annotations

import base64
import json
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import pytest
from browser import chromium, require_browser

from egoagent.cli import main
from egoagent.evaluation.metrics import FAILURE_MODES

pytestmark = pytest.mark.slow  # four episodes through the camera, their strips, and a browser


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    require_browser()
    run = tmp_path_factory.mktemp("report") / "run"
    args = ["eval", "--suite", "smoke", "--limit", "4", "--gt-goal", "--workers", "1"]
    assert main([*args, "--perception", "gt-frames", "--set", "sim.max_steps=40", "--out", str(run)]) == 0
    page = run / "report.html"
    assert main(["report", str(run), "--html", str(page), "--details", "2", "--strip", "4"]) == 0
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["failures"]["failed"] >= 2  # the 40-step limit: strips to draw and rows to filter
    return page, metrics


@pytest.fixture(scope="module")
def browser() -> Any:
    with chromium() as driver:
        yield driver


def _rows(driver: Any) -> list[Any]:
    from selenium.webdriver.common.by import By

    return [r for r in driver.find_elements(By.CSS_SELECTOR, "#episodes tbody tr") if r.is_displayed()]


def test_the_page_loads_with_no_console_error_and_shows_metrics_json(
    report: tuple[Path, dict[str, Any]], browser: Any
) -> None:
    from selenium.webdriver.common.by import By

    page, metrics = report
    browser.get(page.resolve().as_uri())
    assert browser.title.startswith("smoke")
    log = browser.get_log("browser")
    assert [e for e in log if e["level"] in ("SEVERE", "WARNING")] == [], log

    def card(key: str) -> str:
        return str(browser.find_element(By.CSS_SELECTOR, f'[data-metric="{key}"] .value').text)

    for key in ("SR", "GC", "PLWSR", "PLWGC"):
        assert card(key) == f"{metrics[key]:.2f}"
    assert card("episodes") == str(metrics["episodes"]) and card("failed") == str(
        metrics["failures"]["failed"]
    )

    for t, m in metrics["per_type"].items():
        row = browser.find_element(By.CSS_SELECTOR, f'#per-type tr[data-type="{t}"]')
        shown = {td.get_attribute("data-col"): td.text for td in row.find_elements(By.TAG_NAME, "td")}
        assert shown["SR"] == f"{m['SR']:.2f}" and shown["GC"] == f"{m['GC']:.2f}"
        assert shown["episodes"] == str(m["episodes"])
        assert shown["failed"] == str(sum(m["failures"].values()))
        for col in ("SR", "GC"):
            bar = browser.find_element(
                By.CSS_SELECTOR, f'#per-type-chart rect[data-type="{t}"][data-col="{col}"]'
            )
            assert float(bar.get_attribute("data-value")) == pytest.approx(m[col], abs=0.005)

    shown_modes = {
        r.get_attribute("data-mode"): r.find_element(By.CSS_SELECTOR, '[data-col="count"]').text
        for r in browser.find_elements(By.CSS_SELECTOR, "#failures tbody tr")
    }
    counts = metrics["failures"]["counts"]
    assert shown_modes == {k: str(v) for k, v in counts.items() if v}
    for k in shown_modes:
        assert FAILURE_MODES[k] in browser.find_element(By.ID, "failures").text

    imgs = browser.find_elements(By.CSS_SELECTOR, "img.strip")
    assert len(imgs) == 2  # --details 2
    for img in imgs:
        assert (
            browser.execute_script("return arguments[0].complete && arguments[0].naturalWidth", img) == 1200
        )
    data = imgs[0].get_attribute("src").split(",", 1)[1]
    strip = cv2.imdecode(np.frombuffer(base64.b64decode(data), np.uint8), cv2.IMREAD_COLOR)
    assert strip.shape == (2 * 344, 2 * 600, 3)  # four frames of `trace video --strip 4`, two by two

    for a in browser.find_elements(By.CSS_SELECTOR, "#episodes a"):
        href = a.get_attribute("href")  # resolved by the browser against the page
        if "#" not in href:
            assert href.startswith("file://") and Path(href.removeprefix("file://")).is_file()


def test_sorting_and_filtering_the_episodes(report: tuple[Path, dict[str, Any]], browser: Any) -> None:
    from selenium.webdriver.common.by import By

    page, metrics = report
    browser.get(page.resolve().as_uri())
    records = [json.loads(p.read_text()) for p in sorted((page.parent / "records").glob("*.json"))]
    heads = browser.find_elements(By.CSS_SELECTOR, "#episodes thead th")
    col = {h.text.strip(" \u25b2\u25bc"): i for i, h in enumerate(heads)}

    def column(name: str) -> list[str]:
        return [r.find_elements(By.TAG_NAME, "td")[col[name]].text for r in _rows(browser)]

    heads[col["Expert"]].click()
    experts = [int(x) for x in column("Expert")]
    assert experts == sorted(r["expert_path_length"] for r in records)
    assert heads[col["Expert"]].get_attribute("aria-sort") == "ascending"
    heads[col["Expert"]].click()
    assert [int(x) for x in column("Expert")] == sorted(experts, reverse=True)
    heads[col["Episode"]].click()
    assert column("Episode") == sorted(r["episode_id"] for r in records)

    box = browser.find_element(By.ID, "filter")
    count = browser.find_element(By.ID, "shown")
    box.send_keys("pick_two")
    want = sum(r["task_type"] == "pick_two_obj_and_place" for r in records)
    assert len(_rows(browser)) == want == int(count.text) and 0 < want < len(records)
    box.clear()
    box.send_keys("step limit")  # words of a failure mode's label, in any order
    assert len(_rows(browser)) == metrics["failures"]["counts"]["step_or_failure_limit"]
    box.clear()
    box.send_keys("no such episode")
    assert _rows(browser) == [] and count.text == "0"
    box.clear()
    box.send_keys(" ")  # blank: every row again
    assert len(_rows(browser)) == len(records)
    browser.find_element(By.ID, "failed-only").click()
    assert len(_rows(browser)) == metrics["failures"]["failed"] == int(count.text)
    assert [e for e in browser.get_log("browser") if e["level"] == "SEVERE"] == []
