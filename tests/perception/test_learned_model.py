"""The training side of the learned perception's network: the pixel-list class head is the 1x1 head it stands for,
the pixel sample keeps the loss's expectation, and a tiny training run writes weights the perception loads."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from egoagent.errors import UserError
from egoagent.perception.learned import train
from egoagent.perception.learned.classes import INDEX, NUM_CLASSES, STRUCTURE_INDICES
from egoagent.perception.learned.model import UNet
from egoagent.perception.learned.weights import read_weights


def test_the_pixel_head_is_the_segmentation_head_on_those_pixels() -> None:
    torch.manual_seed(0)
    net = UNet(NUM_CLASSES, (4, 8, 8, 8, 8)).eval()
    x = torch.randn(2, 4, 24, 24)
    with torch.inference_mode():
        seg, dep = net(x)
        feats = net.features(x)
        pix = feats.permute(0, 2, 3, 1).reshape(-1, feats.shape[1])
        logits = net.pixel_logits(pix)
        dep2 = net.depth(feats)[:, 0]
    assert torch.allclose(logits, seg.permute(0, 2, 3, 1).reshape(-1, NUM_CLASSES), atol=1e-5)
    assert torch.equal(dep, dep2)


def test_the_pixel_sample_keeps_every_thing_pixel_and_weighs_structure_back() -> None:
    torch.manual_seed(0)
    n = 200_000
    y = torch.full((n,), INDEX["Wall"], dtype=torch.long)
    y[: n // 10] = INDEX["Pen"]
    y[n // 10 : n // 5] = INDEX["Floor"]
    keep, w = train.pixel_sample(y, 0.25)
    assert len(keep) % train.PIXEL_QUANTUM == 0 and len(keep) == len(w)  # padded, so few distinct lengths
    keep, w = keep[w > 0], w[w > 0]
    kept = y[keep]
    assert len(set(keep.tolist())) == len(keep)
    assert (kept == INDEX["Pen"]).sum() == n // 10  # every thing pixel
    assert torch.all(w[kept == INDEX["Pen"]] == 1.0) and torch.all(w[kept < len(STRUCTURE_INDICES)] == 4.0)
    walls = float(w[kept == INDEX["Wall"]].sum())  # the weighted count is the whole count in expectation
    assert abs(walls - 0.8 * n) < 0.02 * n
    everything, ones = train.pixel_sample(y, 1.0)  # the whole map: one length for a batch size
    assert len(everything) == n and torch.all(ones == 1.0)


def _tiny_dataset(root: Path, frames: int = 6, size: int = 150) -> Path:
    rng = np.random.default_rng(0)
    labels = np.full((frames, size, size), INDEX["Wall"], np.uint8)
    labels[:, size // 2 :] = INDEX["Floor"]
    labels[:, 60:80, 60:80] = INDEX["Mug"]
    np.save(root / "rgb.npy", rng.integers(0, 255, (frames, size, size, 3), dtype=np.uint8))
    np.save(root / "label.npy", labels)
    np.save(root / "depth.npy", rng.uniform(0.5, 4.0, (frames, size, size)).astype(np.float16))
    np.save(root / "plan.npy", np.zeros(frames, np.int16))
    np.save(root / "pose.npy", np.array([(0, 0, 0, h) for h in (0, 30, 0, 15, 0, 30)][:frames], np.float32))
    manifest = {"floor_plans": ["FloorPlan7"], "kinds": {"explore": frames}, "renderer": "test"}
    (root / "manifest.json").write_text(json.dumps(manifest))
    return root


def test_a_tiny_training_run_writes_weights_the_perception_loads(tmp_path: Path) -> None:
    from egoagent.perception.learned.perception import LearnedPerception

    data = _tiny_dataset(tmp_path)
    out = tmp_path / "unet.pt"
    args = ["--data", str(data), "--out", str(out), "--checkpoint", str(tmp_path / "ck.pt"), "--steps", "2"]
    assert train.main([*args, "--batch", "2", "--widths", "8,16,24"]) == 0
    doc = read_weights(out)
    assert doc["widths"] == [8, 16, 24]
    info = doc["train"]
    assert (
        info["steps"] == 2
        and info["threads"] == train.THREADS
        and info["structure_keep"] == train.STRUCTURE_KEEP
    )
    p = LearnedPerception(out)
    from egoagent.sim.api import Pose

    pred = p.predict(np.zeros((300, 300, 3), np.uint8), Pose(0.0, 0.0, 0, 30))
    assert pred.labels.shape == (150, 150) and pred.depth.shape == (150, 150) and np.all(pred.depth > 0)


def test_training_without_frames_or_with_a_bad_share_is_a_user_error(tmp_path: Path) -> None:
    with pytest.raises(UserError, match="make perception-data"):
        train.main(["--data", str(tmp_path / "none"), "--out", str(tmp_path / "x.pt")])
    with pytest.raises(UserError, match="structure-keep"):
        train.main(["--data", str(_tiny_dataset(tmp_path)), "--structure-keep", "0"])
    for bad in ("16,x", "16", "16,0"):
        with pytest.raises(UserError, match="--widths"):
            train.main(["--data", str(tmp_path / "none"), "--widths", bad])


def test_a_run_resumed_from_its_checkpoint_goes_on_where_it_stopped(
    tmp_path: Path, capsys, monkeypatch
) -> None:
    """A four-step run, checkpointed every step, killed in its third step; resumed, it goes on from step two (its
    schedule, optimiser and generators with it) to four, and its weights say so. A resume with other settings,
    or with no checkpoint, is a one-line error."""
    data = _tiny_dataset(tmp_path)
    ck = tmp_path / "ck.pt"
    common = ["--data", str(data), "--checkpoint", str(ck), "--checkpoint-every", "0", "--steps", "4"]
    net = ["--batch", "2", "--widths", "8,16,24"]
    calls = {"n": 0}
    sample = train.pixel_sample

    def killed_in_step_three(*a, **k):  # noqa: ANN002, ANN003, ANN202
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt
        return sample(*a, **k)

    monkeypatch.setattr(train, "pixel_sample", killed_in_step_three)
    with pytest.raises(KeyboardInterrupt):
        train.main([*common, *net, "--out", str(tmp_path / "a.pt")])
    assert read_weights(ck)["resume"]["step"] == 2
    monkeypatch.setattr(train, "pixel_sample", sample)
    capsys.readouterr()
    assert train.main([*common, *net, "--out", str(tmp_path / "b.pt"), "--resume"]) == 0
    assert f"resumed from {ck} at step 2" in capsys.readouterr().out
    info = read_weights(tmp_path / "b.pt")["train"]
    assert info["resumed_at_step"] == 2 and info["steps"] == 4 and info["device"] == "cpu"
    assert read_weights(ck)["resume"]["step"] == 4
    with pytest.raises(UserError, match="--batch 2 \\(now 3\\)"):
        train.main([*common, "--batch", "3", "--widths", "8,16,24", "--resume"])
    with pytest.raises(UserError, match="no checkpoint"):
        train.main(["--data", str(data), "--checkpoint", str(tmp_path / "none.pt"), "--resume"])
