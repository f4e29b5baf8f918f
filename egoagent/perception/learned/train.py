"""Training the U-Net on the rendered training frames (``make train-perception``), on CPU, within a time budget.

Batches are 96x96 crops of the 150x150 frames (flipped left-right at random, brightness and contrast jittered),
with the elevation channel cropped alongside. Most crops are centred near a pixel of a thing class drawn uniformly
over the classes the training frames contain (``BALANCED``), the rest anywhere: small objects cover a tiny share of
the pixels, and a crop drawn anywhere would show most of them a handful of times in a short run. The loss is
class-weighted cross-entropy plus the L1 error of log-depth; the class weights are ``freq ** -0.5`` of the class
frequencies in crops drawn that way (measured on a few hundred drawn batches), so the rare classes are not counted
twice over, once by the sampling and again by the weights. The cross-entropy reads a list of pixels, not the whole
logit map: every pixel of a thing class and a share ``STRUCTURE_KEEP`` of the floor, wall, ceiling and furniture
pixels, weighted by its inverse so the loss is the whole map's in expectation. AdamW with a short warm-up and a
cosine decay driven by whichever runs out first, the step budget or the wall-clock budget, so a slow shared machine
ends with a decayed learning rate instead of being cut off mid-schedule. Where the CPU has bfloat16 units the
forward pass runs under bfloat16 autocast (the weights and the optimiser stay float32). Every frame of a few held-out training floor
plans is scored at the end (mean IoU, depth AbsRel) and written to the weights' metadata; the unseen floor plans are
never read here.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path
from typing import Any

# Two OpenMP threads that spin while they wait are many times slower than one on a loaded machine (measured: 18 s
# against 3 s a step at load 14 on 2 cores); passive waiting makes two threads no worse than one.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import numpy as np  # noqa: E402

from egoagent import splits  # noqa: E402
from egoagent.config import REPO_ROOT  # noqa: E402
from egoagent.errors import UserError  # noqa: E402
from egoagent.perception.learned.classes import NUM_CLASSES  # noqa: E402

DATA_DIR = REPO_ROOT / "results" / "perception" / "data"
CROP = 96
MIN_DEPTH, MAX_DEPTH = 0.05, 12.0
DEPTH_WEIGHT = 2.0
VAL_EVERY = (
    splits.DEVELOPMENT_EVERY
)  # the development floor plans are held out for the end-of-training scores
BALANCED = 0.6  # share of the crops centred near a pixel of a class drawn uniformly over the thing classes
CENTRE_STRIDE = 3  # candidate crop centres: every 3rd pixel of the class map, each way
# share of the structure pixels (floor, wall, ceiling, furniture: 61% of a balanced crop's pixels) the loss reads.
# Measured on one core, a 12-crop step: 544 ms CPU in float32 with the loss on the whole logit map, 359 ms under
# bfloat16 autocast, 270 ms with the loss on a pixel list, 167 ms with a quarter of the structure pixels in it
STRUCTURE_KEEP = 0.25
# the shipped weights' recipe: 12 crops a step on one thread. On both cores 24 crops a step pass over 1.45x the
# crops (231 ms a step against 164 ms for 12 on one, idle machine; 12 on 2 threads take 139 ms: small tensors split
# badly); that run (--threads 2 --batch 24 --widths 16,32,64,128,192) is the model card's "A wider network"
BATCH = 12
THREADS = 1
PIXEL_QUANTUM = 4096  # the class loss's pixel list is padded to a multiple of this (see pixel_sample)
CHECKPOINT_EVERY = 600.0  # seconds between checkpoints of the weights during the run
PRINT_EVERY = float(os.environ.get("EGOAGENT_TRAIN_PRINT_EVERY", "30"))


def load_dataset(data_dir: Path) -> dict[str, Any]:
    """The arrays ``make perception-data`` wrote, or a one-line UserError saying how to make them."""
    names = ("rgb", "label", "depth", "plan", "pose")
    missing = [n for n in names if not (data_dir / f"{n}.npy").exists()]
    if missing or not (data_dir / "manifest.json").exists():
        raise UserError(f"no training frames in {data_dir}", "run `make perception-data` first")
    out: dict[str, Any] = {n: np.load(data_dir / f"{n}.npy") for n in names}
    out["manifest"] = json.loads((data_dir / "manifest.json").read_text())
    return out


class CropSampler:
    """Top-left corners of training crops: a share ``balanced`` centred (with jitter) on a pixel of a thing class
    drawn uniformly over the classes present, the rest uniformly anywhere in the frame."""

    def __init__(
        self, labels: np.ndarray, frames: np.ndarray, rng: np.random.Generator, balanced: float = BALANCED
    ) -> None:
        from egoagent.perception.learned.classes import STRUCTURE_INDICES

        self.frames, self.rng, self.balanced = frames, rng, balanced
        self.size = labels.shape[1]
        grid = labels[frames][:, ::CENTRE_STRIDE, ::CENTRE_STRIDE]
        flat = grid.ravel()
        order = np.argsort(flat, kind="stable")
        bounds = np.searchsorted(flat[order], np.arange(NUM_CLASSES + 1))
        self.per_class: dict[int, np.ndarray] = {}
        for c in range(NUM_CLASSES):
            if c not in STRUCTURE_INDICES and bounds[c + 1] > bounds[c]:
                self.per_class[c] = order[bounds[c] : bounds[c + 1]]
        self.classes = np.array(sorted(self.per_class))
        self.grid_shape = grid.shape

    def draw(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(frame indices, crop top rows, crop left columns) for ``n`` crops."""
        rng, size, half = self.rng, self.size, CROP // 2
        frames = self.frames[rng.integers(0, len(self.frames), n)]
        ys, xs = rng.integers(0, size - CROP + 1, (2, n))
        for k in np.nonzero(rng.random(n) < self.balanced)[0] if len(self.classes) else ():
            cells = self.per_class[int(rng.choice(self.classes))]
            f, gy, gx = np.unravel_index(cells[rng.integers(0, len(cells))], self.grid_shape)
            jy, jx = rng.integers(-CROP // 4, CROP // 4 + 1, 2)
            frames[k] = self.frames[f]
            ys[k] = np.clip(gy * CENTRE_STRIDE - half + jy, 0, size - CROP)
            xs[k] = np.clip(gx * CENTRE_STRIDE - half + jx, 0, size - CROP)
        return frames, ys, xs


def sampled_class_weights(labels: np.ndarray, sampler: CropSampler, batches: int = 300) -> np.ndarray:
    """``class_weights`` of the class frequencies in crops drawn by ``sampler`` (a copy of its generator)."""
    import copy

    probe = copy.copy(sampler)
    probe.rng = np.random.default_rng(12345)
    counts = np.zeros(NUM_CLASSES, dtype=np.int64)
    for _ in range(batches):
        for f, y, x in zip(*probe.draw(16), strict=True):
            counts += np.bincount(labels[f, y : y + CROP, x : x + CROP].ravel(), minlength=NUM_CLASSES)
    return class_weights_from_counts(counts)


def class_weights_from_counts(counts: np.ndarray) -> np.ndarray:
    """Per-class loss weights ``freq ** -0.5``, normalised to a pixel-weighted mean of 1, capped at 10x the
    median; 0 for a class never seen."""
    counts = counts.astype(np.float64)
    freq = counts / counts.sum()
    w = np.where(counts > 0, (freq + 1e-9) ** -0.5, 0.0)
    w /= (w * freq).sum()
    return np.minimum(w, 10.0 * np.median(w[counts > 0])).astype(np.float32)


def _widths(text: str | None) -> tuple[int, ...] | None:
    """--widths as a tuple (None: the model's default), or a one-line UserError."""
    if text is None:
        return None
    try:
        widths = tuple(int(w) for w in text.split(","))
    except ValueError:
        widths = ()
    if len(widths) < 2 or min(widths) < 1:
        raise UserError(
            f"--widths {text!r} is not a list of stage widths",
            "give positive integers, e.g. 16,32,64,128,192",
        )
    return widths


def main(argv: list[str] | None = None) -> int:  # noqa: PLR0915 - one training run, read top to bottom
    ap = argparse.ArgumentParser(description="train the learned perception's U-Net")
    ap.add_argument("--data", type=Path, default=DATA_DIR)
    ap.add_argument("--out", type=Path, default=None, help="weights file (default: the shipped one)")
    ap.add_argument("--steps", type=int, default=40000)
    ap.add_argument("--minutes", type=float, default=55.0, help="wall-clock budget of the optimisation loop")
    ap.add_argument("--batch", type=int, default=BATCH)
    ap.add_argument("--lr", type=float, default=3e-3)
    ap.add_argument("--threads", type=int, default=THREADS)
    ap.add_argument(
        "--widths",
        default=None,
        help="the U-Net's channel widths per stage, comma-separated (default: model.WIDTHS)",
    )
    ap.add_argument(
        "--precision",
        choices=("auto", "bf16", "fp32"),
        default="auto",
        help="forward pass under bfloat16 autocast (auto: where the CPU has bfloat16 units)",
    )
    ap.add_argument(
        "--structure-keep",
        type=float,
        default=STRUCTURE_KEEP,
        help="share of floor/wall/ceiling/furniture pixels the class loss reads",
    )
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--balanced", type=float, default=BALANCED, help="share of crops centred on a rare class")
    ap.add_argument(
        "--checkpoint",
        type=Path,
        default=REPO_ROOT / "results" / "perception" / "checkpoint.pt",
        help="weights and the run's state, written every --checkpoint-every seconds and when the loop ends",
    )
    ap.add_argument(
        "--checkpoint-every", type=float, default=CHECKPOINT_EVERY, help="seconds between checkpoints"
    )
    ap.add_argument(
        "--resume",
        action="store_true",
        help="go on from --checkpoint (same settings): its step, schedule, optimiser and time spent",
    )
    ap.add_argument(
        "--device",
        choices=("auto", "cpu", "cuda"),
        default="auto",
        help="where the network trains (auto: CUDA when torch sees a GPU)",
    )
    args = ap.parse_args(argv)
    widths = _widths(args.widths)

    import torch
    from torch.nn import functional as F

    from egoagent.perception.learned.model import WIDTHS, UNet, elevation, to_input
    from egoagent.perception.learned.weights import WEIGHTS_FILE, save_weights

    torch.set_num_threads(args.threads)
    cuda = args.device == "cuda" or (args.device == "auto" and torch.cuda.is_available())
    if cuda and not torch.cuda.is_available():
        raise UserError("--device cuda but torch sees no GPU", "run with --device cpu (or auto)")
    device = torch.device("cuda" if cuda else "cpu")
    bf16 = args.precision == "bf16" or (
        args.precision == "auto"
        and bool(torch.cuda.is_bf16_supported() if cuda else torch.ops.mkldnn._is_mkldnn_bf16_supported())
    )
    resumed = _resume_state(args) if args.resume else None
    if not 0.0 < args.structure_keep <= 1.0:
        raise UserError(f"--structure-keep {args.structure_keep} is not a share", "give a value in (0, 1]")
    torch.manual_seed(args.seed)
    rng = np.random.default_rng(args.seed)
    t_start = time.perf_counter()
    load0 = os.getloadavg()[0]
    ds = load_dataset(args.data)
    plans = ds["manifest"]["floor_plans"]
    val_plans = {i for i in range(len(plans)) if splits.is_development(i)}  # the development split
    is_val = np.isin(ds["plan"], list(val_plans))
    tr_idx, va_idx = np.nonzero(~is_val)[0], np.nonzero(is_val)[0]
    # kept compact (uint8 labels, float16 log-depth, one elevation map per horizon), widened per batch
    rgb = torch.from_numpy(ds["rgb"])
    labels = torch.from_numpy(ds["label"])
    logd = torch.from_numpy(
        np.log(np.clip(ds["depth"].astype(np.float32), MIN_DEPTH, MAX_DEPTH)).astype(np.float16)
    )
    size = rgb.shape[1]
    horizons = ds["pose"][:, 3].astype(int)
    levels = sorted(set(horizons.tolist()))
    elev_maps = torch.from_numpy(np.stack([elevation(h, size) for h in levels]))
    level_of = torch.from_numpy(np.searchsorted(levels, horizons))
    sampler = CropSampler(ds["label"], tr_idx, rng, args.balanced)
    weights = torch.from_numpy(sampled_class_weights(ds["label"], sampler))
    print(
        f"{len(tr_idx)} training frames on {len(plans) - len(val_plans)} floor plans, {len(va_idx)} held out on "
        f"{', '.join(plans[i] for i in sorted(val_plans))}; {NUM_CLASSES} classes; "
        f"{'bfloat16 autocast' if bf16 else 'float32'}; ready after {time.perf_counter() - t_start:.0f} s; "
        f"load average {load0:.1f}",
        flush=True,
    )

    # channels-last convolutions measured ~25% faster per step than the default layout on this CPU
    model = UNet(NUM_CLASSES, widths or WIDTHS)
    model = model.to(device=device, memory_format=torch.channels_last)  # type: ignore[call-overload]
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=1e-4)
    weights = weights.to(device)
    budget = args.minutes * 60.0
    warm = 0.03
    run_seg = run_dep = 0.0
    step = 0
    spent = 0.0  # seconds of optimisation before this process (a resumed run's)
    if resumed is not None:
        model.load_state_dict(resumed["model"])
        opt.load_state_dict(resumed["optimiser"])
        step, spent = int(resumed["step"]), float(resumed["spent_s"])
        run_seg, run_dep = float(resumed["run_seg"]), float(resumed["run_dep"])
        rng.bit_generator.state = resumed["numpy_rng"]
        torch.set_rng_state(resumed["torch_rng"])
        print(
            f"resumed from {args.checkpoint} at step {step}, {spent / 60:.1f} min of optimisation done "
            f"({100 * max(step / args.steps, spent / budget):.0f}% of the run)",
            flush=True,
        )
    t0 = time.perf_counter()
    last_print = last_ckpt = t0

    def checkpoint() -> None:
        state = {
            "settings": _settings(args),
            "model": {k: v.detach().cpu() for k, v in model.state_dict().items()},
            "optimiser": opt.state_dict(),
            "step": step,
            "spent_s": spent + time.perf_counter() - t0,
            "run_seg": run_seg,
            "run_dep": run_dep,
            "numpy_rng": rng.bit_generator.state,
            "torch_rng": torch.get_rng_state(),
        }
        save_weights(model, args.checkpoint, {"checkpoint_step": step}, resume=state)

    first = max(step / args.steps, spent / budget)  # the share of the run done before this process
    try:
        while True:
            progress = max(step / args.steps, (spent + time.perf_counter() - t0) / budget)
            if progress >= 1.0:
                break
            lr = args.lr * (progress / warm if progress < warm else 0.5 * (1 + math.cos(math.pi * progress)))
            for g in opt.param_groups:
                g["lr"] = lr
            pick, ys, xs = sampler.draw(args.batch)
            sl = [(slice(y, y + CROP), slice(x, x + CROP)) for y, x in zip(ys, xs, strict=True)]
            xb = torch.stack([rgb[i][a, b] for i, (a, b) in zip(pick, sl, strict=True)])
            eb = torch.stack([elev_maps[level_of[i]][a, b] for i, (a, b) in zip(pick, sl, strict=True)])
            yb = torch.stack([labels[i][a, b] for i, (a, b) in zip(pick, sl, strict=True)]).long()
            db = torch.stack([logd[i][a, b] for i, (a, b) in zip(pick, sl, strict=True)]).float()
            flip = torch.from_numpy(rng.random(args.batch) < 0.5)
            xb[flip], eb[flip], yb[flip], db[flip] = (
                xb[flip].flip(2),
                eb[flip].flip(2),
                yb[flip].flip(2),
                db[flip].flip(2),
            )
            x = to_input(xb, eb)
            gain = torch.from_numpy(rng.uniform(0.85, 1.15, (args.batch, 1, 1, 1)).astype(np.float32))
            shift = torch.from_numpy(rng.uniform(-0.15, 0.15, (args.batch, 1, 1, 1)).astype(np.float32))
            x[:, :3] = x[:, :3] * gain + shift
            x, yb, db = x.to(device), yb.to(device), db.to(device)
            with torch.autocast(device.type, dtype=torch.bfloat16, enabled=bf16):
                feats = model.features(x.contiguous(memory_format=torch.channels_last))
                dep = model.depth(feats)[:, 0].float()
                # channels-last features are (N, H, W, C) in memory: the pixel list is a view, then a selection
                pix = feats.permute(0, 2, 3, 1).reshape(-1, feats.shape[1])
                y = yb.reshape(-1)
                keep, pix_w = pixel_sample(y, args.structure_keep)
                logits = model.pixel_logits(pix[keep]).float()
            w_pix = weights[y[keep]] * pix_w
            l_seg = (F.cross_entropy(logits, y[keep], reduction="none") * w_pix).sum() / w_pix.sum()
            l_dep = (dep - db).abs().mean()
            loss = l_seg + DEPTH_WEIGHT * l_dep
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            step += 1
            run_seg = 0.98 * run_seg + 0.02 * l_seg.item() if step > 1 else l_seg.item()
            run_dep = 0.98 * run_dep + 0.02 * l_dep.item() if step > 1 else l_dep.item()
            now = time.perf_counter()
            if args.checkpoint is not None and now - last_ckpt >= args.checkpoint_every:
                last_ckpt = now
                checkpoint()
            if now - last_print >= PRINT_EVERY:
                last_print = now
                el = spent + now - t0
                done = max(step / args.steps, el / budget)
                eta = (now - t0) / (done - first) * (1 - done) if done > first else 0.0
                epoch = step * args.batch * CROP * CROP / (len(tr_idx) * size * size)
                print(
                    f"step {step} (epoch {epoch:.2f} in crop pixels) lr {lr:.2e} loss seg {run_seg:.3f} "
                    f"log-depth L1 {run_dep:.3f}; {step * args.batch / el:.1f} crops/s; {el / 60:.1f} min elapsed, "
                    f"ETA {eta / 60:.1f} min; load {os.getloadavg()[0]:.1f}",
                    flush=True,
                )
    except KeyboardInterrupt:  # stopped by hand (or by a scheduler's signal turned into one): nothing is lost
        if args.checkpoint is not None:
            checkpoint()
            print(
                f"stopped at step {step}; checkpoint -> {args.checkpoint} (go on with --resume)", flush=True
            )
        raise
    if args.checkpoint is not None:
        checkpoint()  # the run's end: a resume from it goes straight to the scores
    train_s = spent + time.perf_counter() - t0
    epochs = step * args.batch * CROP * CROP / (len(tr_idx) * size * size)
    print(
        f"optimisation: {step} steps, {epochs:.2f} epochs (in crop pixels), {train_s / 60:.1f} min",
        flush=True,
    )

    model.eval()
    model = model.cpu()  # scored on the CPU, as the agent runs it
    t_val = time.perf_counter()
    va = torch.from_numpy(va_idx)
    val = score(model, rgb[va], elev_maps[level_of[va]], labels[va].long(), logd[va].float())
    print(
        f"held-out training floor plans: mIoU {val['miou']:.3f}, depth AbsRel {val['absrel']:.3f}, "
        f"delta1 {val['delta1']:.3f} ({len(va_idx)} frames, {time.perf_counter() - t_val:.0f} s)",
        flush=True,
    )
    wall = time.perf_counter() - t_start
    info = {
        "data": str(args.data),
        "frames": int(len(rgb)),
        "frame_kinds": ds["manifest"].get("kinds"),
        "renderer": ds["manifest"].get("renderer"),
        "train_frames": int(len(tr_idx)),
        "train_floor_plans": [p for i, p in enumerate(plans) if i not in val_plans],
        "heldout_floor_plans": [plans[i] for i in sorted(val_plans)],
        "steps": step,
        "batch": args.batch,
        "crop": CROP,
        "balanced_crops": args.balanced,
        "epochs": round(epochs, 2),
        "lr": args.lr,
        "seed": args.seed,
        "threads": args.threads,
        "device": torch.cuda.get_device_name(0) if cuda else "cpu",
        "resumed_at_step": None if resumed is None else int(resumed["step"]),
        "precision": "bf16 autocast" if bf16 else "fp32",
        "structure_keep": args.structure_keep,
        "widths": list(model.widths),
        "optimisation_minutes": round(train_s / 60, 1),
        "wall_minutes": round(wall / 60, 1),
        "load_average_start": round(load0, 1),
        "load_average_end": round(os.getloadavg()[0], 1),
        "final_loss": {"seg": round(run_seg, 4), "log_depth_l1": round(run_dep, 4)},
        "heldout": {k: round(v, 4) for k, v in val.items()},
    }
    out = save_weights(model, args.out or WEIGHTS_FILE, info)
    print(f"weights -> {out} ({out.stat().st_size / 1e6:.2f} MB); wall time {wall / 60:.1f} min")
    print(json.dumps({"train": "perception", **{k: v for k, v in info.items() if "floor_plans" not in k}}))
    return 0


RESUME_SETTINGS = ("steps", "minutes", "batch", "lr", "widths", "seed", "balanced", "structure_keep", "data")


def _settings(args: argparse.Namespace) -> dict[str, Any]:
    """The settings a resumed run must share with the run it goes on from (its schedule and its batches)."""
    return {k: str(getattr(args, k)) for k in RESUME_SETTINGS}


def _resume_state(args: argparse.Namespace) -> dict[str, Any]:
    """The checkpoint's run state, or a one-line UserError: no checkpoint, one without a run state, or one of
    another run's settings."""
    from egoagent.perception.learned.weights import read_weights

    path = args.checkpoint
    if path is None or not path.exists():
        raise UserError(
            f"--resume but there is no checkpoint at {path}", "run without --resume to start afresh"
        )
    state = read_weights(path).get("resume")
    if state is None:
        raise UserError(
            f"{path} holds weights but no run state to resume",
            "run without --resume (checkpoints written since --resume was added hold one)",
        )
    was, now = state["settings"], _settings(args)
    differ = [
        f"--{k.replace('_', '-')} {was[k]} (now {now[k]})" for k in RESUME_SETTINGS if was.get(k) != now[k]
    ]
    if differ:
        raise UserError(
            f"the checkpoint's run had {', '.join(differ)}",
            "resume with the settings it was started with, or run without --resume",
        )
    return dict(state)


def pixel_sample(y, keep_share: float, quantum: int = PIXEL_QUANTUM):  # noqa: ANN001, ANN201 - torch tensors
    """(indices into the flat labels ``y`` the class loss reads, each one's weight): every thing-class pixel with
    weight 1, and each structure pixel with probability ``keep_share`` and weight ``1 / keep_share``. The list is
    padded with weight-0 entries to a multiple of ``quantum``: a new length every step made oneDNN build (and keep)
    new bfloat16 kernels every step (measured: 1.5 GB after 100 steps of one linear layer, against 0.7 GB padded;
    the first run grew by 300 MB a minute and was stopped)."""
    import torch

    from egoagent.perception.learned.classes import STRUCTURE_INDICES

    structure = y < len(STRUCTURE_INDICES)  # the structure classes come first in CLASSES
    if keep_share >= 1.0:
        return torch.arange(len(y), device=y.device), torch.ones(len(y), device=y.device)
    keep = torch.nonzero(~structure | (torch.rand(len(y), device=y.device) < keep_share))[:, 0]
    pix_w = torch.where(structure[keep], 1.0 / keep_share, 1.0)
    pad = -len(keep) % quantum
    if pad:
        keep = torch.cat([keep, torch.zeros(pad, dtype=keep.dtype, device=y.device)])
        pix_w = torch.cat([pix_w, torch.zeros(pad, device=y.device)])
    return keep, pix_w


def score(model, rgb, elev, labels, logd, batch: int = 16) -> dict[str, float]:  # noqa: ANN001 - torch types
    """Mean IoU over the classes present (in truth or prediction), depth AbsRel and delta1, on whole frames."""
    import torch

    from egoagent.perception.learned.model import to_input

    inter = np.zeros(NUM_CLASSES)
    union = np.zeros(NUM_CLASSES)
    rel, good, n = 0.0, 0.0, 0
    with torch.inference_mode():
        for i in range(0, len(rgb), batch):
            seg, dep = model(to_input(rgb[i : i + batch], elev[i : i + batch]))
            pred = seg.argmax(1).numpy().ravel()
            true = labels[i : i + batch].numpy().ravel()
            inter += np.bincount(true[pred == true], minlength=NUM_CLASSES)
            union += np.bincount(true, minlength=NUM_CLASSES) + np.bincount(pred, minlength=NUM_CLASSES)
            d_true = np.exp(logd[i : i + batch].numpy())
            d_pred = np.exp(dep.numpy())
            rel += float((np.abs(d_pred - d_true) / d_true).sum())
            good += float((np.maximum(d_pred / d_true, d_true / d_pred) < 1.25).sum())
            n += d_true.size
    union -= inter
    present = union > 0
    return {
        "miou": float((inter[present] / union[present]).mean()) if present.any() else 0.0,
        "absrel": rel / max(n, 1),
        "delta1": good / max(n, 1),
        "classes": int(present.sum()),
    }


if __name__ == "__main__":
    from egoagent.perception.learned.entry import exit_on_user_error

    raise SystemExit(exit_on_user_error(main))
