"""write_json_atomic on a failing disk: the error reaches the caller, the old file stays, no temporary is left."""

from __future__ import annotations

import errno
import io
import json
import os
from pathlib import Path
from typing import Any

import pytest

from egoagent.evaluation import store as store_mod
from egoagent.evaluation.store import write_json_atomic


class _FullDiskFile(io.TextIOWrapper):
    """A real file on disk whose writes fail the way a full disk fails them."""

    def write(self, s: str) -> int:
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


def _full_disk_open(path: Any, mode: str = "r", *a: Any, **kw: Any) -> Any:
    return _FullDiskFile(open(path, mode.replace("w", "wb"), *a, **kw))


@pytest.mark.parametrize("where", ("write", "fsync"))
def test_full_disk_leaves_the_old_file_and_no_temporary(
    where: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    out = tmp_path / "records" / "ep.json"
    write_json_atomic(out, {"old": True})
    if where == "write":
        monkeypatch.setattr(store_mod, "open", _full_disk_open, raising=False)
    else:

        def full(fd: int) -> None:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

        monkeypatch.setattr(store_mod.os, "fsync", full)
    with pytest.raises(OSError) as e:
        write_json_atomic(out, {"new": True})
    assert e.value.errno == errno.ENOSPC
    assert sorted(p.name for p in out.parent.iterdir()) == ["ep.json"]
    assert json.loads(out.read_text()) == {"old": True}
    monkeypatch.undo()
    write_json_atomic(out, {"new": True})
    assert json.loads(out.read_text()) == {"new": True}
    assert sorted(p.name for p in out.parent.iterdir()) == ["ep.json"]


def test_a_failed_rename_leaves_no_temporary(tmp_path: Path) -> None:
    """The target is a directory, so the rename fails after the temporary was written in full."""
    (tmp_path / "ep.json").mkdir()
    with pytest.raises(OSError):
        write_json_atomic(tmp_path / "ep.json", {"x": 1})
    assert [p.name for p in tmp_path.iterdir()] == ["ep.json"]
