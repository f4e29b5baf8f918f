"""The shipped weights: they load offline, they are small, and a missing or corrupt file is a one-line error."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from egoagent.errors import UserError
from egoagent.perception.learned.perception import LearnedPerception
from egoagent.perception.learned.weights import WEIGHTS_FILE, read_weights
from egoagent.perception.modes import make_perception


def test_shipped_weights_load_and_fit_the_budget() -> None:
    assert WEIGHTS_FILE.stat().st_size <= 20 * 1024 * 1024
    doc = read_weights()
    assert doc["train"]["steps"] > 0
    p = make_perception("learned")
    assert p.mode == "learned" and isinstance(p, LearnedPerception)


@pytest.mark.parametrize("content", [None, b"not a torch file", b"PK\x03\x04 broken zip"])
def test_missing_or_corrupt_weights_name_the_file_and_the_fix(tmp_path: Path, content: bytes | None) -> None:
    path = tmp_path / "unet.pt"
    if content is not None:
        path.write_bytes(content)
    with pytest.raises(UserError) as e:
        LearnedPerception(path)
    msg = str(e.value)
    assert str(path) in msg and "make train-perception" in msg and "\n" not in msg


def test_a_torch_file_of_something_else_is_refused(tmp_path: Path) -> None:
    import torch

    path = tmp_path / "other.pt"
    torch.save({"state_dict": {"w": torch.zeros(2)}}, path)
    with pytest.raises(UserError, match="make train-perception"):
        LearnedPerception(path)


def test_bad_weights_exit_2_with_one_line(tmp_path: Path) -> None:
    path = tmp_path / "unet.pt"
    path.write_bytes(b"\x00" * 64)
    out = subprocess.run(
        [sys.executable, "-m", "egoagent.bench.perception", "--weights", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2
    lines = [line for line in out.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and str(path) in lines[0] and "make train-perception" in lines[0]


def test_folding_the_batch_norms_keeps_the_outputs() -> None:
    import torch

    from egoagent.perception.learned.classes import NUM_CLASSES
    from egoagent.perception.learned.model import UNet, fold_batch_norm

    torch.manual_seed(0)
    net = UNet(NUM_CLASSES)
    net.train()
    with torch.no_grad():  # batch statistics that are not the identity
        for _ in range(3):
            net(torch.randn(2, 4, 40, 40) * 2 + 0.5)
    net.eval()
    x = torch.randn(1, 4, 40, 40)
    with torch.inference_mode():
        seg, dep = net(x)
        folded = fold_batch_norm(net)
        assert not any(isinstance(m, torch.nn.BatchNorm2d) for m in folded.modules())
        seg2, dep2 = folded.to(memory_format=torch.channels_last)(
            x.contiguous(memory_format=torch.channels_last)
        )
    assert torch.allclose(seg, seg2, atol=1e-4) and torch.allclose(dep, dep2, atol=1e-4)
