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
                       colours: np.ndarray | None = None) -> np.ndarray:
    """The object's region (HxW bool) in ``image`` (HxWx3 uint8 RGB) near ``prior_mask``;
    ``colours``: the object's reference colours (reference_colours), or None for no gate."""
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
    if not np.any(labels == cv2.GC_BGD):  # the crop met the image's edge all round
        labels[[0, -1], :] = cv2.GC_BGD
    background, foreground = np.zeros((1, 65), np.float64), np.zeros((1, 65), np.float64)
    crop = np.ascontiguousarray(image[top:bottom, left:right, ::-1])  # grabCut models BGR or RGB alike
    cv2.grabCut(crop, labels, None, background, foreground, params.iterations, cv2.GC_INIT_WITH_MASK)
    cut = (labels == cv2.GC_FGD) | (labels == cv2.GC_PR_FGD)
    if colours is not None:
        cut &= near_colours(image[top:bottom, left:right], colours, params.colour_tolerance)
    region = np.zeros(prior_mask.shape, bool)
    region[top:bottom, left:right] = cut
    return region
