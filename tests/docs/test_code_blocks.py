"""The README's and the docs' code blocks run, so they cannot go stale.

- Every ```python block of README.md and docs/*.md runs in a fresh interpreter (the repository first on the path,
  a scratch directory as the working directory) and must exit 0; a block that runs an episode is marked `slow`.
- Every line of a ```bash / ```shell block that starts with `egoagent ` names a command that exists, with options
  that command declares (checked on the CLI's own command tree, and its `--help` must exit 0); the cheap ones run.
- A ```bash block of one `egoagent` line followed at once by a ```text block is a command and its output: the
  command runs and must print that output (numbers with a decimal point, timings, and runs of spaces aside; a line
  `...` in the output stands for lines left out).
- The README stays a guide of at most 250 lines, and its links into the docs name files and headings that exist.

A block that must not run is marked by `<!-- no-run -->` on the line before its fence.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from markdown.extensions.toc import slugify

from egoagent.cli import _command, main

REPO = Path(__file__).resolve().parents[2]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
NO_RUN = "<!-- no-run -->"
FENCE = re.compile(r"^```([A-Za-z]*)\s*$")
# Blocks that run an episode (or a whole CLI command in-process) take seconds to minutes: the slow tier.
SLOW_MARKERS = ("run_episode", "main([", "egoagent.make(")
# `egoagent` sub-commands cheap enough to run for real wherever a docs block names them.
CHEAP = {("scenes", "list"), ("suites", "list"), ("tasks", "sample"), ("config",)}
TIMEOUT_S = 600


@dataclass(frozen=True)
class Block:
    page: Path
    line: int  # 1-based line of the opening fence
    lang: str
    text: str
    no_run: bool
    next_lang: str | None = None  # the block right after this one, when only blank lines lie between
    next_text: str | None = None

    @property
    def where(self) -> str:
        return f"{self.page.relative_to(REPO)}:{self.line}"


def blocks(page: Path) -> list[Block]:
    lines = page.read_text().splitlines()
    raw: list[tuple[int, int, str, str, bool]] = []  # (open line, close line, lang, text, no_run)
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        start = i
        j = i + 1
        while j < len(lines) and lines[j].strip() != "```":
            j += 1
        before = next((lines[k].strip() for k in range(start - 1, -1, -1) if lines[k].strip()), "")
        raw.append((start, j, m.group(1).lower(), "\n".join(lines[start + 1 : j]) + "\n", before == NO_RUN))
        i = j + 1
    out = []
    for n, (start, end, lang, text, no_run) in enumerate(raw):
        nxt = raw[n + 1] if n + 1 < len(raw) else None
        adjacent = nxt is not None and all(not ln.strip() for ln in lines[end + 1 : nxt[0]])
        out.append(
            Block(
                page,
                start + 1,
                lang,
                text,
                no_run,
                nxt[2] if adjacent and nxt else None,
                nxt[3] if adjacent and nxt else None,
            )
        )
    return out


ALL = [b for p in PAGES for b in blocks(p)]
# A block shown on two pages (the quick start) runs once.
_FIRST: dict[str, Block] = {}
for _b in ALL:
    if _b.lang == "python" and not _b.no_run:
        _FIRST.setdefault(_b.text, _b)
PYTHON = list(_FIRST.values())
SHELL = [b for b in ALL if b.lang in ("bash", "shell", "sh") and not b.no_run]


def egoagent_lines(block: Block) -> list[str]:
    return [ln.strip() for ln in block.text.splitlines() if ln.strip().startswith("egoagent ")]


COMMAND_LINES = [(b, ln) for b in SHELL for ln in egoagent_lines(b)]
OUTPUT_PAIRS = [b for b in SHELL if b.next_lang == "text" and len(egoagent_lines(b)) == 1]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    env.setdefault("HF_HUB_OFFLINE", "1")
    env.setdefault("TRANSFORMERS_OFFLINE", "1")
    # printed as into a pipe, whole lines: a COLUMNS left by the caller (or another test) would wrap them
    env.pop("COLUMNS", None)
    env.pop("LINES", None)
    return env


def _param(b: Block, *rest: object) -> object:
    slow = any(s in b.text for s in SLOW_MARKERS)
    return pytest.param(b, *rest, id=b.where, marks=[pytest.mark.slow] if slow else [])


def test_the_pages_have_code_to_check() -> None:
    assert PYTHON and COMMAND_LINES and OUTPUT_PAIRS, "the block parser found no blocks: the fences changed?"


@pytest.mark.parametrize("block", [_param(b) for b in PYTHON])
def test_python_block_runs(block: Block, tmp_path: Path) -> None:
    script = tmp_path / "block.py"
    script.write_text(block.text)
    r = subprocess.run(
        [sys.executable, str(script)],
        cwd=tmp_path,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    assert r.returncode == 0, (
        f"{block.where}: the block exited {r.returncode}\n{r.stdout[-2000:]}{r.stderr[-4000:]}"
    )


def _is_group(cmd: Any) -> bool:
    return isinstance(getattr(cmd, "commands", None), dict)  # typer vendors its own click: no isinstance


def _resolve(argv: list[str]) -> tuple[list[str], Any]:
    """The sub-command path an `egoagent` line names (`trace show`, `run`), and its click command."""
    cmd: Any = _command()
    path: list[str] = []
    for tok in argv:
        if not _is_group(cmd) or tok.startswith("-"):
            break
        sub = cmd.commands.get(tok)
        assert sub is not None, (
            f"`egoagent {' '.join(path + [tok])}` is no command (there are: {sorted(cmd.commands)})"
        )
        path.append(tok)
        cmd = sub
    assert not _is_group(cmd), f"`egoagent {' '.join(path)}` needs a sub-command"
    return path, cmd


@pytest.mark.parametrize(
    ("block", "line"), [pytest.param(b, ln, id=f"{b.where}:{ln[:60]}") for b, ln in COMMAND_LINES]
)
def test_egoagent_line_names_a_real_command_and_options(
    block: Block, line: str, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = shlex.split(line, comments=True)[1:]
    path, cmd = _resolve(argv)
    known = {"--help"} | {o for p in cmd.params for o in (*p.opts, *p.secondary_opts)}
    for tok in argv[len(path) :]:
        if tok.startswith("--"):
            opt = tok.split("=", 1)[0]
            assert opt in known, (
                f"{block.where}: `egoagent {' '.join(path)}` has no option {opt} ({sorted(known)})"
            )
    assert main([*path, "--help"]) == 0, f"{block.where}: `egoagent {' '.join(path)} --help` failed"
    capsys.readouterr()


CHEAP_LINES = [
    (b, ln)
    for b, ln in COMMAND_LINES
    if any(tuple(shlex.split(ln)[1 : 1 + len(c)]) == c for c in CHEAP) and b not in OUTPUT_PAIRS
]


@pytest.mark.parametrize(
    ("block", "line"), [pytest.param(b, ln, id=f"{b.where}:{ln[:60]}") for b, ln in CHEAP_LINES]
)
def test_cheap_egoagent_line_runs(
    block: Block,
    line: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(shlex.split(line)[1:]) == 0, f"{block.where}: `{line}` failed: {capsys.readouterr().err}"


def _normal(text: str) -> list[str]:
    """Lines without what changes from run to run: numbers with a decimal point (timings), runs of spaces."""
    return [" ".join(re.sub(r"\d+\.\d+", "N", ln).split()) for ln in text.strip().splitlines()]


def _matches(expected: list[str], got: list[str]) -> bool:
    """``got`` equals ``expected``, where a line "..." in ``expected`` stands for any lines (none included)."""
    segments: list[list[str]] = [[]]
    for ln in expected:
        if ln == "...":
            segments.append([])
        else:
            segments[-1].append(ln)
    if len(segments) == 1:
        return expected == got
    first, *middle, last = segments
    if got[: len(first)] != first or (last and got[len(got) - len(last) :] != last):
        return False
    pos, end = len(first), len(got) - len(last)
    for seg in middle:
        while pos + len(seg) <= end and got[pos : pos + len(seg)] != seg:
            pos += 1
        if pos + len(seg) > end:
            return False
        pos += len(seg)
    return pos <= end


@pytest.mark.slow
@pytest.mark.parametrize("block", [pytest.param(b, id=b.where) for b in OUTPUT_PAIRS])
def test_command_prints_the_output_shown(block: Block, tmp_path: Path) -> None:
    (line,) = egoagent_lines(block)
    argv = shlex.split(line)[1:]
    r = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from egoagent.cli import main; sys.exit(main(sys.argv[1:]))",
            *argv,
        ],
        cwd=tmp_path,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
    )
    assert block.next_text is not None
    expected, got = _normal(block.next_text), _normal(r.stdout)
    assert _matches(expected, got), (
        f"{block.where}: `{line}` (exit {r.returncode}) no longer prints what the page shows:\n"
        + "\n".join(got)
        + f"\n{r.stderr[-2000:]}"
    )


def test_readme_is_a_guide() -> None:
    lines = (REPO / "README.md").read_text().splitlines()
    assert len(lines) <= 250, f"README.md has {len(lines)} lines; the rest belongs in docs/"


def _anchors(page: Path) -> set[str]:
    """The heading ids MkDocs gives a page (markdown's toc slugify), code blocks aside."""
    out, fenced = set(), False
    for ln in page.read_text().splitlines():
        if ln.startswith("```"):
            fenced = not fenced
        elif not fenced and (m := re.match(r"#{1,6}\s+(.*)", ln)):
            text = re.sub(r"`([^`]*)`", r"\1", m.group(1)).strip()
            out.add(slugify(text, "-"))
    return out


def test_readme_links_resolve() -> None:
    text = (REPO / "README.md").read_text()
    links = re.findall(r"\]\(([^)\s]+)\)", text)
    assert links
    for link in links:
        if re.match(r"[a-z]+://", link):
            continue
        target, _, anchor = link.partition("#")
        path = REPO / target
        assert path.exists(), f"README.md links to {target}, which does not exist"
        if anchor:
            assert anchor in _anchors(path), f"README.md links to {link}: {target} has no heading #{anchor}"
