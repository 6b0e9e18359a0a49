"""What surrounds a pair of regions: the few colours seen in a ring just beyond both, those of a
third body (an arm reaching across the pair shows beyond it too) and of the table; and those
seen over either object's own pixels that its template does not explain (a bar lying within the
pair, which the ring does not see). A pixel they explain as well as the nearer template votes
for neither (perception.hierarchy, step 4).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import cv2
import numpy as np

from perception import colour, template_fit

if TYPE_CHECKING:  # the estimator's types; it imports this module
    from perception.hierarchy import HierarchyParams, ObjectView
    from perception.template_fit import TemplateFit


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
    alike = colour.pairwise_l1(samples) <= params.palette_tolerance
    return _dominant_colours(samples.astype(np.float32), alike, params.palette_share * len(samples), params)


def over_own_pixels(view: ObjectView, other: ObjectView, own: tuple[np.ndarray, np.ndarray], own_means: np.ndarray,
                    fit: TemplateFit, other_fit: TemplateFit, known: np.ndarray, occluder_mask: np.ndarray | None,
                    params: HierarchyParams) -> np.ndarray:
    """Up to ``palette_size`` colours (float32, Kx3) of a third body lying over the object's own
    pixels, where its fitted template does not explain them: a bar across the pair that reaches
    no farther than it, which the ring does not see. ``own``: the object's own samples
    (template_fit.own_samples), ``own_means``: the frame's 3x3 mean colours there
    (colour.patch_means); ``fit``, ``other_fit``: the two templates' shifts, gains and
    tolerances; ``known``: the palette (a colour it explains is not new); ``occluder_mask``: the
    robot's own pixels, left out as the ring leaves them out.

    Read at the own samples whose 3x3 mean colour lies beyond the fit's tolerance from the lit
    template's 3x3 mean and farther than palette_tolerance from every known colour, farther than
    boundary_margin_px inside the region and than twice it from the other's (a region drawn a
    pixel or two off puts the other object's pixels there). Each colour stands for at least
    palette_share of the own samples, as the ring's do, and as many as a side needs votes
    (min_side_votes_px; a sample stands for a few pixels of its grid); none lies within twice
    vote_margin of a colour either lit template shows (a region drawn too small leaves its
    object's pixels among the other's own, and they must still vote for it).
    """
    expected = colour.patch_means(view.appearance, _shifted_points(own, fit.shift_yx, view.mask.shape))
    unexplained = colour.l1(own_means - expected * fit.gain.astype(np.float32)) > fit.tolerance
    if len(known):
        unexplained &= colour.l1_between(own_means, known).min(axis=1) > params.palette_tolerance
    needed = max(params.min_side_votes_px, params.palette_share * own[0].size)
    if np.count_nonzero(unexplained) < needed:  # most estimates: nothing over the own pixels
        return np.zeros((0, 3), np.float32)
    margin = params.boundary_margin_px
    candidates = (own[0][unexplained], own[1][unexplained])
    inside = template_fit.mask_around(view.mask, candidates, margin).all(axis=0) & \
        ~template_fit.mask_around(other.mask, candidates, 2 * margin).any(axis=0)
    if occluder_mask is not None:
        inside &= ~occluder_mask[candidates]
    unexplained[unexplained] = inside
    colours = own_means[unexplained]
    alike = colour.l1_between(colours, colours) <= params.palette_tolerance
    found = _dominant_colours(colours, alike, needed, params)
    if len(found) == 0:
        return found
    shown = np.vstack([_lit_template_colours(view, fit, params), _lit_template_colours(other, other_fit, params)])
    return found[colour.l1_between(found, shown).min(axis=1) > 2 * params.vote_margin]


def _shifted_points(points: tuple[np.ndarray, np.ndarray], shift_yx: tuple[int, int],
                    shape_hw: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """The points (rows, columns) moved by the shift, clipped to the frame."""
    (ys, xs), (dy, dx) = points, shift_yx
    return np.clip(ys + dy, 0, shape_hw[0] - 1), np.clip(xs + dx, 0, shape_hw[1] - 1)


def _lit_template_colours(view: ObjectView, fit: TemplateFit, params: HierarchyParams) -> np.ndarray:
    """The template's colours (float32, Nx3) on a grid over its whole region, lit by its gain."""
    ys, xs = template_fit.own_samples(view, None, params.max_gain_samples)
    return view.appearance[ys, xs] * fit.gain.astype(np.float32)


def _dominant_colours(colours: np.ndarray, alike: np.ndarray, needed: float, params: HierarchyParams) -> np.ndarray:
    """Up to ``palette_size`` colours (float32, Kx3) that each stand for at least ``needed`` of
    the colours (float32, Nx3; ``alike``: NxN, which lie within palette_tolerance of which): the
    most common first, each the median of the colours near it, which it then explains."""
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
