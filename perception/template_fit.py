"""Bringing a template onto the frame, from the pixels only its object covers: the scene's light
and each object's (a gain per channel, image / template), the shift of up to the margin that best
lines up its texture, and its tolerance (how far its own pixels stay from it). The hierarchy
estimator's step 2 (perception.hierarchy); distances are L1 over RGB in grey levels.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import cv2
import numpy as np

from perception import colour

if TYPE_CHECKING:  # the estimator's types; it imports this module
    from perception.hierarchy import HierarchyParams, ObjectView


@dataclass(frozen=True)
class TemplateFit:
    """How one template is brought onto the frame: shifted by ``shift_yx`` [px] (the template's
    pixel (y + dy, x + dx) is compared with the frame's (y, x)), lit by ``gain`` (per channel),
    and matched up to ``tolerance`` (the patch-mean L1 distance its own pixels stay within;
    ``tolerance_measured`` False when too few of them did, and a default stands)."""

    shift_yx: tuple[int, int]
    gain: np.ndarray
    tolerance: float
    tolerance_measured: bool = True


def own_samples(view: ObjectView, other_mask: np.ndarray | None,
                max_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and column indices of up to ``max_samples`` pixels only this object covers (all of its
    region when ``other_mask`` is None), on a grid."""
    # mask > other is mask and not other, over the whole frame before the stride: a contiguous
    # pass is faster than a strided one.
    own_every_other = view.mask[::2, ::2] if other_mask is None else (view.mask > other_mask)[::2, ::2]
    stride = 2
    own = own_every_other
    while np.count_nonzero(own) > max_samples and stride < 64:
        stride *= 2
        own = own_every_other[::stride // 2, ::stride // 2]
    ys, xs = np.nonzero(own)
    return ys * stride, xs * stride


def beyond_palette(own: tuple[np.ndarray, np.ndarray], image: np.ndarray, palette: np.ndarray,
                   params: HierarchyParams) -> tuple[np.ndarray, np.ndarray]:
    """The samples (rows, columns) farther than ``palette_tolerance`` from every colour of the
    palette (the surroundings', perception.surroundings, or those of them covering_colours finds).
    Of an object's own samples: a third body that crosses its own pixels and reaches beyond the
    pair is not that object, and a dark sheet under a grey bar takes almost any gain at the bar's
    pixels. With fewer than ``min_gain_samples`` left, the object is lit and matched as one too
    hidden to measure its own (so is an object of the table's colour: its pixels cannot be told
    from the table's). Of its outline's: a bar across the outline says nothing of where it is."""
    ys, xs = own
    if len(palette) == 0 or ys.size == 0:
        return own
    keep = colour.l1_between(image[ys, xs].astype(np.float32), palette).min(axis=1) > params.palette_tolerance
    return ys[keep], xs[keep]


def nearer_template_than_palette(own: tuple[np.ndarray, np.ndarray], own_means: np.ndarray, view: ObjectView,
                                 gain: np.ndarray, palette: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """The samples (rows, columns) nearer the template lit by ``gain`` than every colour of the
    palette, by ``margin`` [grey levels, L1]: a sample's colour is the frame's mean over its 3x3
    patch (``own_means``: colour.patch_means of the frame at ``own``; a ninth of the noise's
    variance), the template's its own pixel's (it has no noise).

    Of an object's own samples, once those beyond_palette keeps have given a first light: a sheet
    whose colour lies near palette_tolerance of a bar's, either side, keeps beyond it only the
    samples its noise carried away from the bar, and a light read off them is off by as much (2 %
    in red and in blue for a mauve sheet 30 grey levels from a grey bar). Halfway between the two
    colours, the line lies too far from either for the noise to carry a sample across. A sheet
    of a palette colour keeps none, as beyond_palette keeps none of it."""
    ys, xs = own
    if len(palette) == 0 or ys.size == 0:
        return own
    expected = view.appearance[ys, xs] * gain.astype(np.float32)
    keep = colour.l1_between(own_means, palette).min(axis=1) > colour.l1(own_means - expected) + margin
    return ys[keep], xs[keep]


# A channel of a template darker than this gives no ratio worth reading (sensor noise of a few
# grey levels is tens of percent of it) [grey level].
DARKEST_RATIO_LEVEL = 16.0


def _gain_sample_colours(image: np.ndarray, view: ObjectView,
                        own: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Image and template colours (float32, Nx3) at the object's own samples (rows, columns),
    skipping pixels whose template is too dark in every channel for a stable ratio."""
    ys, xs = own
    seen = image[ys, xs].astype(np.float32)
    expected = view.appearance[ys, xs].astype(np.float32)
    bright = (expected >= DARKEST_RATIO_LEVEL).any(axis=1)
    return seen[bright], expected[bright]


def _ratios(seen: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """seen / expected per channel (Nx3), NaN where the template is too dark to say."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(expected >= DARKEST_RATIO_LEVEL, seen / expected, np.nan)


def _channel_medians(ratios: np.ndarray, fallback: np.ndarray | None = None) -> np.ndarray:
    """Per-channel median of the ratios (Nx3, each row with a channel that is not NaN); a
    channel with none takes the fallback's or, without one, the mean of the others (a light of
    no colour where nothing says)."""
    # One sort of all three channels, NaN last: each channel's median lies between its
    # (n - 1) // 2-th and n // 2-th values, the same one when n is odd (x + x halved is x).
    ordered = np.sort(ratios, axis=0)
    counts = np.count_nonzero(~np.isnan(ratios), axis=0)
    gain = np.full(3, np.nan, np.float32)
    if counts.any():
        channels = np.arange(3)
        middle = (ordered[(counts - 1) // 2, channels] + ordered[counts // 2, channels]) * ordered.dtype.type(0.5)
        gain[counts > 0] = middle[counts > 0]
    missing = np.isnan(gain)
    gain[missing] = fallback[missing] if fallback is not None else gain[~missing].mean()
    return gain


def light_gains(image: np.ndarray, views: tuple[tuple[ObjectView, tuple[np.ndarray, np.ndarray]], ...],
                params: HierarchyParams) -> tuple[np.ndarray, np.ndarray]:
    """Per-channel light gain (image / template) of each object's template; ``views``: each
    object's view and its own samples (own_samples).

    Read where only that object's region is, where the camera sees the object itself or a third
    object. A third object can cover most of such a region, so a median would follow it; instead
    one scene light is chosen first, the candidate gain (from single pixels of both objects, and
    no change at all) under which the largest shares of the two objects' pixels, summed, match
    their templates (each object weighs as one, however many pixels it shows), refined to
    the median ratio of the pixels it explains. Each object's gain is then the median ratio
    over its own pixels that match under the scene light, which allows for its own shading. An
    object with too few matching pixels keeps the scene light. A ratio is read only in channels
    where the template is not too dark (DARKEST_RATIO_LEVEL): a blue sheet says nothing of the
    light's red, which then is the scene's (or, for the scene, the mean of its other channels).
    """
    samples = [_gain_sample_colours(image, view, own) for view, own in views]
    seen = np.concatenate([s for s, _ in samples])
    expected = np.concatenate([e for _, e in samples])
    if len(seen) < params.min_gain_samples:
        return np.ones(3), np.ones(3)
    ratios = _ratios(seen, expected)
    picks = colour.evenly_spaced(len(seen), params.gain_candidates)
    picked = ratios[picks]
    if np.isnan(picked).any():  # a dark channel: the pixel's other channels' mean ratio stands for it
        picked = np.where(np.isnan(picked), np.nanmean(picked, axis=1, keepdims=True), picked)
    candidates = np.clip(np.vstack([np.ones(3), picked]), *params.gain_limits)
    explained_by = _residuals_under(candidates, seen, expected) <= params.gain_inlier_tolerance
    # Each object's samples weigh as one: a bar that covers most of the larger object's own
    # pixels, reaching no farther than the pair, must not outvote the smaller one, seen whole.
    shares = sum(np.count_nonzero(part, axis=1) / max(part.shape[1], 1)
                 for part in np.split(explained_by, [len(samples[0][0])], axis=1))
    chosen = int(np.argmax(shares))
    best, explained = candidates[chosen], explained_by[chosen]
    # The candidate is one noisy pixel's ratio (a few percent off); the light is the median ratio
    # of every pixel it explains — what an object too hidden to measure its own is lit by.
    scene_gain = best if np.count_nonzero(explained) < params.min_gain_samples else \
        np.clip(_channel_medians(ratios[explained]), *params.gain_limits)
    gains = []
    for object_seen, object_expected in samples:
        residual = colour.l1(object_seen - scene_gain * object_expected)
        matches = residual <= params.gain_inlier_tolerance
        if np.count_nonzero(matches) < params.min_gain_samples:
            gains.append(scene_gain)
        else:
            ratio = _channel_medians(_ratios(object_seen[matches], object_expected[matches]), scene_gain)
            gains.append(np.clip(ratio, *params.gain_limits))
    return gains[0], gains[1]


def _residuals_under(gains: np.ndarray, seen: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """The L1 residual |seen - gain * expected| of N pixels (seen, expected: Nx3) under each of K
    gains (Kx3), KxN: summed channel by channel over contiguous rows, a third of the time of
    the KxNx3 array's."""
    seen_by_channel, expected_by_channel = np.ascontiguousarray(seen.T), np.ascontiguousarray(expected.T)
    total = np.zeros((len(gains), len(seen)), np.result_type(gains, seen))
    for channel in range(3):
        total += np.abs(seen_by_channel[channel][None] - gains[:, channel, None] * expected_by_channel[channel][None])
    return total


def edge_samples(view: ObjectView, other_mask: np.ndarray | None, margin_px: int,
                 max_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of up to ``max_samples`` pixels within ``margin_px`` of the region's
    outline, either side of it, evenly spaced in raster order — every pixel counts, for a grid
    of stride 2 cannot tell an outline from one a pixel off — but none within ``margin_px`` of
    the other's region: where the two meet, either object may show."""
    left, top, box_width, box_height = cv2.boundingRect(view.mask.view(np.uint8))
    if box_width == 0:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    # The region's box grown by twice the margin: the band's pixels, and the zeros its erosion needs.
    height, width = view.mask.shape
    y0, x0 = max(top - 2 * margin_px, 0), max(left - 2 * margin_px, 0)
    y1, x1 = min(top + box_height + 2 * margin_px, height), min(left + box_width + 2 * margin_px, width)
    square = np.ones((2 * margin_px + 1, 2 * margin_px + 1), np.uint8)
    band = cv2.morphologyEx(view.mask[y0:y1, x0:x1].view(np.uint8), cv2.MORPH_GRADIENT, square)  # 0/1
    if other_mask is not None:
        band = cv2.subtract(band, cv2.dilate(other_mask[y0:y1, x0:x1].view(np.uint8), square,
                                             borderType=cv2.BORDER_REPLICATE))
    # OpenCV lists a mask's pixels in raster order at a twentieth of np.nonzero's time.
    points_xy = cv2.findNonZero(band)
    if points_xy is None:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    points_xy = points_xy.reshape(-1, 2)  # Nx1x2 or Nx2, as the OpenCV version has it
    picked = points_xy[colour.evenly_spaced(len(points_xy), max_samples)]
    return picked[:, 1].astype(np.intp) + y0, picked[:, 0].astype(np.intp) + x0


def mask_around(mask: np.ndarray, points: tuple[np.ndarray, np.ndarray], radius_px: int) -> np.ndarray:
    """The HxW bool mask over each point's (2r+1)² square (rows, columns; its edge rows and
    columns repeated beyond the frame): (2r+1)²xN bool, ``.all(axis=0)`` for the points whose
    square lies inside it, ``.any(axis=0)`` for those whose square touches it."""
    ys, xs = points
    height, width = mask.shape
    square = shifts_nearest_first(radius_px)
    rows = np.clip(ys[None] + square[:, :1], 0, height - 1)
    cols = np.clip(xs[None] + square[:, 1:], 0, width - 1)
    return np.take(mask.reshape(-1), rows * width + cols)


def covering_colours(image: np.ndarray, view: ObjectView, own: tuple[np.ndarray, np.ndarray], palette: np.ndarray,
                     params: HierarchyParams) -> np.ndarray:
    """The palette's colours (Kx3) that lie over the object: nearest, within palette_tolerance, to
    at least palette_share of its own samples (own_samples, before beyond_palette) farther than
    boundary_margin_px inside its region. A bar across a sheet shows there; the table does not."""
    ys, xs = own
    if len(palette) == 0 or ys.size == 0:
        return palette[:0]
    inner = mask_around(view.mask, own, params.boundary_margin_px).all(axis=0)
    distances = colour.l1_between(image[ys[inner], xs[inner]].astype(np.float32), palette)
    explained = distances.min(axis=1) <= params.palette_tolerance
    counts = np.bincount(distances.argmin(axis=1)[explained], minlength=len(palette))
    return palette[counts >= max(1.0, params.palette_share * np.count_nonzero(inner))]


def outline_samples(image: np.ndarray, view: ObjectView, other_mask: np.ndarray, own: tuple[np.ndarray, np.ndarray],
                    palette: np.ndarray, params: HierarchyParams) -> tuple[np.ndarray, np.ndarray]:
    """The pixels along the object's outline that say where it is (rows, columns): edge_samples
    but those of a colour that lies over the object (covering_colours; ``own``: its own samples
    before beyond_palette). Uncovered, a bar's pixels match the palette; covered, not the
    template: a bar across the outline would pull the region off it."""
    edge = edge_samples(view, other_mask, params.boundary_margin_px, params.max_edge_samples)
    return beyond_palette(edge, image, covering_colours(image, view, own, palette, params), params)


def fit_template(image: np.ndarray, view: ObjectView, own: tuple[np.ndarray, np.ndarray], gain: np.ndarray,
                 params: HierarchyParams, edge: tuple[np.ndarray, np.ndarray] | None = None,
                 palette: np.ndarray | None = None) -> TemplateFit:
    """Shift, gain and tolerance of ``view``'s template from the pixels only it covers (``own``:
    their rows and columns, own_samples) and those along its outline (``edge``, edge_samples).

    The shift is the one of the (2m+1)² shifts, m = boundary_margin_px, whose truncated L1
    cost over those pixels is least (no shift unless one is better by ``shift_gain`` grey
    levels a pixel). A pixel the shifted region covers costs its distance to the lit template;
    one it leaves uncovered, its distance to the nearest colour seen around the pair
    (``palette``, perception.surroundings: the table, a bar; without one, the truncation). So
    a plain sheet is aligned by its outline — a region and its print come from one projection
    and are off together — and a region moved over the table pays for the table it claims.
    The tolerance is ``tolerance_factor`` times the median residual over the own pixels, at
    least ``min_match_tolerance``. With fewer than ``min_gain_samples`` own pixels (an object
    inside the other's region), its whole region stands for them (the other object shows over
    part of it, which no shift explains) and the tolerance is ``match_tolerance``, not measured
    (borrow_tolerance may replace it).
    """
    ys, xs = own
    alone = ys.size >= params.min_gain_samples
    if not alone:  # inside the other's region: its whole region, where it shows in part
        ys, xs = own_samples(view, None, params.max_gain_samples)
    height, width = view.mask.shape
    own_count = ys.size
    if edge is not None:
        ys, xs = np.concatenate([ys, edge[0]]), np.concatenate([xs, edge[1]])
    seen = image[ys, xs].astype(np.float32)
    truncation = 2.0 * params.gain_inlier_tolerance
    margin = params.boundary_margin_px
    shifts = shifts_nearest_first(margin)
    rows = np.clip(ys[None] + shifts[:, :1], 0, height - 1)
    cols = np.clip(xs[None] + shifts[:, 1:], 0, width - 1)
    # One gather from the flattened template: twice as fast as indexing it by rows and columns.
    flat = rows * width + cols
    expected = np.take(view.appearance.reshape(-1, 3), flat, axis=0).astype(np.float32)
    residuals = colour.l1(seen[None] - gain * expected)
    on = np.take(view.mask.reshape(-1), flat)
    off = np.full(len(seen), truncation, np.float32) if palette is None or len(palette) == 0 else \
        np.minimum(colour.l1_between(seen, palette).min(axis=1), truncation)
    costs = np.where(on, np.minimum(residuals, truncation), off[None]).mean(axis=1).tolist()
    # Shifts nearest zero come first; a farther one must be better by shift_gain to be taken.
    best = 0
    for index in range(1, len(costs)):
        if costs[index] < costs[best] - params.shift_gain:
            best = index
    best_shift = (int(shifts[best, 0]), int(shifts[best, 1]))
    best_residual = residuals[best, :own_count]
    inliers = best_residual[best_residual <= params.gain_inlier_tolerance]
    if not alone or inliers.size < params.min_gain_samples:
        return TemplateFit(best_shift, gain, params.match_tolerance, tolerance_measured=False)
    tolerance = max(params.min_match_tolerance, params.tolerance_factor * float(colour.median(inliers)))
    return TemplateFit(best_shift, gain, tolerance)


@functools.cache
def shifts_nearest_first(margin_px: int) -> np.ndarray:
    """The (2m+1)² shifts (dy, dx) up to ``margin_px`` each way, nearest zero first by |dy| + |dx|
    (a stable sort keeps row-major order among equals), as a read-only (2m+1)²x2 int array:
    computed once per margin, as the same few are asked for at every estimate."""
    shifts = np.array(sorted(((dy, dx) for dy in range(-margin_px, margin_px + 1)
                              for dx in range(-margin_px, margin_px + 1)),
                             key=lambda shift: abs(shift[0]) + abs(shift[1])))
    shifts.flags.writeable = False
    return shifts


def borrow_tolerance(fit: TemplateFit, other: TemplateFit, params: HierarchyParams) -> TemplateFit:
    """``fit`` matched up to ``borrowed_tolerance`` times the other template's tolerance when its
    own pixels could not measure one and the other's could: the same camera and light (a margin
    for what differs between the two: print, rendering), where match_tolerance would let a pale
    third body pass for a hidden sheet. Otherwise ``fit`` as it is."""
    if fit.tolerance_measured or not other.tolerance_measured or params.borrowed_tolerance <= 0.0:
        return fit
    return replace(fit, tolerance=max(params.min_match_tolerance, params.borrowed_tolerance * other.tolerance))
