"""The shipped weights file: writing it after training, and loading it offline with one-line errors.

The file is a ``torch.save`` of a plain dict (read back with ``weights_only=True``): a format tag, the class order,
the network's widths, the input size, the training record, and the state dict in float16. A missing file, one that
is not such a dict, or one whose classes or shapes do not match this code is a ``UserError`` that names the file
and says to run ``make train-perception``.
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Any

from egoagent.errors import UserError
from egoagent.perception.learned.classes import CLASSES, NUM_CLASSES

WEIGHTS_FILE = Path(__file__).resolve().parents[2] / "data" / "perception" / "unet.pt"
FORMAT = "egoagent-perception-unet/1"
FIX = "run `make train-perception` to rebuild it"


def save_weights(model: Any, path: Path, info: dict[str, Any], resume: dict[str, Any] | None = None) -> Path:
    """Write ``model`` as a weights file; ``resume``: a training checkpoint's state to go on from (the float32
    weights, the optimiser, the step, the time spent, the random generators), kept beside the float16 weights so
    the file still loads as weights."""
    import torch

    from egoagent.perception.learned.data import INPUT_SIZE

    doc = {
        "format": FORMAT,
        "classes": list(CLASSES),
        "widths": list(model.widths),
        "input_size": INPUT_SIZE,
        "train": info,
        "state_dict": {k: v.detach().to(torch.float16).cpu() for k, v in model.state_dict().items()},
    }
    if resume is not None:
        doc["resume"] = resume
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    torch.save(doc, tmp)
    tmp.replace(path)
    return path


def read_weights(path: Path = WEIGHTS_FILE) -> dict[str, Any]:
    """The weights file's dict, checked; UserError naming the file otherwise."""
    import pickle
    import zipfile

    import torch

    if not path.exists():
        raise UserError(f"learned perception weights {path} are missing", FIX)
    try:
        doc = torch.load(path, map_location="cpu", weights_only=True)
    except (RuntimeError, EOFError, OSError, ValueError, pickle.UnpicklingError, zipfile.BadZipFile) as e:
        raise UserError(
            f"learned perception weights {path} are unreadable ({type(e).__name__})", FIX
        ) from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT or "state_dict" not in doc:
        raise UserError(f"learned perception weights {path} are not an {FORMAT} file", FIX)
    if list(doc.get("classes", [])) != list(CLASSES):
        raise UserError(f"learned perception weights {path} were trained on another class list", FIX)
    return doc


@functools.lru_cache(maxsize=2)
def load_model(path: Path = WEIGHTS_FILE) -> tuple[Any, int]:
    """(the network in eval mode, float32, batch norms folded, channels-last, its input size) from the weights
    file. Folding and the channels-last layout measured 27.4 -> 16.9 ms of CPU a frame for the network on one
    core."""
    import torch

    from egoagent.perception.learned.model import UNet, fold_batch_norm

    doc = read_weights(path)
    model = UNet(NUM_CLASSES, tuple(doc["widths"]))
    try:
        model.load_state_dict({k: v.float() for k, v in doc["state_dict"].items()})
    except (RuntimeError, KeyError, AttributeError, TypeError) as e:
        raise UserError(
            f"learned perception weights {path} do not fit the network ({str(e).splitlines()[0][:80]})", FIX
        ) from None
    model = fold_batch_norm(model).to(memory_format=torch.channels_last)  # type: ignore[call-overload]
    return model, int(doc["input_size"])
