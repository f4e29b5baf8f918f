"""The colour-only baseline of ``make bench-perception``: a lookup from one pixel's colour to a class."""

from __future__ import annotations

import numpy as np

from egoagent.perception.learned.colour_only import ColourOnly, colour_bins


def _frame(colours: list[tuple[int, int, int]], labels: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """A 4 x 4 frame made of one row per colour, labelled with the row's class."""
    rgb = np.zeros((len(colours), 4, 3), np.uint8)
    lab = np.zeros((len(colours), 4), np.uint8)
    for r, (c, k) in enumerate(zip(colours, labels, strict=True)):
        rgb[r] = c
        lab[r] = k
    return rgb, lab


def test_a_colour_that_names_its_class_is_read_back() -> None:
    model = ColourOnly()
    model.fit(*_frame([(200, 30, 30), (30, 200, 30), (30, 30, 200)], [7, 8, 9]))
    rgb, lab = _frame([(30, 30, 200), (200, 30, 30), (30, 200, 30)], [9, 7, 8])
    assert (model.predict(rgb) == lab).all()


def test_a_shared_colour_goes_to_its_more_frequent_class_and_an_unseen_one_to_the_commonest() -> None:
    model = ColourOnly()
    # red is an apple (7) in two rows and a tomato (8) in one; blue is only ever the floor (1), in three rows
    model.fit(*_frame([(200, 30, 30)] * 3 + [(30, 30, 200)] * 3, [7, 7, 8, 1, 1, 1]))
    pred = model.predict(_frame([(200, 30, 30), (0, 250, 0)], [0, 0])[0])
    assert (pred[0] == 7).all()  # a tomato of the same red is read as an apple: colour alone cannot tell them
    assert (pred[1] == 1).all()  # a colour never seen: the commonest class


def test_colours_within_one_bin_are_one_colour() -> None:
    a = np.array([[[192, 32, 32]]], np.uint8)
    assert colour_bins(a) == colour_bins(a + 3)
    assert colour_bins(a) != colour_bins(a + 8)
