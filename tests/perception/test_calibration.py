"""Calibration of the network's class scores: the expected calibration error and the fitted temperature."""

from __future__ import annotations

import numpy as np
import pytest

from egoagent.perception.learned.calibration import expected_calibration_error, fit_temperature, nll


def _pixels(n: int, scale: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Logits over 5 classes whose softmax at temperature ``scale`` is the true distribution the labels are drawn
    from: at scale 1 they are calibrated, above it overconfident by that factor."""
    rng = np.random.default_rng(seed)
    true_logits = rng.normal(0.0, 2.0, (n, 5))
    p = np.exp(true_logits - true_logits.max(1, keepdims=True))
    p /= p.sum(1, keepdims=True)
    labels = np.array([rng.choice(5, p=row) for row in p])
    return true_logits * scale, labels


def test_calibrated_scores_have_a_small_error_and_a_temperature_of_one() -> None:
    logits, labels = _pixels(20000, 1.0)
    assert expected_calibration_error(logits, labels) < 0.02
    assert fit_temperature(logits, labels) == pytest.approx(1.0, abs=0.08)


def test_overconfident_scores_are_found_and_cooled() -> None:
    logits, labels = _pixels(20000, 3.0)
    before = expected_calibration_error(logits, labels)
    t = fit_temperature(logits, labels)
    assert before > 0.1
    assert t == pytest.approx(3.0, rel=0.1)
    assert expected_calibration_error(logits, labels, t) < 0.02
    assert nll(logits, labels, t) < nll(logits, labels, 1.0)
