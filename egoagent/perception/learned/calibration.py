"""How far the network's class scores can be read as probabilities: expected calibration error, and a temperature
fitted on the development split that makes them calibrated.

``expected_calibration_error`` bins pixels by the top class's softmax probability (``BINS`` equal bins over [0, 1])
and averages, weighted by the pixels in each bin, the gap between that probability and how often the top class is
right. ``fit_temperature`` finds the single temperature T (logits divided by T) of least negative log-likelihood on
the pixels given, by golden-section search over log T.
"""

from __future__ import annotations

import math

import numpy as np

BINS = 15
T_RANGE = (0.25, 8.0)


def _log_softmax(logits: np.ndarray) -> np.ndarray:
    z = logits - logits.max(1, keepdims=True)
    return z - np.log(np.exp(z).sum(1, keepdims=True))


def expected_calibration_error(logits: np.ndarray, labels: np.ndarray, temperature: float = 1.0) -> float:
    """ECE of pixels' class ``logits`` (N, C) against their true ``labels`` (N,) at ``temperature``."""
    logp = _log_softmax(logits.astype(np.float64) / temperature)
    conf = np.exp(logp.max(1))
    right = logp.argmax(1) == labels
    bins = np.minimum((conf * BINS).astype(np.int64), BINS - 1)
    n = np.bincount(bins, minlength=BINS).astype(np.float64)
    conf_sum = np.bincount(bins, weights=conf, minlength=BINS)
    right_sum = np.bincount(bins, weights=right.astype(np.float64), minlength=BINS)
    return float(np.abs(conf_sum - right_sum).sum() / max(n.sum(), 1.0))


def nll(logits: np.ndarray, labels: np.ndarray, temperature: float) -> float:
    """Mean negative log-likelihood of the true labels at ``temperature``."""
    logp = _log_softmax(logits.astype(np.float64) / temperature)
    return float(-logp[np.arange(len(labels)), labels].mean())


def fit_temperature(logits: np.ndarray, labels: np.ndarray, iterations: int = 40) -> float:
    """The temperature in ``T_RANGE`` of least NLL (the NLL is convex in 1/T, so one minimum)."""
    a, b = math.log(T_RANGE[0]), math.log(T_RANGE[1])
    g = (math.sqrt(5) - 1) / 2
    c, d = b - g * (b - a), a + g * (b - a)
    fc, fd = nll(logits, labels, math.exp(c)), nll(logits, labels, math.exp(d))
    for _ in range(iterations):
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - g * (b - a)
            fc = nll(logits, labels, math.exp(c))
        else:
            a, c, fc = c, d, fd
            d = a + g * (b - a)
            fd = nll(logits, labels, math.exp(d))
    return math.exp((a + b) / 2)
