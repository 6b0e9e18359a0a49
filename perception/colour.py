"""Colour arithmetic the hierarchy estimator is built from: L1 distances over RGB in grey levels
(the paper's Manhattan distance), on whole images as colour planes and on samples of pixels.

Images are HxWx3 uint8 RGB; a template is lit by a per-channel gain (image / template) and read
through a window that may be shifted against the frame. Everything is numpy and OpenCV.
"""

from __future__ import annotations

import cv2
import numpy as np

# An HxWx3 uint8 image as its three HxW uint8 colour planes (R, G, B): OpenCV's per-plane
# arithmetic is several times faster than its interleaved one here.
Planes = tuple[np.ndarray, ...]


def window(array: np.ndarray, box: tuple[int, int, int, int], shift_yx: tuple[int, int]) -> np.ndarray:
    """array[y0 + dy : y1 + dy, x0 + dx : x1 + dx], edge pixels repeated where that leaves the array."""
    y0, y1, x0, x1 = box
    dy, dx = shift_yx
    height, width = array.shape[:2]
    top, bottom = max(y0 + dy, 0), min(y1 + dy, height)
    left, right = max(x0 + dx, 0), min(x1 + dx, width)
    window = array[top:bottom, left:right]
    pads = (top - (y0 + dy), (y1 + dy) - bottom, left - (x0 + dx), (x1 + dx) - right)
    if any(pads):
        window = cv2.copyMakeBorder(window, *pads, cv2.BORDER_REPLICATE)
    return window


def planes(image: np.ndarray) -> Planes:
    """An HxWx3 image's colour planes: cv2.split of a contiguous copy (a crop of a frame splits
    at half the speed of the same pixels copied out first; a fifth faster than extracting each)."""
    return tuple(cv2.split(np.ascontiguousarray(image)))


def lit_planes(appearance: np.ndarray, gain: np.ndarray) -> Planes:
    """The template's colour planes under the scene's light: each channel times its gain, in
    float32, rounded and saturated (cv2.convertScaleAbs: faster than a table per plane, and
    OpenCV's three-channel table is slower still)."""
    lit = planes(appearance)
    if (np.abs(gain - 1.0) <= 1e-5).all():  # no change of light: the template as it is
        return lit
    for plane, channel_gain in zip(lit, gain):  # in place: the planes are this function's own copies
        cv2.convertScaleAbs(plane, dst=plane, alpha=float(channel_gain))
    return lit


def distance(first: Planes, second: Planes) -> np.ndarray:
    """L1 distance over RGB of two images given as colour planes, pixel by pixel, saturated at
    255 (uint8). Saturating each sum is saturating the total: the terms are non-negative."""
    red, green, blue = (cv2.absdiff(one, other) for one, other in zip(first, second))
    return cv2.add(cv2.add(red, green), blue)


def l1(difference: np.ndarray) -> np.ndarray:
    """L1 norm over the last axis, of length 3 (unrolled: numpy reduces short axes slowly)."""
    return np.abs(difference[..., 0]) + np.abs(difference[..., 1]) + np.abs(difference[..., 2])


def l1_between(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Each of N colours' (float32, Nx3) L1 distance to each of K others (Kx3): NxK."""
    return l1(first[:, None, :] - second[None])


# (dy, dx) of a 3x3 patch's nine pixels, read-only: rows, then columns.
_PATCH_OFFSETS = np.mgrid[-1:2, -1:2].reshape(2, -1)
_PATCH_OFFSETS.flags.writeable = False


def patch_means(image: np.ndarray, points: tuple[np.ndarray, np.ndarray]) -> np.ndarray:
    """The mean colour (float32, Nx3) over each point's 3x3 patch (rows, columns), the image's
    edge rows and columns repeated beyond it: one gather of the nine pixels of every patch (the
    sums are whole numbers, exact in float32 in any order)."""
    ys, xs = points
    height, width = image.shape[:2]
    rows = np.clip(ys[None] + _PATCH_OFFSETS[0][:, None], 0, height - 1)
    cols = np.clip(xs[None] + _PATCH_OFFSETS[1][:, None], 0, width - 1)
    total = np.take(image.reshape(-1, 3), rows * width + cols, axis=0).sum(axis=0, dtype=np.float32)
    return total / np.float32(9.0)


def pairwise_l1(colours: np.ndarray) -> np.ndarray:
    """The NxN L1 distances between N uint8 RGB colours (int16), channel by channel: several
    times faster than over a trailing axis of 3."""
    planes = colours.astype(np.int16).T
    total = np.zeros((len(colours), len(colours)), np.int16)
    for plane in planes:
        total += np.abs(plane[:, None] - plane[None])
    return total


def median(values: np.ndarray) -> np.ndarray:
    """np.median(values, axis=0), N >= 1 values (N or Nx3), by one sort: a third of its cost or
    less on the few hundred samples read here."""
    ordered = np.sort(values, axis=0)
    middle = len(ordered) // 2
    if len(ordered) % 2:
        return ordered[middle]
    return (ordered[middle - 1] + ordered[middle]) * ordered.dtype.type(0.5)


def evenly_spaced(count: int, at_most: int) -> np.ndarray:
    """Up to ``at_most`` indices into ``count`` items, evenly spaced from the first to the last:
    floor(i (count - 1) / (k - 1)) for k of them, in integers (np.linspace rounds in floats)."""
    taken = min(count, at_most)
    if taken <= 1:
        return np.zeros(taken, np.int64)
    return np.arange(taken) * (count - 1) // (taken - 1)
