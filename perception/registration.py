"""Placing a region on a frame to a fraction of a pixel, from its own colours.

A tracked region is only as sharp as the particle filter's likelihood, and that saturates
within about a pixel of the truth (Eq. 4's sigmoid scores every boundary within Ce px of an
edge alike), so the particles spread over ~1.3 px — 4 mm on a pot's rim at 320x240, most of a
lid's 5 mm goal. Where the region is in full view and its colours stand out from what is
around it, the frame places it more sharply. The share s of the region's pixels that show the
colour they are expected to (segment.label_match_shares), over whole-pixel shifts, falls off
linearly on either side of the true shift — each pixel of shift uncovers a column of outline —
so its apex lies between the best shift and its neighbours, found by equiangular line fitting
in u and in v:

    offset = (s₊ − s₋) / (2 (s₀ − min(s₊, s₋)))   [px], in [−½, ½]

The frame cannot place the region (``register`` returns None) when fewer than ``min_share`` of
its pixels show their colours at the best shift (something covers it, or it is not near where
it is thought to be), when the best shift is at the search's edge, or when the share falls off
on its steeper side by less than ``min_slope`` of what the region's outline predicts (each boundary
pixel facing the shift, over the area): what is around it has its colours.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.hierarchy import ObjectView
from perception.segment import expected_labels, label_match_shares


@dataclass(frozen=True)
class RegistrationParams:
    """radius_px: the whole-pixel shifts searched each way; min_share: the share of the region
    that must show its colours; min_slope: the least fall-off, as a share of the outline's;
    colour_tolerance: L1 over RGB from a reference colour within which a pixel shows it;
    merge_l1: reference colours nearer than this (L1) to an earlier one count as that one."""

    radius_px: int = 3
    min_share: float = 0.9
    min_slope: float = 0.5
    colour_tolerance: float = 120.0
    merge_l1: float = 20.0

    def __post_init__(self) -> None:
        if self.radius_px < 1 or not 0.0 < self.min_share <= 1.0 or self.min_slope <= 0.0:
            raise ValueError(f"RegistrationParams needs radius_px >= 1, min_share in (0, 1], min_slope > 0; "
                             f"got {self.radius_px}, {self.min_share}, {self.min_slope}")


@dataclass(frozen=True)
class Registration:
    """shift_px: (du, dv) [px] that moves the region onto the frame; share: the share of its
    pixels showing their colours at the best whole-pixel shift."""

    shift_px: np.ndarray
    share: float


def register(image: np.ndarray, view: ObjectView, colours: np.ndarray,
             params: RegistrationParams = RegistrationParams(),
             excluded: np.ndarray | None = None) -> Registration | None:
    """Where the frame (HxWx3 uint8 RGB) shows the region ``view`` (its mask and expected
    colours) within ``params.radius_px``, to a fraction of a pixel; None when it cannot tell.
    ``colours``: the region's reference colours (segment.reference_colours, kx3);
    ``excluded``: HxW bool, pixels that show something else (the robot's links)."""
    if not view.mask.any():
        return None
    colours = distinct_colours(colours, params.merge_l1)
    labels = expected_labels(view.mask, view.appearance, colours, params.colour_tolerance)
    surface = label_match_shares(image, view.mask, labels, colours, params.colour_tolerance,
                                 params.radius_px, excluded=excluded)
    if surface is None:
        return None
    row, col = np.unravel_index(int(np.argmax(surface.share)), surface.share.shape)
    best = float(surface.share[row, col])
    last_row, last_col = surface.share.shape[0] - 1, surface.share.shape[1] - 1
    if best < params.min_share or not (0 < row < last_row and 0 < col < last_col):
        return None
    area = float(np.count_nonzero(view.mask))
    offsets = []
    for before, after, facing in (
            (surface.share[row, col - 1], surface.share[row, col + 1], _facing_px(view.mask, axis=1)),
            (surface.share[row - 1, col], surface.share[row + 1, col], _facing_px(view.mask, axis=0))):
        # The steeper side falls by the V's whole slope wherever the apex lies.
        if best - min(before, after) < params.min_slope * facing / area:
            return None
        offsets.append((after - before) / (2.0 * (best - min(before, after))))
    return Registration(np.array([surface.shift_u[row, col] + offsets[0], surface.shift_v[row, col] + offsets[1]]),
                        best)


def distinct_colours(colours: np.ndarray, merge_l1: float) -> np.ndarray:
    """The reference colours (kx3) without those within ``merge_l1`` of an earlier one: k-means
    asked for four colours of a two-coloured lid returns near-copies, and a noisy pixel would
    take whichever copy it happens to lie nearer — a label its template, noiseless, did not."""
    kept: list[np.ndarray] = []
    for colour in np.asarray(colours, np.float32):
        if all(np.abs(colour - other).sum() >= merge_l1 for other in kept):
            kept.append(colour)
    return np.array(kept, np.float32)


def _facing_px(mask: np.ndarray, axis: int) -> float:
    """Boundary pixels facing one way along ``axis`` (1: u, 0: v): how many of the region's
    pixels one pixel of shift that way moves off it."""
    return np.count_nonzero(np.diff(mask.astype(np.int8), axis=axis)) / 2.0
