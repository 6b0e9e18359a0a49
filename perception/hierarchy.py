"""Visual hierarchy of two object regions: the paper's Eq. 7, made to hold up on a real camera.

Nagahama et al. decide which of two overlapping objects is on top by letting every pixel of the
overlap R_AB = R_A ∩ R_B vote for the template whose colour is nearer the image (Manhattan
distance), and call the pair

* ``independent``  if R_AB is empty,
* ``one_way_up``   if every pixel votes for A (A over B),
* ``one_way_down`` if every pixel votes for B (A under B),
* ``mutual``       if pixels vote both ways (one object runs into the other).

"Every pixel" breaks on the first noisy pixel, so this module keeps the idea and changes the
rule to one that weighs evidence:

1. Only the *usable* overlap votes: R_AB eroded by ``boundary_margin_px``, since a tracker's
   region is off by a pixel or two at its edge, where the wrong object shows.
2. Each template is compared as a per-channel colour *range* over a (2m+1)² window
   (m = ``boundary_margin_px``), not as one colour, so a template shifted by up to m pixels still
   matches its own texture.
3. Each template's light is matched to the scene by a per-channel gain, read off the pixels
   that only that object covers, robust to a third object hiding most of them.
4. A pixel votes for X only if it looks like X (distance <= ``match_tolerance``), the two
   templates differ there (contrast >= ``min_template_contrast``), and X is nearer by at least
   ``vote_margin``. Pixels of a third object (an arm, a tool) match neither and do not vote.
5. Votes count only where they are spatially coherent (they survive a morphological opening of
   ``coherence_px``), and a side of the pair has evidence when its coherent votes reach
   ``min_side_votes_px`` pixels and ``min_side_fraction`` of all coherent votes.

All colour distances are L1 over RGB in grey levels, as in the paper, saturated at 255: every
threshold lies below that, so the saturation never changes a decision.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import cv2
import numpy as np


class Relation(enum.Enum):
    """Hierarchical state of two image regions (paper, Fig. 3 and Eq. 7)."""

    INDEPENDENT = "independent"
    ONE_WAY_UP = "one_way_up"  # A over B
    ONE_WAY_DOWN = "one_way_down"  # A under B
    MUTUAL = "mutual"


class PixelLabel(enum.IntEnum):
    """What each pixel of the overlap's bounding box did, as stored in ``HierarchyResult.labels``."""

    OUTSIDE = 0  # not in R_A ∩ R_B
    VOTE_A = 1  # coherent vote: the image shows A here
    VOTE_B = 2  # coherent vote: the image shows B here
    BOUNDARY = 3  # within boundary_margin_px of a region's edge
    ALIKE = 4  # the two templates look alike here
    NEITHER = 5  # the image matches neither template (a third object, glare)
    AMBIGUOUS = 6  # matches both about equally
    INCOHERENT = 7  # a vote, but isolated: removed by the opening


@dataclass(frozen=True)
class ObjectView:
    """What the estimator knows of one object at this frame.

    mask:       HxW bool, the object's whole (amodal) region in the image, hidden parts included.
    appearance: HxWx3 uint8 RGB, the colour expected where the object is visible; only read
                inside ``mask``.
    """

    mask: np.ndarray
    appearance: np.ndarray


@dataclass(frozen=True)
class HierarchyParams:
    """Thresholds of the estimator. Distances are L1 over RGB in grey levels, saturated at 255.

    boundary_margin_px:    pixels this close to either region's edge do not vote, and each
                           template may be misregistered by this much [px]. Default 2, a
                           tracker's typical error.
    match_tolerance:       a pixel shows template X only if its distance to X is at most this.
                           Default 90: sensor noise of sigma 8 per channel stays below ~50,
                           a third object's colour is usually far above.
    min_template_contrast: the two templates must differ by at least this at a pixel for it to
                           vote. Default 60.
    vote_margin:           the nearer template must be nearer by at least this. Default 30.
    coherence_px:          side of the square opening applied to each side's votes [px];
                           isolated noisy votes vanish, surfaces of contact stay. Default 3.
    min_overlap_px:        a usable overlap smaller than this is contact, not overlap: the pair
                           is independent (the paper's "Independent or Contiguous") [px].
                           Default 20.
    min_side_votes_px:     coherent votes one side needs to count as evidence [px]. Default 15.
    min_side_fraction:     ... and the share of all coherent votes it needs. Default 0.03.
    min_gain_samples:      pixels needed to estimate a template's light gain. Default 30.
    max_gain_samples:      at most this many pixels per object are read for it. Default 400.
    gain_candidates:       single-pixel gains tried as the scene's light. Default 16.
    gain_inlier_tolerance: a pixel is explained by a gain if image and lit template differ by at
                           most this; tighter than match_tolerance, so that a grey arm is not
                           mistaken for a coloured sheet under a strong colour cast. Default 45.
    gain_limits:           the light gain (image / template, per channel) is clipped to this
                           range: templates come from the same scene, whose light changes by
                           tens of percent, not by factors. Default (0.6, 1.6).
    """

    boundary_margin_px: int = 2
    match_tolerance: float = 90.0
    min_template_contrast: float = 60.0
    vote_margin: float = 30.0
    coherence_px: int = 3
    min_overlap_px: int = 20
    min_side_votes_px: int = 15
    min_side_fraction: float = 0.03
    min_gain_samples: int = 30
    max_gain_samples: int = 400
    gain_candidates: int = 16
    gain_inlier_tolerance: float = 45.0
    gain_limits: tuple[float, float] = (0.6, 1.6)

    def __post_init__(self) -> None:
        for name in ("boundary_margin_px", "coherence_px", "min_overlap_px", "min_side_votes_px",
                     "min_gain_samples", "max_gain_samples", "gain_candidates"):
            value = getattr(self, name)
            if not isinstance(value, (int, np.integer)) or value < 0:
                raise ValueError(f"HierarchyParams.{name} must be a non-negative int, got {value!r}")
        for name in ("match_tolerance", "min_template_contrast", "vote_margin",
                     "gain_inlier_tolerance"):
            value = getattr(self, name)
            if not 0.0 <= float(value) <= 255.0:
                raise ValueError(f"HierarchyParams.{name} must be in [0, 255], got {value!r}")
        if self.match_tolerance + self.vote_margin > 255.0:
            raise ValueError(
                "HierarchyParams.match_tolerance + vote_margin must be at most 255 (distances are "
                f"saturated there), got {self.match_tolerance} + {self.vote_margin}")
        if not 0.0 <= self.min_side_fraction <= 1.0:
            raise ValueError(
                f"HierarchyParams.min_side_fraction must be in [0, 1], got {self.min_side_fraction!r}")
        low, high = self.gain_limits
        if not 0.0 < low <= 1.0 <= high:
            raise ValueError(
                f"HierarchyParams.gain_limits must satisfy 0 < low <= 1 <= high, got {self.gain_limits!r}")


@dataclass(frozen=True)
class HierarchyResult:
    """The estimated relation and the evidence behind it. Pixel counts are in [px].

    overlap_px:  |R_A ∩ R_B|, before trimming the boundary.
    usable_px:   overlap pixels farther than the margin from both edges.
    votes_a_px / votes_b_px: coherent votes for A (A visible) and B (B visible).
    ignored_px:  overlap pixels that did not vote, by reason (keys: the PixelLabel names
                 boundary, alike, neither, ambiguous, incoherent).
    conclusive:  False when the overlap was large enough but no side had evidence; the relation
                 is then the plain majority of whatever votes there were (or independent).
    gain_a / gain_b: per-channel light gain (image / template) applied to each template.
    labels:      PixelLabel per pixel of the overlap's bounding box (uint8), or None if no overlap.
    origin_yx:   image coordinates of labels[0, 0].
    """

    relation: Relation
    overlap_px: int
    usable_px: int
    votes_a_px: int
    votes_b_px: int
    ignored_px: dict[str, int]
    conclusive: bool
    gain_a: tuple[float, float, float]
    gain_b: tuple[float, float, float]
    labels: np.ndarray | None = field(default=None, repr=False, compare=False)
    origin_yx: tuple[int, int] = (0, 0)

    def label_image(self, shape_hw: tuple[int, int]) -> np.ndarray:
        """The labels pasted into a full HxW uint8 frame (PixelLabel.OUTSIDE elsewhere)."""
        full = np.zeros(shape_hw, np.uint8)
        if self.labels is not None:
            y0, x0 = self.origin_yx
            full[y0:y0 + self.labels.shape[0], x0:x0 + self.labels.shape[1]] = self.labels
        return full

    def hidden_masks(self, shape_hw: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
        """Where A is covered (B seen there, or neither) and where B is (A seen, or neither):
        two HxW bool masks, for the tracker's non-shielded rule at the next frame."""
        labels = self.label_image(shape_hw)
        neither = labels == PixelLabel.NEITHER
        return neither | (labels == PixelLabel.VOTE_B), neither | (labels == PixelLabel.VOTE_A)


_IGNORED_LABELS = (PixelLabel.BOUNDARY, PixelLabel.ALIKE, PixelLabel.NEITHER, PixelLabel.AMBIGUOUS,
                   PixelLabel.INCOHERENT)


def estimate_hierarchy(image: np.ndarray, view_a: ObjectView, view_b: ObjectView,
                       params: HierarchyParams = HierarchyParams(),
                       occluder_mask: np.ndarray | None = None) -> HierarchyResult:
    """Estimate whether A is independent of, over, under, or mutual with B in ``image``.

    image: HxWx3 uint8 RGB camera frame; view_a, view_b: the two objects' amodal regions and
    expected colours in the same frame; occluder_mask: HxW bool, pixels known to show a third
    body (the robot's own links, drawn from its model at its measured joints): they match
    neither template, however alike their colours. Raises ValueError naming the argument when a
    shape or dtype is wrong. Work is confined to the bounding box of R_A ∩ R_B (plus the
    margin), apart from a subsampled pass over each object's own pixels to estimate its light gain.
    """
    _check_inputs(image, view_a, view_b)
    if occluder_mask is not None and (occluder_mask.shape != image.shape[:2] or occluder_mask.dtype != bool):
        raise ValueError(f"occluder_mask must be a bool array of shape {image.shape[:2]}, got "
                         f"{occluder_mask.dtype} {occluder_mask.shape}")
    overlap = view_a.mask & view_b.mask
    rows = np.flatnonzero(overlap.any(axis=1))
    if rows.size == 0:
        return _no_overlap_result()
    cols = np.flatnonzero(overlap.any(axis=0))
    overlap_px = int(np.count_nonzero(overlap[rows[0]:rows[-1] + 1, cols[0]:cols[-1] + 1]))

    margin = params.boundary_margin_px
    height, width = overlap.shape
    y0, y1 = max(rows[0] - margin, 0), min(rows[-1] + margin + 1, height)
    x0, x1 = max(cols[0] - margin, 0), min(cols[-1] + margin + 1, width)
    crop = np.s_[y0:y1, x0:x1]

    gain_a, gain_b = _light_gains(image, view_a, view_b, params)

    overlap_crop = cv2.compare(overlap[crop].view(np.uint8), 0, cv2.CMP_GT)  # type: ignore[call-overload]
    usable = _erode(overlap_crop, margin)
    low_a, high_a = _colour_range(view_a.appearance[crop], margin, gain_a)
    low_b, high_b = _colour_range(view_b.appearance[crop], margin, gain_b)
    pixels = image[crop]
    distance_a = _distance_to_range(pixels, low_a, high_a)
    distance_b = _distance_to_range(pixels, low_b, high_b)
    contrast = _range_gap(low_a, high_a, low_b, high_b)
    occluder = None if occluder_mask is None else \
        cv2.compare(occluder_mask[crop].view(np.uint8), 0, cv2.CMP_GT)  # type: ignore[call-overload]
    masks, raw_a_px, raw_b_px = _classify(overlap_crop, usable, distance_a, distance_b, contrast,
                                          params, occluder)

    labels = np.zeros(usable.shape, np.uint8)
    for label, mask in masks.items():
        cv2.bitwise_or(labels, cv2.bitwise_and(mask, int(label)), dst=labels)  # type: ignore[call-overload]
    count = {label: cv2.countNonZero(mask) for label, mask in masks.items()}
    usable_px = overlap_px - count[PixelLabel.BOUNDARY]
    relation, conclusive = _decide(usable_px, count[PixelLabel.VOTE_A], count[PixelLabel.VOTE_B],
                                   raw_a_px, raw_b_px, params)
    return HierarchyResult(
        relation=relation, overlap_px=overlap_px, usable_px=usable_px,
        votes_a_px=count[PixelLabel.VOTE_A], votes_b_px=count[PixelLabel.VOTE_B],
        ignored_px={label.name.lower(): count[label] for label in _IGNORED_LABELS},
        conclusive=conclusive,
        gain_a=_rgb(gain_a), gain_b=_rgb(gain_b),
        labels=labels, origin_yx=(int(y0), int(x0)))


def _classify(overlap: np.ndarray, usable: np.ndarray, distance_a: np.ndarray,
              distance_b: np.ndarray, contrast: np.ndarray, params: HierarchyParams,
              occluder: np.ndarray | None = None) -> tuple[dict[PixelLabel, np.ndarray], int, int]:
    """Split the overlap into disjoint uint8 (0/255) masks, one per PixelLabel but OUTSIDE;
    ``occluder`` (0/255) pixels match neither template.

    Also returns the votes for A and for B before the coherence opening [px].

    Distances are saturated at 255; the parameter checks keep every comparison here exact.
    """
    # OpenCV's stubs take no scalar operand, OpenCV does
    contrasted = cv2.compare(contrast, params.min_template_contrast, cv2.CMP_GE)  # type: ignore[call-overload]
    nearest = cv2.min(distance_a, distance_b)
    matched = cv2.compare(nearest, params.match_tolerance, cv2.CMP_LE)  # type: ignore[call-overload]
    if occluder is not None:
        matched = cv2.bitwise_and(matched, cv2.bitwise_not(occluder))
    candidate = cv2.bitwise_and(cv2.bitwise_and(usable, contrasted), matched)
    margin = int(params.vote_margin)
    raw_a = cv2.bitwise_and(candidate, cv2.compare(distance_b, cv2.add(distance_a, margin),
                                                   cv2.CMP_GE))
    raw_b = cv2.bitwise_and(candidate, cv2.compare(distance_a, cv2.add(distance_b, margin),
                                                   cv2.CMP_GE))
    votes_a = _open(raw_a, params.coherence_px)
    votes_b = _open(raw_b, params.coherence_px)
    masks = {
        PixelLabel.BOUNDARY: cv2.bitwise_and(overlap, cv2.bitwise_not(usable)),
        PixelLabel.ALIKE: cv2.bitwise_and(usable, cv2.bitwise_not(contrasted)),
        PixelLabel.NEITHER: cv2.bitwise_and(cv2.bitwise_and(usable, contrasted),
                                            cv2.bitwise_not(matched)),
        PixelLabel.AMBIGUOUS: cv2.bitwise_and(candidate, cv2.bitwise_not(cv2.bitwise_or(raw_a, raw_b))),
        PixelLabel.INCOHERENT: cv2.bitwise_or(cv2.bitwise_xor(raw_a, votes_a),
                                              cv2.bitwise_xor(raw_b, votes_b)),
        PixelLabel.VOTE_A: votes_a,
        PixelLabel.VOTE_B: votes_b,
    }
    return masks, cv2.countNonZero(raw_a), cv2.countNonZero(raw_b)


def _decide(usable_px: int, votes_a: int, votes_b: int, raw_a: int, raw_b: int,
            params: HierarchyParams) -> tuple[Relation, bool]:
    """Relation from the vote counts; second value: whether the evidence was conclusive."""
    if usable_px < params.min_overlap_px:
        return Relation.INDEPENDENT, True
    total = votes_a + votes_b
    needed = max(params.min_side_votes_px, params.min_side_fraction * total)
    a_seen, b_seen = votes_a >= needed, votes_b >= needed
    if a_seen and b_seen:
        return Relation.MUTUAL, True
    if a_seen:
        return Relation.ONE_WAY_UP, True
    if b_seen:
        return Relation.ONE_WAY_DOWN, True
    # Too little coherent evidence: fall back on the plain majority of every vote cast.
    if raw_a == raw_b == 0:
        return Relation.INDEPENDENT, False
    return (Relation.ONE_WAY_UP if raw_a >= raw_b else Relation.ONE_WAY_DOWN), False


def _rgb(gain: np.ndarray) -> tuple[float, float, float]:
    return float(gain[0]), float(gain[1]), float(gain[2])


def _no_overlap_result() -> HierarchyResult:
    return HierarchyResult(relation=Relation.INDEPENDENT, overlap_px=0, usable_px=0, votes_a_px=0,
                           votes_b_px=0, ignored_px={label.name.lower(): 0 for label in _IGNORED_LABELS},
                           conclusive=True, gain_a=(1.0, 1.0, 1.0), gain_b=(1.0, 1.0, 1.0))


def _gain_samples(image: np.ndarray, view: ObjectView, other_mask: np.ndarray,
                  max_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Image and template colours (float32, Nx3) at up to ``max_samples`` pixels only this
    object covers, on a regular grid, skipping template colours too dark for a stable ratio."""
    stride = 2
    while True:
        own = view.mask[::stride, ::stride] & ~other_mask[::stride, ::stride]
        if np.count_nonzero(own) <= max_samples or stride >= 64:
            break
        stride *= 2
    seen = image[::stride, ::stride][own].astype(np.float32)
    expected = view.appearance[::stride, ::stride][own].astype(np.float32)
    bright = (expected >= 16.0).all(axis=1)
    return seen[bright], expected[bright]


def _light_gains(image: np.ndarray, view_a: ObjectView, view_b: ObjectView,
                 params: HierarchyParams) -> tuple[np.ndarray, np.ndarray]:
    """Per-channel light gain (image / template) of each object's template.

    Read where only that object's region is, where the camera sees the object itself or a third
    object. A third object can cover most of such a region, so a median would follow it; instead
    one scene light is chosen first, the candidate gain (from single pixels of both objects, and
    no change at all) under which most of both objects' pixels match their templates. Each
    object's gain is then the median ratio over its own pixels that match under the scene light,
    which allows for its own shading. An object with too few matching pixels keeps the scene light.
    """
    samples = [_gain_samples(image, view, other.mask, params.max_gain_samples)
               for view, other in ((view_a, view_b), (view_b, view_a))]
    seen = np.concatenate([s for s, _ in samples])
    expected = np.concatenate([e for _, e in samples])
    if len(seen) < params.min_gain_samples:
        return np.ones(3), np.ones(3)
    picks = np.linspace(0, len(seen) - 1, min(params.gain_candidates, len(seen))).astype(int)
    candidates = np.vstack([np.ones(3), seen[picks] / expected[picks]])
    candidates = np.clip(candidates, *params.gain_limits)
    residual = _l1(seen[None] - candidates[:, None] * expected[None])
    inliers = np.count_nonzero(residual <= params.gain_inlier_tolerance, axis=1)
    scene_gain = candidates[int(np.argmax(inliers))]
    gains = []
    for object_seen, object_expected in samples:
        residual = _l1(object_seen - scene_gain * object_expected)
        matches = residual <= params.gain_inlier_tolerance
        if np.count_nonzero(matches) < params.min_gain_samples:
            gains.append(scene_gain)
        else:
            ratio = np.median(object_seen[matches] / object_expected[matches], axis=0)
            gains.append(np.clip(ratio, *params.gain_limits))
    return gains[0], gains[1]


def _l1(difference: np.ndarray) -> np.ndarray:
    """L1 norm over the last axis, of length 3 (unrolled: numpy reduces short axes slowly)."""
    return np.abs(difference[..., 0]) + np.abs(difference[..., 1]) + np.abs(difference[..., 2])


def _square(side_px: int) -> np.ndarray:
    return np.ones((side_px, side_px), np.uint8)


def _erode(mask_u8: np.ndarray, margin_px: int) -> np.ndarray:
    """Pixels whose (2m+1)-square neighbourhood lies wholly in the 0/255 mask.

    Outside the crop counts as outside the mask.
    """
    if margin_px == 0:
        return mask_u8
    return cv2.erode(mask_u8, _square(2 * margin_px + 1), borderType=cv2.BORDER_CONSTANT,
                     borderValue=0)


def _open(mask_u8: np.ndarray, side_px: int) -> np.ndarray:
    """Morphological opening: keeps only the parts of ``mask`` a side_px square fits into."""
    if side_px <= 1:
        return mask_u8
    return cv2.morphologyEx(mask_u8, cv2.MORPH_OPEN, _square(side_px))


def _colour_range(appearance: np.ndarray, margin_px: int,
                  gain: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel, per-channel [low, high] of the template over its (2m+1)² window, lit by gain.

    Only pixels of the eroded overlap are read afterwards, and their windows lie inside both
    masks, so whatever the appearance holds outside the object's region never enters a range.
    """
    low, high = appearance, appearance
    if margin_px > 0:
        window = _square(2 * margin_px + 1)
        low, high = cv2.erode(appearance, window), cv2.dilate(appearance, window)
    if np.allclose(gain, 1.0):
        return low, high
    light = np.diag(gain.astype(np.float32))
    return cv2.transform(low, light), cv2.transform(high, light)


_SUM_CHANNELS = np.ones((1, 3), np.float32)


def _distance_to_range(pixels: np.ndarray, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """L1 distance over RGB from each pixel to its colour range [low, high], saturated at 255."""
    per_channel = cv2.add(cv2.subtract(low, pixels), cv2.subtract(pixels, high))
    return cv2.transform(per_channel, _SUM_CHANNELS)


def _range_gap(low_a: np.ndarray, high_a: np.ndarray, low_b: np.ndarray,
               high_b: np.ndarray) -> np.ndarray:
    """L1 over RGB of the gap between two colour ranges, saturated at 255."""
    per_channel = cv2.add(cv2.subtract(low_b, high_a), cv2.subtract(low_a, high_b))
    return cv2.transform(per_channel, _SUM_CHANNELS)


def _check_inputs(image: np.ndarray, view_a: ObjectView, view_b: ObjectView) -> None:
    if not isinstance(image, np.ndarray) or image.dtype != np.uint8 or image.ndim != 3 \
            or image.shape[2] != 3:
        raise ValueError(f"image must be an HxWx3 uint8 array, got {_describe(image)}")
    shape_hw = image.shape[:2]
    for name, view in (("view_a", view_a), ("view_b", view_b)):
        if not isinstance(view, ObjectView):
            raise ValueError(f"{name} must be an ObjectView, got {type(view).__name__}")
        if not isinstance(view.mask, np.ndarray) or view.mask.dtype != bool \
                or view.mask.shape != shape_hw:
            raise ValueError(f"{name}.mask must be a {shape_hw[0]}x{shape_hw[1]} bool array like "
                             f"the image, got {_describe(view.mask)}")
        if not isinstance(view.appearance, np.ndarray) or view.appearance.dtype != np.uint8 \
                or view.appearance.shape != image.shape:
            raise ValueError(f"{name}.appearance must be a {shape_hw[0]}x{shape_hw[1]}x3 uint8 "
                             f"array like the image, got {_describe(view.appearance)}")
        if not view.mask.any():
            raise ValueError(f"{name}.mask is empty: an object with no region cannot be compared")


def _describe(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"{value.dtype} array of shape {value.shape}"
    return type(value).__name__
