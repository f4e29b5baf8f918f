"""What every fuzzed surface checks: the CLI's ``main(argv)`` called in-process on a generated input.

The requirement of issue 17: no traceback, no hang, no file left behind; a rejection is exit code 2 with one line
on stderr that names the problem. ``EGOAGENT_FUZZ_EXAMPLES`` sets how many inputs each surface tries (a short
slice by default, for ``make test``; ``make fuzz`` sets 10,000), ``EGOAGENT_FUZZ_SEED`` the seed (the same seed,
the same inputs), and ``EGOAGENT_FUZZ_OUT`` a directory where each surface writes its counts as JSON.
"""

from __future__ import annotations

import contextlib
import json
import os
import resource
import shutil
import time
from collections import Counter
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, Phase, seed, settings

from egoagent.cli import main
from egoagent.processes import alarm

EXAMPLES = int(os.environ.get("EGOAGENT_FUZZ_EXAMPLES", "25"))
SEED = int(os.environ.get("EGOAGENT_FUZZ_SEED", "17"))
HANG_S = float(os.environ.get("EGOAGENT_FUZZ_HANG_S", "30"))  # one input taking longer than this is a hang
OUT = os.environ.get("EGOAGENT_FUZZ_OUT")
OUT_PATH = Path(OUT).resolve() if OUT else None  # resolved here: the surfaces run in their own directories
PROGRESS_EVERY = 250
TIMES = os.environ.get("EGOAGENT_FUZZ_TIMES")  # a file to append each call's seconds, exit code and argv to


def fuzz(examples: int | None = None) -> Callable[[Any], Any]:
    """Hypothesis settings for a surface: seeded, no example database, no deadline (``bounded`` sees hangs)."""
    n = examples if examples is not None else EXAMPLES

    def wrap(test: Any) -> Any:
        test = settings(
            max_examples=n,
            deadline=None,
            database=None,
            phases=(Phase.explicit, Phase.generate, Phase.shrink),
            suppress_health_check=list(HealthCheck),
            print_blob=True,
        )(test)
        return seed(SEED)(test)

    return wrap


class Hang(BaseException):
    """A call that took too long. Not an ``Exception``: the code under test must not catch it as its own error
    (the planner's dispatch turns any ``Exception`` into an error status, which hid a 32 s call)."""


def bounded(seconds: float = HANG_S) -> contextlib.AbstractContextManager[None]:
    """Raise ``Hang`` in the main thread if the block takes longer than ``seconds``."""
    return alarm(seconds, lambda: Hang(f"no answer within {seconds:g} s"))


@dataclass
class Surface:
    """One input surface's run: its calls, their exit codes, and where it may write."""

    name: str
    capsys: pytest.CaptureFixture[str]
    work: Path  # the current directory during the calls; it must stay empty
    inputs: Path  # the generated files of one input; emptied before each
    tmp: Path  # TMPDIR during the calls
    # temporary directories that live as long as their process: this process's scratch directory for the planner's
    # files (reused, removed at exit) and the planner server's directory (removed when it ends)
    # torch's compile cache, which importing transformers' BERT makes (empty, one per user, the same every run)
    allowed_tmp: tuple[str, ...] = ("egoplan-", "egoplanner-", "torchinductor_")
    inputs_tried: int = 0  # generated inputs (one may be given to several commands)
    codes: Counter[int] = field(default_factory=Counter)
    started: float = field(default_factory=time.perf_counter)
    cpu_started: float = field(default_factory=lambda: _cpu())
    rejections: Counter[str] = field(default_factory=Counter)
    fixtures: set[str] = field(default_factory=set)  # files in ``inputs`` kept from one input to the next
    call_seconds: float = 0.0  # in main() itself; the rest of the run is hypothesis making the inputs
    slowest: list[tuple[float, str]] = field(default_factory=list)  # the few slowest calls, with their argv

    def write(self, name: str, data: str | bytes) -> Path:
        p = self.inputs / name
        if isinstance(data, bytes):
            p.write_bytes(data)
        else:
            p.write_text(data, errors="surrogateescape")
        return p

    def fixture(self, name: str, data: bytes | None) -> Path:
        """A file (or, for ``None``, a directory) in ``inputs`` that every input may name: made once, kept."""
        p = self.inputs / name
        if name not in self.fixtures:
            self.fixtures.add(name)
            p.mkdir() if data is None else p.write_bytes(data)
        return p

    def fresh_inputs(self) -> None:
        """A new input: its files' directory emptied, and it counted (every ``PROGRESS_EVERY`` inputs the count so
        far goes to ``OUT/<surface>.progress.json``, so a run stopped early still says how far it got)."""
        self.inputs_tried += 1
        if OUT_PATH and self.inputs_tried % PROGRESS_EVERY == 0:
            doc = {"surface": self.name, "inputs": self.inputs_tried, "calls": sum(self.codes.values())}
            doc["seconds"] = round(time.perf_counter() - self.started, 1)
            OUT_PATH.mkdir(parents=True, exist_ok=True)
            (OUT_PATH / f"{self.name}.progress.json").write_text(json.dumps(doc) + "\n")
        for p in self.inputs.iterdir():
            if p.name in self.fixtures:
                continue
            if p.is_dir() and not p.is_symlink():
                shutil.rmtree(p)
            else:
                p.unlink()

    def call(
        self, argv: list[str], codes: tuple[int, ...] = (0, 1, 2), leaves: tuple[str, ...] = ()
    ) -> Result:
        """``main(argv)`` with the checks; ``leaves``: the files in ``inputs`` the call is meant to write."""
        before = {p.name for p in self.inputs.iterdir()}
        t = time.perf_counter()
        try:
            with bounded():
                code = main(argv)
        except Hang as e:
            raise Hang(f"{e}: {_short(argv)}; its input is kept in {self.keep_input(argv)}") from None
        took = time.perf_counter() - t
        self.call_seconds += took
        if len(self.slowest) < 5 or took > self.slowest[-1][0]:
            self.slowest = sorted([*self.slowest, (took, _short(argv))], reverse=True)[:5]
        out, err = self.capsys.readouterr()
        if TIMES:
            with open(TIMES, "a") as f:
                f.write(json.dumps([round(took, 4), code, _short(argv), err[:100]]) + "\n")
        self.codes[code] += 1
        assert "Traceback (most recent call last)" not in out + err, (argv, out[-3000:], err[-3000:])
        assert code in codes, (argv, code, out[-2000:], err[-2000:])
        if code == 2:
            lines = [x for x in err.split("\n") if x.strip()]
            assert len(lines) == 1 and lines[0].startswith("error: "), (argv, err[-3000:])
            assert lines[0].isprintable(), (argv, lines[0])
            self.rejections[_kind(lines[0])] += 1
        assert list(self.work.iterdir()) == [], (argv, list(self.work.iterdir()))
        made = {p.name for p in self.inputs.iterdir()} - before - set(leaves)
        assert not made, (argv, made)
        extra = [p.name for p in self.tmp.iterdir() if not p.name.startswith(self.allowed_tmp)]
        assert not extra, (argv, extra)
        return Result(code, out, err)

    def keep_input(self, argv: list[str]) -> Path:
        """A copy of the input's files and its argv (in ``OUT`` if set), to run again: hypothesis does not
        report an input that raised ``Hang``, nor shrink it (each try could take the hang limit)."""
        where = (OUT_PATH or self.work.parent) / f"{self.name}.hang"
        shutil.rmtree(where, ignore_errors=True)
        shutil.copytree(self.inputs, where / "inputs", symlinks=True)
        (where / "argv.json").write_text(json.dumps(argv) + "\n")
        return where

    def report(self) -> dict[str, Any]:
        doc = {
            "surface": self.name,
            "inputs": self.inputs_tried,
            "calls": sum(self.codes.values()),
            "exit_codes": {str(k): v for k, v in sorted(self.codes.items())},
            "tracebacks": 0,  # a traceback fails the run before this is written
            "seconds": round(time.perf_counter() - self.started, 1),
            "call_seconds": round(self.call_seconds, 1),
            # CPU time of this process and of its children that ended (planner servers, searches): wall time on a
            # shared machine also counts the waits for a core
            "cpu_seconds": round(_cpu() - self.cpu_started, 1),
            "slowest_calls": [[round(t, 2), a] for t, a in self.slowest],
            "seed": SEED,
            "rejections": dict(self.rejections.most_common(8)),
        }
        if OUT:
            Path(OUT).mkdir(parents=True, exist_ok=True)
            (Path(OUT) / f"{self.name}.json").write_text(json.dumps(doc, indent=1) + "\n")
        return doc


@dataclass
class Result:
    code: int
    out: str
    err: str


def _cpu() -> float:
    me, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + children.ru_utime + children.ru_stime


def _short(argv: list[str]) -> str:
    """An argv for the report: each argument cut to 40 characters, file paths to their names."""
    return " ".join((Path(a).name if "/" in a and len(a) < 300 else a)[:40] for a in argv)


def _kind(line: str) -> str:
    """A rejection's kind, for the counts: its first words (file names and values dropped)."""
    words = line[len("error: ") :].split()
    return " ".join(w for w in words[:4] if "/" not in w and "'" not in w and '"' not in w)[:60]


@contextlib.contextmanager
def surface(name: str, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> Iterator[Surface]:
    """A surface's run in its own empty directories (current directory and TMPDIR); its counts at the end."""
    import tempfile

    import egoagent.config

    work, inputs, tmp = tmp_path / "work", tmp_path / "inputs", tmp_path / "tmp"
    for d in (work, inputs, tmp):
        d.mkdir()
    # The defaults as the run found them (also what a generated `extends: ../default.yaml` names): the code is
    # imported once, and a change to configs/default.yaml in the shared checkout during a long run (a new key)
    # would make every later call a rejection of that key.
    old_default = egoagent.config.DEFAULT_CONFIG
    egoagent.config.DEFAULT_CONFIG = tmp_path / "default.yaml"
    egoagent.config.DEFAULT_CONFIG.write_text(old_default.read_text())
    old_cwd, old_env, old_tempdir = Path.cwd(), os.environ.get("TMPDIR"), tempfile.tempdir
    os.chdir(work)
    os.environ["TMPDIR"] = str(tmp)
    tempfile.tempdir = str(tmp)
    s = Surface(name, capsys, work, inputs, tmp)
    try:
        yield s
    finally:
        os.chdir(old_cwd)
        egoagent.config.DEFAULT_CONFIG = old_default
        tempfile.tempdir = old_tempdir
        if old_env is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = old_env
    s.report()
