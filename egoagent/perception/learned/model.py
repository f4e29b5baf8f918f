"""The network: a small U-Net, RGB (and the camera's known pitch) in, per-pixel class logits and log-depth out.

The input is the RGB frame plus one channel the agent knows without seeing: each pixel's ray elevation (the sine
of its angle above the horizontal), from the camera model and the pose's horizon. It tells the network where the
floor would lie at each pixel, which is most of what depth needs.

Four encoder stages (3x3 convolutions, batch norm, ReLU, max pooling) and a bottleneck, a decoder that upsamples,
adds the stage's skip features through a 1x1 projection and refines with one 3x3 convolution, and two 1x1 heads:
``NUM_CLASSES`` logits and one log-depth value (metres, natural log). Sized to run a 150x150 frame in well under
40 ms on one CPU core.
"""

from __future__ import annotations

import functools
from typing import cast

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from egoagent.sim.api import Pose
from egoagent.sim.camera import Intrinsics, pixel_rays, rotation

# the shipped weights' widths. 16/32/64/128/192 (train.py --widths) scored better on the unseen frames (mean IoU
# 0.490 against 0.445) but took the agent from 47.1% to 27.1% on the bench tasks: see the model card
WIDTHS = (16, 32, 64, 96, 128)
IN_CHANNELS = 4  # RGB + ray elevation


def _conv(cin: int, cout: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, padding=1, bias=False), nn.BatchNorm2d(cout), nn.ReLU(inplace=True)
    )


class UNet(nn.Module):
    """Class logits (N, C, H, W) and log-depth (N, H, W) from normalised RGB and elevation (N, 4, H, W)."""

    def __init__(self, num_classes: int, widths: tuple[int, ...] = WIDTHS) -> None:
        super().__init__()
        self.num_classes = num_classes
        self.widths = tuple(widths)
        w = self.widths
        self.enc = nn.ModuleList([nn.Sequential(_conv(IN_CHANNELS, w[0]), _conv(w[0], w[0]))])
        for a, b in zip(w[:-1], w[1:], strict=True):
            self.enc.append(nn.Sequential(_conv(a, b), _conv(b, b)))
        # decoder: from stage k+1 up to stage k
        self.lateral = nn.ModuleList([nn.Conv2d(w[k], w[k + 1], 1) for k in range(len(w) - 1)])
        self.refine = nn.ModuleList([_conv(w[k + 1], w[k]) for k in range(len(w) - 1)])
        self.seg = nn.Conv2d(w[0], num_classes, 1)
        self.depth = nn.Sequential(_conv(w[0], w[0]), nn.Conv2d(w[0], 1, 1))

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """The decoder's full-resolution features (N, widths[0], H, W), which both heads read."""
        skips = []
        for k, stage in enumerate(self.enc):
            if k:
                x = F.max_pool2d(x, 2, ceil_mode=True)
            x = stage(x)
            skips.append(x)
        for k in range(len(self.enc) - 2, -1, -1):
            s = skips[k]
            x = F.interpolate(x, size=s.shape[-2:], mode="bilinear", align_corners=False)
            x = self.refine[k](x + self.lateral[k](s))
        return x

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        x = self.features(x)
        return self.seg(x), self.depth(x)[:, 0]

    def pixel_logits(self, feats: torch.Tensor) -> torch.Tensor:
        """The class head on a list of pixels' features (P, widths[0]) -> (P, C): the same 1x1 convolution as
        ``seg``, for a loss that reads only some of the pixels."""
        return F.linear(feats, self.seg.weight.view(self.num_classes, -1), self.seg.bias)


MEAN = torch.tensor([0.5, 0.5, 0.5]).view(1, 3, 1, 1)
STD = torch.tensor([0.25, 0.25, 0.25]).view(1, 3, 1, 1)


@functools.lru_cache(maxsize=32)
def elevation(horizon: int, size: int) -> np.ndarray:
    """(size, size) float32: the sine of each pixel ray's elevation for a camera pitched by ``horizon`` degrees
    (+ is down), for a ``size``-pixel frame of the 60-degree camera."""
    cam = Intrinsics(width=size, height=size)
    rays = pixel_rays(cam).astype(np.float64)
    up = rotation(Pose(0.0, 0.0, 0, horizon)) @ np.array([0.0, 1.0, 0.0])
    e = (rays @ up) / np.linalg.norm(rays, axis=-1)
    return e.astype(np.float32)


def to_input(rgb: torch.Tensor, elev: torch.Tensor) -> torch.Tensor:
    """uint8 (N, H, W, 3) frames and their (N, H, W) elevation -> the network's float input (N, 4, H, W)."""
    x = rgb.permute(0, 3, 1, 2).float().div_(255.0)
    x = (x - MEAN) / STD
    return torch.cat([x, elev[:, None] * 2.0], 1)


def fold_batch_norm(model: UNet) -> UNet:
    """The network in eval mode with each batch norm folded into the convolution before it (same outputs up to
    rounding, fewer passes over the feature maps at inference)."""
    model.eval()
    for module in model.modules():
        if not isinstance(module, nn.Sequential):
            continue
        layers = list(module)
        for k in range(len(layers) - 1):
            conv, bn = layers[k], layers[k + 1]
            if not (isinstance(conv, nn.Conv2d) and isinstance(bn, nn.BatchNorm2d)):
                continue
            assert bn.running_var is not None and bn.running_mean is not None
            scale = bn.weight.detach() / torch.sqrt(bn.running_var + bn.eps)
            kernel = cast(tuple[int, int], conv.kernel_size)
            padding = cast("str | tuple[int, int]", conv.padding)
            fused = nn.Conv2d(conv.in_channels, conv.out_channels, kernel, padding=padding)
            assert fused.bias is not None
            with torch.no_grad():
                fused.weight.copy_(conv.weight * scale.view(-1, 1, 1, 1))
                b = conv.bias.detach() if conv.bias is not None else torch.zeros_like(bn.running_mean)
                fused.bias.copy_((b - bn.running_mean) * scale + bn.bias.detach())
            module[k] = fused
            module[k + 1] = nn.Identity()
    return model
