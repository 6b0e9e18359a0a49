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


def test_patch_means_are_each_points_3x3_mean_with_the_edge_repeated():
    image = np.random.default_rng(3).integers(0, 256, (7, 9, 3), dtype=np.uint8)
    ys, xs = np.array([0, 0, 6, 3, 6]), np.array([0, 8, 0, 4, 8])  # corners, an inner point, a corner
    padded = np.pad(image.astype(np.float64), ((1, 1), (1, 1), (0, 0)), mode="edge")
    expected = np.array([padded[y:y + 3, x:x + 3].reshape(-1, 3).mean(axis=0) for y, x in zip(ys, xs)])
    means = colour.patch_means(image, (ys, xs))
    assert means.dtype == np.float32 and means.shape == (5, 3)
    np.testing.assert_allclose(means, expected, rtol=0, atol=1e-4)


def test_l1_between_is_each_colours_distance_to_each_other():
    first = np.array([[0, 0, 0], [10, 20, 30]], np.float32)
    second = np.array([[1, 2, 3], [10, 20, 30], [255, 0, 0]], np.float32)
    np.testing.assert_array_equal(colour.l1_between(first, second), [[6, 60, 255], [54, 0, 295]])
