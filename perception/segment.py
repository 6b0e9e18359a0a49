"""The region of a deformable object (the fried egg) by graph cuts (paper, Sec. V-C-2).

A template warped by a pose cannot follow an egg's changing outline, so its region is cut
anew each frame with OpenCV's grabCut, seeded by a trimap around a prior region (last frame's,
moved with the hand): the prior shrunk by ``sure_inset_px`` is sure foreground — it stays
inside the egg whatever the egg did — the prior grown by ``probable_margin_px`` may be either,
and beyond that is background. Given the object's colours from its template, pixels unlike all
of them are cut away afterwards, so a tool sliding under the egg never leaks into its region
(and from there into the next frame's sure foreground).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class SegmentParams:
    """sure_inset_px, probable_margin_px: the trimap's bands [px]; iterations: grabCut's;
    crop_margin_px: the work is confined to the prior's bounding box grown by this [px];
    colour_tolerance: L1 over RGB from the nearest reference colour beyond which a pixel is not
    the object; reference_colours: how many colours summarise a template (k-means)."""

    sure_inset_px: int = 4
    probable_margin_px: int = 8
    iterations: int = 3
    crop_margin_px: int = 24
    colour_tolerance: float = 120.0
    reference_colours: int = 4


def trimap(prior_mask: np.ndarray, params: SegmentParams = SegmentParams()) -> np.ndarray:
    """grabCut's label image (GC_BGD, GC_PR_BGD, GC_PR_FGD, GC_FGD) around a prior region."""
    prior = prior_mask.astype(np.uint8)
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (3, 3))
    labels = np.full(prior.shape, cv2.GC_BGD, np.uint8)
    labels[cv2.dilate(prior, disc, iterations=params.probable_margin_px) > 0] = cv2.GC_PR_BGD
    labels[prior > 0] = cv2.GC_PR_FGD
    labels[cv2.erode(prior, disc, iterations=params.sure_inset_px) > 0] = cv2.GC_FGD
    return labels


def reference_colours(appearance: np.ndarray, mask: np.ndarray,
                      params: SegmentParams = SegmentParams()) -> np.ndarray:
    """The template's colours, summarised as k-means centres (kx3 float32, RGB)."""
    samples = appearance[mask].astype(np.float32)
    if len(samples) == 0:
        raise ValueError("mask is empty: no colours to learn")
    count = min(params.reference_colours, len(samples))
    criteria = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 20, 1.0)
    cv2.setRNGSeed(0)  # k-means seeds from OpenCV's generator: fixed, so results repeat
    _, _, centres = cv2.kmeans(samples, count, None, criteria, 1, cv2.KMEANS_PP_CENTERS)
    return centres


def near_colours(pixels: np.ndarray, colours: np.ndarray, tolerance: float) -> np.ndarray:
    """Which pixels (…x3) lie within ``tolerance`` (L1 over RGB) of some reference colour (kx3)."""
    distance = np.abs(pixels.astype(np.float32)[..., None, :] - colours).sum(-1)
    return distance.min(axis=-1) <= tolerance


def segment_deformable(image: np.ndarray, prior_mask: np.ndarray,
                       params: SegmentParams = SegmentParams(),
                       colours: np.ndarray | None = None,
                       excluded: np.ndarray | None = None) -> np.ndarray:
    """The object's region (HxW bool) in ``image`` (HxWx3 uint8 RGB) near ``prior_mask``;
    ``colours``: the object's reference colours (reference_colours), or None for no gate;
    ``excluded``: HxW bool, pixels known to show something else (the robot), never the object's."""
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"image must be an HxWx3 uint8 array, got {image.dtype} {image.shape}")
    if prior_mask.shape != image.shape[:2] or prior_mask.dtype != bool:
        raise ValueError(f"prior_mask must be a bool array of shape {image.shape[:2]}, got "
                         f"{prior_mask.dtype} {prior_mask.shape}")
    rows, cols = np.nonzero(prior_mask)
    if rows.size == 0:
        raise ValueError("prior_mask is empty: graph cuts need a region to start from")
    margin = params.crop_margin_px + params.probable_margin_px
    top, left = max(rows.min() - margin, 0), max(cols.min() - margin, 0)
    bottom, right = min(rows.max() + margin + 1, image.shape[0]), min(cols.max() + margin + 1, image.shape[1])
    labels = trimap(prior_mask[top:bottom, left:right], params)
    if excluded is not None:
        labels[excluded[top:bottom, left:right]] = cv2.GC_BGD
    if not np.any(labels == cv2.GC_BGD):  # the crop met the image's edge all round
        labels[[0, -1], :] = cv2.GC_BGD
    if not np.any((labels == cv2.GC_FGD) | (labels == cv2.GC_PR_FGD)):
        # Nothing of the prior is left to model the object by (the robot over all of it):
        # grabCut would fail; no pixel is the object's.
        return np.zeros(prior_mask.shape, bool)
    background, foreground = np.zeros((1, 65), np.float64), np.zeros((1, 65), np.float64)
    crop = np.ascontiguousarray(image[top:bottom, left:right, ::-1])  # grabCut models BGR or RGB alike
    cv2.grabCut(crop, labels, None, background, foreground, params.iterations,  # type: ignore[call-overload]
                cv2.GC_INIT_WITH_MASK)
    cut = (labels == cv2.GC_FGD) | (labels == cv2.GC_PR_FGD)
    if colours is not None:
        cut &= near_colours(image[top:bottom, left:right], colours, params.colour_tolerance)
    region = np.zeros(prior_mask.shape, bool)
    region[top:bottom, left:right] = cut
    return region


def colour_labels(image: np.ndarray, colours: np.ndarray, tolerance: float) -> np.ndarray:
    """Each pixel's nearest reference colour (index into ``colours``), −1 where none lies within
    ``tolerance`` (L1 over RGB); of equally near colours, the first.

    One colour at a time (float32, channels summed in order), so the temporaries are HxW, not
    HxWxKx3: the same numbers as the broadcast form, at under half its time."""
    pixels = image.astype(np.float32)
    labels = np.full(image.shape[:2], -1, np.int64)
    nearest = np.full(image.shape[:2], np.inf, np.float32)
    for index, colour in enumerate(np.asarray(colours, np.float32)):
        difference = np.abs(pixels - colour)
        distance = difference[..., 0] + difference[..., 1] + difference[..., 2]
        closer = distance < nearest
        nearest[closer] = distance[closer]
        labels[closer] = index
    labels[nearest > tolerance] = -1
    return labels


def expected_labels(mask: np.ndarray, appearance: np.ndarray, colours: np.ndarray, tolerance: float) -> np.ndarray:
    """colour_labels of a region's expected appearance within the region's bounding box (the
    only part a match reads); −1 elsewhere, and everywhere for an empty region."""
    labels = np.full(mask.shape, -1, np.int64)
    rows, cols = np.nonzero(mask)
    if len(rows):
        box = slice(rows.min(), rows.max() + 1), slice(cols.min(), cols.max() + 1)
        labels[box] = colour_labels(appearance[box], colours, tolerance)
    return labels


@dataclass(frozen=True)
class ShareSurface:
    """How well ``mask`` lands on its expected colours at each whole-pixel shift: share[i, j] at
    the shift (shift_u[i, j], shift_v[i, j]) [px] — the share of the mask's pixels that show the
    reference colour they are expected to."""

    share: np.ndarray
    shift_u: np.ndarray
    shift_v: np.ndarray


def label_match_shares(image: np.ndarray, mask: np.ndarray, expected_labels: np.ndarray,
                       colours: np.ndarray, tolerance: float, radius_px: int,
                       centre_shift_px: np.ndarray = np.zeros(2),
                       excluded: np.ndarray | None = None) -> ShareSurface | None:
    """The share surface over the shifts within ±radius_px of ``centre_shift_px``; None when the
    search window leaves the image or the mask expects no reference colour. Where the colours
    lie matters, not only which: a white hand has no yolk in its middle; and ``excluded`` pixels
    (HxW bool: the robot's own links) show no reference colour at all."""
    counted = _label_match_counts(image, mask, expected_labels, colours, tolerance, radius_px, centre_shift_px,
                                  excluded)
    if counted is None:
        return None
    counts, shift_u, shift_v = counted
    agreeing = np.sum([agreeing for agreeing, _ in counts], axis=0)
    return ShareSurface(agreeing / float(np.count_nonzero(mask)), shift_u, shift_v)


def _label_match_counts(image: np.ndarray, mask: np.ndarray, expected_labels: np.ndarray,
                        colours: np.ndarray, tolerance: float, radius_px: int, centre_shift_px: np.ndarray,
                        excluded: np.ndarray | None
                        ) -> tuple[list[tuple[np.ndarray, int]], np.ndarray, np.ndarray] | None:
    """For each reference colour the mask expects somewhere, how many of those pixels land on
    it at each shift, with how many there are; and the shifts (shift_u, shift_v) [px]. None as
    label_match_shares says."""
    rows, cols = np.nonzero(mask)
    top, bottom, left, right = rows.min(), rows.max() + 1, cols.min(), cols.max() + 1
    height, width = mask.shape
    centre_u, centre_v = (int(round(c)) for c in centre_shift_px)
    crop_top, crop_left = max(top + centre_v - radius_px, 0), max(left + centre_u - radius_px, 0)
    crop_bottom = min(bottom + centre_v + radius_px, height)
    crop_right = min(right + centre_u + radius_px, width)
    if crop_bottom - crop_top < bottom - top or crop_right - crop_left < right - left:
        return None
    labels = colour_labels(image[crop_top:crop_bottom, crop_left:crop_right], colours, tolerance)
    if excluded is not None:
        labels[excluded[crop_top:crop_bottom, crop_left:crop_right]] = -1
    window_mask, window_labels = mask[top:bottom, left:right], expected_labels[top:bottom, left:right]
    counts = []
    for k in range(len(colours)):
        kernel = (window_mask & (window_labels == k)).astype(np.float32)
        if not kernel.any():
            continue
        # TM_CCORR: at each placement, how many of the mask's colour-k pixels land on colour k.
        counts.append((cv2.matchTemplate((labels == k).astype(np.float32), kernel, cv2.TM_CCORR),
                       int(np.count_nonzero(kernel))))
    if not counts:
        return None
    shift_v, shift_u = np.mgrid[0:counts[0][0].shape[0], 0:counts[0][0].shape[1]]
    return counts, shift_u + crop_left - left, shift_v + crop_top - top


def best_label_match_shift(image: np.ndarray, mask: np.ndarray, expected_labels: np.ndarray,
                           colours: np.ndarray, tolerance: float, radius_px: int,
                           centre_shift_px: np.ndarray = np.zeros(2),
                           excluded: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """The shift (dx, dy) [px] within ±radius_px of ``centre_shift_px`` that moves ``mask`` onto
    the image where most of its pixels show the reference colour they are expected to
    (``expected_labels``: colour_labels of the region's expected appearance), and that share
    (label_match_shares; 0 at the centre when there is no surface). Ties go to the shift
    nearest the centre."""
    surface = label_match_shares(image, mask, expected_labels, colours, tolerance, radius_px,
                                 centre_shift_px, excluded)
    if surface is None:
        return np.asarray(centre_shift_px, float), 0.0
    centre_u, centre_v = (int(round(c)) for c in centre_shift_px)
    distance = (surface.shift_u - centre_u) ** 2 + (surface.shift_v - centre_v) ** 2
    best = np.lexsort((distance.ravel(), -np.round(surface.share.ravel(), 4)))[0]
    return (np.array([surface.shift_u.ravel()[best], surface.shift_v.ravel()[best]], float),
            float(surface.share.ravel()[best]))


def only_match_shift(image: np.ndarray, mask: np.ndarray, expected_labels: np.ndarray, colours: np.ndarray,
                     tolerance: float, min_share: float, margin: float,
                     excluded: np.ndarray | None = None) -> tuple[np.ndarray, float] | None:
    """The shift (dx, dy) [px] that moves ``mask`` to the one place in the whole image where
    it looks like itself, and how well — None when no place does, or when a second place, apart
    from the first by at least half the mask's size, comes within ``margin`` of it: two
    look-alikes are not one object found again. How well: the mean over its expected colours of
    the share of each colour's pixels that show it, at least ``min_share`` — each colour counts
    alike, so a white hand, egg-white all over, is not an egg without its yolk. Placements are
    those that keep the mask inside the image."""
    height, width = mask.shape
    counted = _label_match_counts(image, mask, expected_labels, colours, tolerance, max(height, width),
                                  np.zeros(2), excluded)
    if counted is None:
        return None
    counts, shift_u, shift_v = counted
    looks_alike = np.mean([agreeing / total for agreeing, total in counts], axis=0)
    best = int(np.argmax(looks_alike))
    share = float(looks_alike.ravel()[best])
    if share < min_share:
        return None
    rows, cols = np.nonzero(mask)
    half_height, half_width = (rows.max() - rows.min() + 1) / 2, (cols.max() - cols.min() + 1) / 2
    best_u, best_v = shift_u.ravel()[best], shift_v.ravel()[best]
    elsewhere = (np.abs(shift_u - best_u) >= half_width) | (np.abs(shift_v - best_v) >= half_height)
    if elsewhere.any() and float(looks_alike[elsewhere].max()) > share - margin:
        return None
    return np.array([best_u, best_v], float), share
