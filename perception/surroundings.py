"""What surrounds a pair of regions: the few colours seen in a ring just beyond both, those of a
third body (an arm reaching across the pair shows beyond it too) and of the table. A pixel they
explain as well as the nearer template votes for neither (perception.hierarchy, step 4).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import cv2
import numpy as np

from perception import colour

if TYPE_CHECKING:  # the estimator's parameters; it imports this module
    from perception.hierarchy import HierarchyParams


def palette(image: np.ndarray, union_mask: np.ndarray, occluder_mask: np.ndarray | None,
            params: HierarchyParams) -> np.ndarray:
    """Up to ``palette_size`` colours (float32, Kx3) that show in a ring outside both regions,
    ``surroundings_px`` (first, last) beyond them: the table, and whatever third body reaches
    across the pair and beyond it — but the occluder's pixels, which match neither anyway (a
    white hand beside them must not make a white egg's pixels a third body's). Each colour
    stands for at least ``palette_share`` of the ring's samples within ``palette_tolerance`` of
    it: the most common first, each the median of the samples near it, which it then explains."""
    first_px, last_px = params.surroundings_px
    left, top, box_width, box_height = cv2.boundingRect(union_mask.view(np.uint8))
    height, width = union_mask.shape
    y0, y1 = max(top - last_px, 0), min(top + box_height + last_px, height)
    x0, x1 = max(left - last_px, 0), min(left + box_width + last_px, width)
    # On every other pixel: the ring is a sample, and a quarter of the pixels dilate 4x faster.
    union = np.ascontiguousarray(union_mask[y0:y1:2, x0:x1:2]).view(np.uint8)
    within_first = cv2.dilate(union, np.ones((first_px + 1, first_px + 1), np.uint8))
    ring = cv2.dilate(union, np.ones((last_px + 1, last_px + 1), np.uint8)) > within_first
    if occluder_mask is not None:
        ring &= ~occluder_mask[y0:y1:2, x0:x1:2]
    ring_indices = np.flatnonzero(ring)
    if ring_indices.size < params.min_gain_samples:
        return np.zeros((0, 3), np.float32)
    picks = colour.evenly_spaced(ring_indices.size, params.palette_samples)
    ys, xs = np.divmod(ring_indices[picks], ring.shape[1])
    samples = image[y0 + 2 * ys, x0 + 2 * xs]
    colours = samples.astype(np.float32)
    needed = params.palette_share * len(colours)
    alike = colour.pairwise_l1(samples) <= params.palette_tolerance
    palette: list[np.ndarray] = []
    while len(palette) < params.palette_size and len(colours) >= max(needed, 1):
        support = np.count_nonzero(alike, axis=1)
        best = int(np.argmax(support))
        if support[best] < needed:
            break
        centre = colour.median(colours[alike[best]])
        palette.append(centre)
        unexplained = colour.l1(colours - centre) > params.palette_tolerance
        colours, alike = colours[unexplained], alike[np.ix_(unexplained, unexplained)]
    return np.array(palette, np.float32).reshape(-1, 3)


def palette_distance(pixels: colour.Planes, palette: np.ndarray) -> np.ndarray | None:
    """Each pixel's L1 distance to the nearest palette colour (uint8, saturated), or None."""
    if len(palette) == 0:
        return None
    nearest = None
    for rgb in np.clip(np.rint(palette), 0, 255):
        red, green, blue = (cv2.absdiff(plane, float(value)) for plane, value in zip(pixels, rgb))  # type: ignore[call-overload]
        distance = cv2.add(cv2.add(red, green), blue)
        nearest = distance if nearest is None else cv2.min(nearest, distance)
    return nearest
