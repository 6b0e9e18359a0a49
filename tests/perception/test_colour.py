"""The estimator's colour arithmetic: L1 distances on colour planes, lit templates, shifted
windows, and the sample statistics, each against the plain numpy it stands for."""

import numpy as np
import pytest

from perception import colour


def test_distance_is_the_l1_over_rgb_saturated_at_255():
    rng = np.random.default_rng(0)
    first, second = (rng.integers(0, 256, (40, 50, 3), dtype=np.uint8) for _ in range(2))
    expected = np.minimum(np.abs(first.astype(int) - second).sum(-1), 255)
    planes = [tuple(np.ascontiguousarray(image[..., k]) for k in range(3)) for image in (first, second)]
    assert np.array_equal(colour.distance(*planes), expected)


def test_lit_planes_scale_each_channel_rounded_and_saturated():
    appearance = np.array([[[100, 200, 250], [10, 0, 255]]], np.uint8)
    red, green, blue = colour.lit_planes(appearance, np.array([1.25, 0.5, 1.1]))
    assert red.tolist() == [[125, 12]] and green.tolist() == [[100, 0]] and blue.tolist() == [[255, 255]]


def test_window_repeats_the_edge_where_a_shift_leaves_the_array():
    array = np.arange(12, dtype=np.uint8).reshape(3, 4)
    window = colour.window(array, (0, 3, 0, 4), (-1, 2))
    assert window.tolist() == [[2, 3, 3, 3], [2, 3, 3, 3], [6, 7, 7, 7]]


@pytest.mark.parametrize("count", [1, 2, 7, 300, 301])
def test_median_is_numpys_median_over_the_first_axis(count):
    values = np.random.default_rng(count).random((count, 3)).astype(np.float32)
    assert np.array_equal(colour.median(values), np.median(values, axis=0))
    assert colour.median(values[:, 0]) == np.median(values[:, 0])


@pytest.mark.parametrize("count, at_most", [(1, 16), (5, 16), (16, 16), (1000, 16), (601, 160)])
def test_evenly_spaced_runs_from_the_first_to_the_last_item(count, at_most):
    picks = colour.evenly_spaced(count, at_most)
    assert len(picks) == min(count, at_most) and picks[0] == 0 and picks[-1] == count - 1
    steps = np.diff(picks)
    assert np.all(steps >= 1) and (len(steps) == 0 or steps.max() - steps.min() <= 1)


def test_pairwise_l1_is_every_pair_of_colours_distance():
    colours = np.random.default_rng(3).integers(0, 256, (30, 3), dtype=np.uint8)
    expected = np.abs(colours[:, None].astype(int) - colours[None]).sum(-1)
    assert np.array_equal(colour.pairwise_l1(colours), expected)
