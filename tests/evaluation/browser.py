"""Headless Chromium driven by selenium, for the run report's browser test and the screenshot in the docs.

Chromium and its driver are Debian's (``apt-get install -y chromium chromium-driver``; ``.ci/run`` installs them).
Without them the browser test skips, except under CI (``CI=true``), where it fails.

    python -m tests.evaluation.browser RUN_DIR OUT.png   # the report of RUN_DIR, as the browser shows it
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--hide-scrollbars",
)
INSTALL = "apt-get update && apt-get install -y chromium chromium-driver"


def find_chromium() -> tuple[str, str] | None:
    """(browser, driver) executables, or None."""
    browser = next((p for n in ("chromium", "chromium-browser") if (p := shutil.which(n))), None)
    driver = shutil.which("chromedriver")
    return (browser, driver) if browser and driver else None


def under_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def missing_reason() -> str | None:
    """Why the browser cannot run here (None: it can)."""
    if find_chromium() is None:
        return f"chromium or chromedriver is not installed ({INSTALL})"
    try:
        import selenium  # noqa: F401
    except ImportError:
        return "selenium is not installed (pip install -e '.[dev]')"
    return None


def require_browser() -> None:
    """Skip the calling test when the browser cannot run here; under CI, fail it instead."""
    import pytest

    why = missing_reason()
    if why is not None:
        if under_ci():
            pytest.fail(f"the browser test must run under CI (CI=true), but {why}")
        pytest.skip(why)


@contextmanager
def chromium(width: int = 1280, height: int = 900) -> Iterator[Any]:
    """A headless Chromium with a fresh profile that keeps the page's console log (``get_log('browser')``)."""
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    found = find_chromium()
    assert found is not None, missing_reason()
    browser, driver_path = found
    with tempfile.TemporaryDirectory(prefix="egoagent-chromium-") as profile:
        opts = webdriver.ChromeOptions()
        opts.binary_location = browser
        for flag in (*FLAGS, f"--user-data-dir={profile}", f"--window-size={width},{height}"):
            opts.add_argument(flag)
        opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        driver = webdriver.Chrome(options=opts, service=Service(executable_path=driver_path))
        try:
            yield driver
        finally:
            driver.quit()


def screenshot(page: Path, out: Path, width: int = 1280, height: int = 2400) -> None:
    """Save ``page`` as the browser draws it at ``width`` x ``height`` CSS pixels."""
    with chromium(width, height) as driver:
        driver.get(page.resolve().as_uri())
        if not driver.save_screenshot(str(out)):
            raise SystemExit(f"could not write {out}")


def main(argv: list[str]) -> int:
    if len(argv) not in (2, 3):
        print("usage: python -m tests.evaluation.browser RUN_DIR OUT.png [HEIGHT]", file=sys.stderr)
        return 2
    if (why := missing_reason()) is not None:
        print(why, file=sys.stderr)
        return 2
    from egoagent.evaluation.html_report import write_html
    from egoagent.evaluation.report import write_reports
    from egoagent.evaluation.store import RunDir

    run = RunDir(Path(argv[0]))
    page = run.path / "report.html"
    write_html(run, write_reports(run), page, details=2, strip_frames=4)
    screenshot(page, Path(argv[1]), height=int(argv[2]) if len(argv) == 3 else 2400)
    print(f"wrote {argv[1]} from {page}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
