"""Visual hierarchy of two object regions: the paper's Eq. 7, made to hold up on a real camera.

Nagahama et al. decide which of two overlapping objects is on top by letting every pixel of the
overlap R_AB = R_A ∩ R_B vote for the template whose colour is nearer the image (Manhattan
distance), and call the pair

* ``independent``  if R_AB is empty,
* ``one_way_up``   if every pixel votes for A (A over B),
* ``one_way_down`` if every pixel votes for B (A under B),
* ``mutual``       if pixels vote both ways (one object runs into the other).

"Every pixel" breaks on the first noisy pixel, and a pixel's colour alone breaks on printed
paper and on near shades, so this module keeps the idea and changes the rule to one that weighs
evidence:

1. Only the *usable* overlap votes: R_AB eroded by ``boundary_margin_px``, since a tracker's
   region is off by a pixel or two at its edge, where the wrong object shows. An overlap with
   no usable pixel is contact (independent, the paper's "Independent or Contiguous"); one with
   fewer than ``min_overlap_px`` is a real overlap too small to judge (inconclusive).
2. Each template is brought onto the frame from the pixels only its object covers, but those
   the colours seen just around the pair explain (a bar across them that reaches beyond): a
   per-channel light gain (robust to a third object hiding most of them; read again from the
   pixels nearer the lit template than those colours, as their tolerance cuts into the noise of
   a sheet of a colour near it and biases the light), the shift of up to
   ``boundary_margin_px`` that best aligns its texture there and its outline (a plain sheet
   has only its outline to go by: the pixels along it that the moved region leaves uncovered
   should look like the surroundings, those it covers like the template; a colour seen well
   inside the region, a bar across it, says nothing there), and a tolerance — how far its own
   pixels stay from it (``tolerance_factor`` times their median distance). A template too
   hidden to measure one borrows the other's, with a margin (``borrowed_tolerance``). Each
   region then moves with its template's shift, and R_AB is taken of the moved regions: a
   region is misregistered with its print, and two regions each off by the margin along a
   diagonal put a tilted edge 1.4 times the margin off.
3. A pixel's evidence is its patch's, not its own: the distances to the aligned templates are
   averaged over its ``patch_px``² patch, so print and texture count by their shape (a shifted
   mark matches nothing) and noise averages out. Where the two templates differ too little in
   that patch to decide (a light paper on a paper of a near shade), the average is taken over
   the ``wide_patch_px``² patch, at a margin as much smaller as its noise is. Where the templates
   are flat there and the wide distances still do not decide, the wide patch's mean colour does
   (``mean_colour_share``): the mean of |noise + shade| all but hides a shade of a few grey
   levels a channel under sigma-8 noise; a mean colour averages the noise out.
4. A pixel votes for X only if it looks like X (its patch's median distance within X's
   tolerance), the templates differ there (contrast >= ``min_template_contrast``, or
   ``min_wide_contrast`` over the wide patch), and X is nearer by ``vote_margin``. Pixels of a
   third object match neither and do not vote: the robot's own links (``occluder_mask``), and
   any pixel that the colours seen just around the pair explain about as well — an arm that
   reaches across the pair shows beyond it too — or a colour seen over either object's own
   pixels where its fitted template does not explain them (a bar lying within the pair shows
   over a sheet's print it hides), but none that either template shows.
5. Votes count only where they are spatially coherent (they survive a morphological opening of
   ``coherence_px``), and a side of the pair has evidence when its coherent votes reach
   ``min_side_votes_px`` pixels and ``min_side_fraction`` of all coherent votes. A one-way
   verdict (one side seen, the other not) is conclusive only if what could be the other side
   is less than a side needs: the pixels that matched both templates without deciding, and
   those where the two templates look alike (near shades, the other side may show there
   unseen), as coherent as votes, and the other side's votes before the opening (a thin strip of it: less
   than ``other_side_share`` of a side's need, as the opening and the margin eat most of one),
   and as few pixels that match neither over their patch but look like the other side one by
   one, in pairs (a strip two pixels wide beside a third body, whose patches are mostly it).
6. A mutual verdict is looked at again: each side's votes must also stand against the other
   template at every shift up to ``boundary_margin_px`` — the other's patch farther by the
   margin at its best shift. A template only its plain pixels could align may be two pixels
   off its print, and then each edge of a mark on the top sheet matches the print or paper of
   the sheet beneath it better than the top sheet's own template: votes for a side that does
   not show. A side that falls leaves the verdict one-way but inconclusive: the first look
   saw it. (Only mutual verdicts pay for the 25 shifted distances; mean-colour votes, cast
   where the templates are flat, have no print to be shifted off.) With ``mutual_depth_px``,
   each side must also show deeper than that inside the other's region, or the verdict is not
   conclusive: a region too big at one end lays a strip of what lies beside it along its edge.
7. A side seen must look like its object as a whole: its votes' mean colour within
   ``side_colour_share`` of the two templates' mean distance over those votes (plus
   ``mean_colour_floor``) from its own template's. A patch votes for the nearer template; a
   third body of a pale grey that lies nearer one of two near shades than the other does so,
   patch by patch, but its mean sits as far from that shade as the shades are apart. A side
   that falls leaves the verdict to the other side, inconclusive.

All colour distances are L1 over RGB in grey levels, as in the paper, saturated at 255: every
threshold lies below that, so the saturation never changes a decision. Step 2 is
perception.template_fit, step 4's colours around the pair perception.surroundings, and the
distances perception.colour; this module holds the contract and the votes.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import cv2
import numpy as np

from perception import colour, surroundings, template_fit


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


# The near patch's sums are 16-bit integers: 255 x 11² < 2^15.
PATCH_PX_MAX = 11

@dataclass(frozen=True)
class HierarchyParams:
    """Thresholds of the estimator. Distances are L1 over RGB in grey levels, saturated at 255.

    boundary_margin_px:    pixels this close to either region's edge do not vote, and each
                           template may be misregistered by this much: shifts up to it are tried
                           [px]. Default 2, a tracker's typical error.
    match_tolerance:       the tolerance of a template whose object shows too few pixels of its
                           own to measure one (a lid inside the pot's region). Default 90: sensor
                           noise of sigma 8 per channel stays below ~50.
    min_template_contrast: the two templates' mean distance over a pixel's patch must reach this
                           for the patch to decide (a whole number). Default 25.
    vote_margin:           the nearer template must be nearer, on the patch's mean, by at least
                           this (a whole number). Default 10 (a patch of 25 pixels of sigma-8
                           noise averages to within ~2).
    coherence_px:          side of the square opening applied to each side's votes [px];
                           isolated noisy votes vanish, surfaces of contact stay. Default 3.
    min_overlap_px:        a usable overlap smaller than this is too small to judge: the
                           verdict is inconclusive (with no usable pixel at all, it is contact:
                           independent, the paper's "Independent or Contiguous") [px]. Default 20.
    min_side_votes_px:     coherent votes one side needs to count as evidence [px]. Default 15.
    min_side_fraction:     ... and the share of all coherent votes it needs. Default 0.03.
    other_side_share:      a one-way verdict is inconclusive when the other side's votes before
                           the opening reach this share of what a side needs. Default 0.7.
    min_gain_samples:      pixels an object must show of its own to measure its gain, shift and
                           tolerance. Default 30.
    max_gain_samples:      at most this many pixels per object are read for them. Default 400.
    max_edge_samples:      ... and at most this many along its outline, for its shift. Default
                           200: 100 and 800 aligned as many templates on the rendered sets.
    gain_candidates:       single-pixel gains tried as the scene's light. Default 16.
    gain_inlier_tolerance: a pixel is explained by a gain if image and lit template differ by at
                           most this; tighter than match_tolerance, so that a grey arm is not
                           mistaken for a coloured sheet under a strong colour cast. Default 45.
    gain_limits:           the light gain (image / template, per channel) is clipped to this
                           range: templates come from the same scene, whose light changes by
                           tens of percent, not by factors. Default (0.6, 1.6).
    patch_px:              side of the patch a pixel's evidence is averaged over (odd, 3 to
                           PATCH_PX_MAX = 11) [px]. Default 5.
    wide_patch_px:         side of the patch where the templates differ little (odd, >=
                           patch_px) [px]. Default 15.
    min_wide_contrast:     the templates' mean distance over the wide patch must reach this.
                           Default 10: near shades of one paper, 13–36 apart, still decide.
    tolerance_factor:      a template's tolerance is this times the median distance of its own
                           pixels that its gain explains. Default 1.5.
    min_match_tolerance:   ... and at least this. Default 30.
    borrowed_tolerance:    a template its own pixels measure no tolerance for is matched up to
                           this times the other's measured one (0: match_tolerance stands).
                           Default 1.5: at match_tolerance a pale grey bar 53 grey levels from a
                           hidden pale sheet passed for it.
    shift_gain:            a template is shifted only if that lowers the mean cost of its own
                           and outline pixels by at least this (template_fit.fit_template): noise
                           does not move it. Default 0.5.
    surroundings_px:       the ring, (first, last) pixels beyond both regions, whose colours are
                           those of a third object [px]. Default (6, 14): past a misregistered
                           edge, and near enough to see an arm that reaches across.
    palette_size:          at most this many colours stand for the ring, and as many for what
                           lies over each object's own pixels (0: no third-object test).
                           Default 4.
    palette_tolerance:     a ring colour stands for the ring's samples this near it. Default 40.
    palette_share:         ... and must stand for at least this share of them. Default 0.02.
    palette_samples:       at most this many ring pixels are read for it. Default 160.
    mean_colour_share:     where the templates are flat over the near patch and the wide
                           patch's distances do not decide, the image's mean colour over the
                           wide patch votes for X when it is nearer X's mean colour than the
                           other's by this share of the two means' distance, and within this
                           share of it from X's (0: no such votes). Default 0.5.
    mean_colour_floor:     ... and nearer by at least this (noise and light errors) [grey
                           levels]. Default 4.
    side_colour_share:     a side seen counts only if its votes' mean colour is within this
                           share of the two templates' mean distance over them, plus
                           mean_colour_floor, from its own template's (0: no such test).
                           Default 0.5: of 4,626 sides seen in the rendered sets of seeds 7,
                           2026 and 99, one right side fell (11 grey levels from its template,
                           the two 5 apart over its votes) and the three wrong ones, a grey bar
                           taken for one of two near shades (19-23 from it, 21-26 apart).
    mutual_depth_px:       a mutual verdict is conclusive only if each side shows, in as many
                           votes as a side needs, deeper than this inside the other's region
                           [px]. Default 0 (any depth: regions off by at most the margin); a
                           tracked region can be off by more at one end — a sleeve's mouth 4 px
                           past the real one laid a strip of the card under it along its edge,
                           seen "over" it (executive.eye's checks ask for 3).
    """

    boundary_margin_px: int = 2
    match_tolerance: float = 90.0
    min_template_contrast: float = 25.0
    vote_margin: float = 10.0
    coherence_px: int = 3
    min_overlap_px: int = 20
    min_side_votes_px: int = 15
    min_side_fraction: float = 0.03
    min_gain_samples: int = 30
    max_gain_samples: int = 400
    max_edge_samples: int = 200
    gain_candidates: int = 16
    gain_inlier_tolerance: float = 45.0
    gain_limits: tuple[float, float] = (0.6, 1.6)
    patch_px: int = 5
    wide_patch_px: int = 15
    min_wide_contrast: float = 10.0
    tolerance_factor: float = 1.5
    min_match_tolerance: float = 30.0
    shift_gain: float = 0.5
    surroundings_px: tuple[int, int] = (6, 14)
    palette_size: int = 4
    palette_tolerance: float = 40.0
    palette_share: float = 0.02
    palette_samples: int = 160
    other_side_share: float = 0.7
    borrowed_tolerance: float = 1.5
    mean_colour_share: float = 0.5
    mean_colour_floor: float = 4.0
    side_colour_share: float = 0.5
    mutual_depth_px: int = 0

    def __post_init__(self) -> None:
        for name in ("boundary_margin_px", "coherence_px", "min_overlap_px", "min_side_votes_px",
                     "min_gain_samples", "max_gain_samples", "max_edge_samples", "gain_candidates", "patch_px",
                     "wide_patch_px", "palette_size", "palette_samples", "mutual_depth_px"):
            value = getattr(self, name)
            if not isinstance(value, (int, np.integer)) or value < 0:
                raise ValueError(f"HierarchyParams.{name} must be a non-negative int, got {value!r}")
        for name in ("patch_px", "wide_patch_px"):
            value = getattr(self, name)
            if value < 3 or value % 2 == 0:
                raise ValueError(f"HierarchyParams.{name} must be an odd int of at least 3, got {value!r}")
        if self.patch_px > PATCH_PX_MAX:
            raise ValueError(f"HierarchyParams.patch_px must be at most {PATCH_PX_MAX} (its sums are 16-bit "
                             f"integers), got {self.patch_px!r}")
        if self.wide_patch_px < self.patch_px:
            raise ValueError(f"HierarchyParams.wide_patch_px must be at least patch_px ({self.patch_px}), "
                             f"got {self.wide_patch_px}")
        first_px, last_px = self.surroundings_px
        if not 0 <= first_px < last_px:
            raise ValueError(f"HierarchyParams.surroundings_px must be (first, last) with 0 <= first < last, "
                             f"got {self.surroundings_px!r}")
        for name in ("match_tolerance", "min_template_contrast", "vote_margin",
                     "gain_inlier_tolerance", "min_wide_contrast", "min_match_tolerance",
                     "palette_tolerance"):
            value = getattr(self, name)
            if not 0.0 <= float(value) <= 255.0:
                raise ValueError(f"HierarchyParams.{name} must be in [0, 255], got {value!r}")
        for name in ("min_template_contrast", "vote_margin"):
            value = getattr(self, name)
            if not float(value).is_integer():
                raise ValueError(f"HierarchyParams.{name} must be a whole number of grey levels (the near "
                                 f"patch compares integer sums), got {value!r}")
        if self.match_tolerance + self.vote_margin > 255.0:
            raise ValueError(
                "HierarchyParams.match_tolerance + vote_margin must be at most 255 (distances are "
                f"saturated there), got {self.match_tolerance} + {self.vote_margin}")
        for name in ("min_side_fraction", "other_side_share", "mean_colour_share", "side_colour_share"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"HierarchyParams.{name} must be in [0, 1], got {value!r}")
        for name in ("borrowed_tolerance", "mean_colour_floor"):
            value = getattr(self, name)
            if not value >= 0.0:
                raise ValueError(f"HierarchyParams.{name} must be non-negative, got {value!r}")
        if not self.tolerance_factor > 0.0:
            raise ValueError(f"HierarchyParams.tolerance_factor must be positive, got {self.tolerance_factor!r}")
        low, high = self.gain_limits
        if not 0.0 < low <= 1.0 <= high:
            raise ValueError(
                f"HierarchyParams.gain_limits must satisfy 0 < low <= 1 <= high, got {self.gain_limits!r}")


@dataclass(frozen=True)
class HierarchyResult:
    """The estimated relation and the evidence behind it. Pixel counts are in [px].

    overlap_px:  |R_A ∩ R_B|, each region moved by its template's shift, before trimming the
                 boundary.
    usable_px:   overlap pixels farther than the margin from both edges.
    votes_a_px / votes_b_px: coherent votes for A (A visible) and B (B visible).
    ignored_px:  overlap pixels that did not vote, by reason (keys: the PixelLabel names
                 boundary, alike, neither, ambiguous, incoherent).
    conclusive:  False when the overlap was large enough but no side had evidence (the relation
                 is then the plain majority of whatever votes there were, or independent), or
                 when one side had evidence and as many pixels as a side needs could be the
                 other (undecided, alike, its votes too thin to be coherent, or a strip of
                 it beside a third body); the relation is then the side seen. Also False
                 for a mutual verdict a side of which does not show deeper than
                 mutual_depth_px inside the other's region.
    gain_a / gain_b: per-channel light gain (image / template) applied to each template.
    shift_a_yx / shift_b_yx: the shift each template was compared at (its pixel (y + dy, x + dx)
                 with the frame's (y, x)) [px].
    tolerance_a / tolerance_b: the patch distance up to which each template was matched.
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
    shift_a_yx: tuple[int, int] = (0, 0)
    shift_b_yx: tuple[int, int] = (0, 0)
    tolerance_a: float = 0.0
    tolerance_b: float = 0.0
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
    margin), apart from samples of each object's own pixels and outline (its light, shift and
    tolerance) and of a ring around both regions (the colours of what surrounds them).
    """
    _check_inputs(image, view_a, view_b)
    if occluder_mask is not None and (occluder_mask.shape != image.shape[:2] or occluder_mask.dtype != bool):
        raise ValueError(f"occluder_mask must be a bool array of shape {image.shape[:2]}, got "
                         f"{occluder_mask.dtype} {occluder_mask.shape}")
    if _bounding_box(view_a.mask & view_b.mask) is None:
        return _no_overlap_result()

    palette = surroundings.palette(image, view_a.mask | view_b.mask, occluder_mask, params)
    all_own_a = template_fit.own_samples(view_a, view_b.mask, params.max_gain_samples)
    all_own_b = template_fit.own_samples(view_b, view_a.mask, params.max_gain_samples)
    own_a = template_fit.beyond_palette(all_own_a, image, palette, params)
    own_b = template_fit.beyond_palette(all_own_b, image, palette, params)
    gain_a, gain_b = template_fit.light_gains(image, ((view_a, own_a), (view_b, own_b)), params)
    # The own samples' 3x3 mean colours: what the light's second read and the colours over them read.
    own_means_a, own_means_b = colour.patch_means(image, all_own_a), colour.patch_means(image, all_own_b)
    if len(palette):  # the palette's tolerance may have cut into the sheets' noise: read the light again
        nearer_a = template_fit.nearer_template_than_palette(all_own_a, own_means_a, view_a, gain_a, palette,
                                                             params.vote_margin)
        nearer_b = template_fit.nearer_template_than_palette(all_own_b, own_means_b, view_b, gain_b, palette,
                                                             params.vote_margin)
        if not all(map(np.array_equal, nearer_a + nearer_b, own_a + own_b)):  # rows and columns alike
            own_a, own_b = nearer_a, nearer_b
            gain_a, gain_b = template_fit.light_gains(image, ((view_a, own_a), (view_b, own_b)), params)
    outline_a = template_fit.outline_samples(image, view_a, view_b.mask, all_own_a, palette, params)
    outline_b = template_fit.outline_samples(image, view_b, view_a.mask, all_own_b, palette, params)
    fit_a = template_fit.fit_template(image, view_a, own_a, gain_a, params, outline_a, palette)
    fit_b = template_fit.fit_template(image, view_b, own_b, gain_b, params, outline_b, palette)
    fit_a, fit_b = (template_fit.borrow_tolerance(fit_a, fit_b, params),
                    template_fit.borrow_tolerance(fit_b, fit_a, params))
    # A region is misregistered with its template, so it moves with the shift its print was
    # aligned by: two regions each off by 2 px along a diagonal put an edge 2.8 px off, past the margin.
    margin = params.boundary_margin_px
    boxed = _overlap_in_box((view_a.mask, fit_a.shift_yx), (view_b.mask, fit_b.shift_yx), margin)
    if boxed is None:  # the regions only touched, and their shifts part them
        return _no_overlap_result()
    overlap_crop, (y0, y1, x0, x1), overlap_px = boxed
    crop = np.s_[y0:y1, x0:x1]
    usable = _erode(overlap_crop, margin)
    lit_a = colour.lit_planes(colour.window(view_a.appearance, (y0, y1, x0, x1), fit_a.shift_yx), fit_a.gain)
    lit_b = colour.lit_planes(colour.window(view_b.appearance, (y0, y1, x0, x1), fit_b.shift_yx), fit_b.gain)
    pixels = colour.planes(image[crop])
    occluder = None if occluder_mask is None else occluder_mask[crop]
    distances = (colour.distance(pixels, lit_a), colour.distance(pixels, lit_b))
    contrast = colour.distance(lit_a, lit_b)
    over = (surroundings.over_own_pixels(view_a, view_b, all_own_a, own_means_a, fit_a, fit_b, palette,
                                         occluder_mask, params),
            surroundings.over_own_pixels(view_b, view_a, all_own_b, own_means_b, fit_b, fit_a, palette,
                                         occluder_mask, params))
    palette_distance = surroundings.palette_distance(pixels, np.vstack([palette, *over]))

    def classify_and_decide(rivals=None):
        masks, raw_a_px, raw_b_px = _classify(overlap_crop, usable, distances, contrast,
                                              (fit_a.tolerance, fit_b.tolerance), params, occluder,
                                              palette_distance, rivals, (pixels, lit_a, lit_b))
        count = {label: cv2.countNonZero(mask) for label, mask in masks.items()}
        # Pixels that cannot say which object shows, in a patch a side's vote could fill: what a
        # one-way verdict cannot rule out.
        undecided = cv2.bitwise_or(masks[PixelLabel.AMBIGUOUS], masks[PixelLabel.ALIKE])
        undecided_px = cv2.countNonZero(_open(undecided, params.coherence_px))
        votes = (overlap_px - count[PixelLabel.BOUNDARY], count[PixelLabel.VOTE_A], count[PixelLabel.VOTE_B])
        raw = (raw_a_px, raw_b_px)
        relation, conclusive = _decide(*votes, raw, undecided_px, params)
        if conclusive and relation in (Relation.ONE_WAY_UP, Relation.ONE_WAY_DOWN):
            # Only a sure one-way verdict can be made unsure by a strip of its unseen side.
            unseen = 1 if relation is Relation.ONE_WAY_UP else 0
            beside = [0, 0]
            beside[unseen] = _beside_third_body(masks[PixelLabel.NEITHER], distances[unseen], distances[1 - unseen],
                                                (fit_a.tolerance, fit_b.tolerance)[unseen], palette_distance,
                                                occluder, params)
            relation, conclusive = _decide(*votes, raw, undecided_px, params, (beside[0], beside[1]))
        return masks, count, (relation, conclusive)

    masks, count, (relation, conclusive) = classify_and_decide()
    if relation is Relation.MUTUAL:
        # Both sides show, says a first look; each side's votes must also stand against the
        # other template shifted by up to the margin — a mark of the top sheet's print,
        # misregistered by two pixels, lands beside a mark of the sheet under it.
        box = (y0, y1, x0, x1)
        masks, count, (relation, conclusive) = classify_and_decide(
            (_shifted_distances(pixels, view_b.appearance, box, fit_b, margin),
             _shifted_distances(pixels, view_a.appearance, box, fit_a, margin)))
        # Both sides seen at first, one at the second look: which is not known.
        conclusive = conclusive and relation is Relation.MUTUAL
        if relation is Relation.MUTUAL and conclusive and params.mutual_depth_px > 0:
            # Each side must also show beyond a misplaced edge of the other's region, as given and
            # as moved by its shift: a region too big at one end is not off by one translation, and
            # the shift that lines up its other edges carries the bad end farther out.
            needed = _side_needs(count[PixelLabel.VOTE_A] + count[PixelLabel.VOTE_B], params)
            depth_px = params.mutual_depth_px
            conclusive = min(_votes_deep_inside(masks[PixelLabel.VOTE_A], view_b.mask, fit_b.shift_yx, box, depth_px),
                             _votes_deep_inside(masks[PixelLabel.VOTE_B], view_a.mask, fit_a.shift_yx, box, depth_px)) \
                >= needed
    if conclusive and params.side_colour_share > 0.0:
        relation, conclusive = _sides_that_look_like_themselves(
            relation, masks, (pixels, lit_a, lit_b), params)

    labels = np.zeros(usable.shape, np.uint8)
    for label, mask in masks.items():  # disjoint masks
        cv2.add(labels, int(label), dst=labels, mask=mask)
    usable_px = overlap_px - count[PixelLabel.BOUNDARY]
    return HierarchyResult(
        relation=relation, overlap_px=overlap_px, usable_px=usable_px,
        votes_a_px=count[PixelLabel.VOTE_A], votes_b_px=count[PixelLabel.VOTE_B],
        ignored_px={label.name.lower(): count[label] for label in _IGNORED_LABELS},
        conclusive=conclusive,
        gain_a=_rgb(fit_a.gain), gain_b=_rgb(fit_b.gain),
        shift_a_yx=fit_a.shift_yx, shift_b_yx=fit_b.shift_yx,
        tolerance_a=fit_a.tolerance, tolerance_b=fit_b.tolerance,
        labels=labels, origin_yx=(int(y0), int(x0)))


def _classify(overlap: np.ndarray, usable: np.ndarray, distances: tuple[np.ndarray, np.ndarray],
              contrast: np.ndarray, tolerances: tuple[float, float], params: HierarchyParams,
              occluder: np.ndarray | None = None,
              surroundings: np.ndarray | None = None,
              rivals: tuple[list[np.ndarray], list[np.ndarray]] | None = None,
              planes: tuple[colour.Planes, colour.Planes, colour.Planes] | None = None,
              ) -> tuple[dict[PixelLabel, np.ndarray], int, int]:
    """Split the overlap into disjoint uint8 (0/255) masks, one per PixelLabel but OUTSIDE.

    distances: each pixel's L1 distance to the lit templates A and B; contrast: the templates'
    distance to each other (uint8 each); tolerances: the largest patch-mean distance at which A,
    and B, are matched; occluder: bool, pixels that match neither; surroundings: each pixel's
    distance to the colours around the pair (uint8), or None: a pixel they explain about as
    well as the nearer template (within vote_margin) matches neither — a third body reaching
    over the pair looks like itself beyond it too; rivals: for A's votes B's distances, for B's
    A's, at each shift up to the margin, or None — a side votes only where, at every one of
    those shifts, the other template's patch is farther by the margin too; planes: the frame's
    and the lit templates' colour planes, for mean colours (None: none are compared).

    A pixel's evidence is the mean over the matched pixels of its patch_px² patch; where that
    does not decide (the templates differ too little there: a light paper on a paper of a near
    shade), the mean over its wide_patch_px² patch, at a margin as much smaller as the noise of
    a wider mean is; where the templates are flat over the near patch and that does not decide
    either, the wide patch's mean colour (_mean_colour_votes).

    Also returns the votes for A and for B before the coherence opening [px].
    """
    # Masks are OpenCV's 0/255 uint8 throughout; each step is a function of its own, so that its
    # intermediates are freed when it returns (a frame's fresh pages cost as much as the arithmetic).
    distance_a, distance_b = distances
    matched_a = _matched(distance_a, tolerances[0], params.patch_px)
    matched_b = _matched(distance_b, tolerances[1], params.patch_px)
    pool = _pool(matched_a, matched_b, usable, distances, params, occluder, surroundings)
    sharp, raw_a, raw_b = _near_votes(pool, usable, distances, contrast, (matched_a, matched_b), params, rivals)
    del matched_a, matched_b
    # The wide patches, only where the near ones leave something: most pairs need none.
    contrasted = sharp
    if cv2.countNonZero(cv2.subtract(usable, sharp)) or \
            cv2.countNonZero(cv2.subtract(pool, cv2.bitwise_or(raw_a, raw_b))):
        contrasted, raw_a, raw_b = _wide_votes(pool, usable, sharp, (raw_a, raw_b), distances, contrast,
                                               tolerances, params, rivals, planes)
    votes_a = _open(raw_a, params.coherence_px)
    votes_b = _open(raw_b, params.coherence_px)
    # The masks are disjoint by construction: usable lies in the overlap, the pool in the usable
    # pixels, the votes in the pool and the opened votes in the raw ones, so that a saturating
    # subtraction of 0/255 masks is "and not".
    neither = cv2.bitwise_and(usable, contrasted)
    ambiguous = cv2.bitwise_and(pool, contrasted)
    incoherent = cv2.subtract(raw_a, votes_a)
    masks = {
        PixelLabel.BOUNDARY: cv2.subtract(overlap, usable),
        PixelLabel.ALIKE: cv2.subtract(usable, contrasted),
        PixelLabel.NEITHER: cv2.subtract(neither, pool, dst=neither),
        PixelLabel.AMBIGUOUS: cv2.subtract(cv2.subtract(ambiguous, raw_a, dst=ambiguous), raw_b, dst=ambiguous),
        PixelLabel.INCOHERENT: cv2.bitwise_or(incoherent, cv2.subtract(raw_b, votes_b), dst=incoherent),
        PixelLabel.VOTE_A: votes_a,
        PixelLabel.VOTE_B: votes_b,
    }
    return masks, cv2.countNonZero(raw_a), cv2.countNonZero(raw_b)


def _matched(distance: np.ndarray, tolerance: float, patch_px: int) -> np.ndarray:
    """Where a template is matched (0/255): its patch's median distance within tolerance
    (noise-proof), and the pixel's own within twice it (a pixel of a third body beside the
    sheet does not pass for its neighbours)."""
    return _and_into(_mostly(_at_most(distance, tolerance), patch_px), _at_most(distance, 2 * tolerance))


def _and_into(mask: np.ndarray, *others: np.ndarray) -> np.ndarray:
    """``mask`` and each of ``others`` (0/255), written into ``mask``: a fresh frame-sized
    array costs its pages' first touch, as much as the arithmetic."""
    for other in others:
        cv2.bitwise_and(mask, other, dst=mask)
    return mask


def _pool(matched_a: np.ndarray, matched_b: np.ndarray, usable: np.ndarray,
          distances: tuple[np.ndarray, np.ndarray], params: HierarchyParams,
          occluder: np.ndarray | None, surroundings: np.ndarray | None) -> np.ndarray:
    """The usable pixels that may vote (0/255): matched by a template, not the robot's own links,
    and not explained by the colours around the pair about as well as by the nearer template."""
    pool = _and_into(cv2.bitwise_or(matched_a, matched_b), usable)
    if occluder is not None:
        cv2.subtract(pool, _u8(occluder), dst=pool)
    if surroundings is not None:
        # Saturated at 255, the sum compares the same: no distance exceeds 255.
        nearer = cv2.min(*distances)
        cv2.add(nearer, int(params.vote_margin), dst=nearer)
        cv2.subtract(pool, _mostly(cv2.compare(surroundings, nearer, cv2.CMP_LE), params.patch_px), dst=pool)
    return pool


def _near_votes(pool: np.ndarray, usable: np.ndarray, distances: tuple[np.ndarray, np.ndarray],
                contrast: np.ndarray, matched: tuple[np.ndarray, np.ndarray], params: HierarchyParams,
                rivals: tuple[list[np.ndarray], list[np.ndarray]] | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the templates' contrast over the near patch is sharp, and the votes for A and for B
    over it (0/255 each, before the opening).

    Patch sums against the thresholds times the count of summed pixels in each patch: the
    comparisons of patch means, without a division, in 16-bit integers (the thresholds are whole
    grey levels). The templates' contrast is theirs alone, summed over the usable pixels; the
    image's distances over the pool's. Sharp: the templates' mean contrast over the usable
    pixels reaches min_template_contrast, i.e. the sum of (contrast - min_template_contrast) over
    them is not negative."""
    patch_px = params.patch_px
    distance_a, distance_b = distances
    sharp = cv2.compare(_signed_pool_sum(usable, contrast, int(params.min_template_contrast), patch_px), 0,
                        cv2.CMP_GE)  # type: ignore[call-overload]
    near_margin = _patch_count(pool, patch_px, cv2.CV_16S)
    cv2.multiply(near_margin, int(params.vote_margin), dst=near_margin)
    near_difference = _signed_pool_sum(pool, distance_b, distance_a, patch_px)
    decided = cv2.bitwise_and(pool, sharp)
    # A votes where the sum of d_B - d_A reaches the margin's, B where it is at most minus it.
    raw_a = _and_into(cv2.compare(near_difference, near_margin, cv2.CMP_GE), decided, matched[0])
    cv2.add(near_difference, near_margin, dst=near_difference)
    raw_b = _and_into(cv2.compare(near_difference, 0, cv2.CMP_LE), decided, matched[1])  # type: ignore[call-overload]
    if rivals is not None:
        margin_sums = near_margin.astype(np.float32)
        raw_a = cv2.bitwise_and(raw_a, _u8(_stands_against_shifts(
            pool, _pool_sum(pool, distance_a, patch_px), rivals[0], patch_px, margin_sums)))
        raw_b = cv2.bitwise_and(raw_b, _u8(_stands_against_shifts(
            pool, _pool_sum(pool, distance_b, patch_px), rivals[1], patch_px, margin_sums)))
    return sharp, raw_a, raw_b


def _wide_votes(pool: np.ndarray, usable: np.ndarray, sharp: np.ndarray, raw: tuple[np.ndarray, np.ndarray],
                distances: tuple[np.ndarray, np.ndarray], contrast: np.ndarray, tolerances: tuple[float, float],
                params: HierarchyParams, rivals: tuple[list[np.ndarray], list[np.ndarray]] | None,
                planes: tuple[colour.Planes, colour.Planes, colour.Planes] | None,
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where the templates contrast over the near or the wide patch, and the votes for A and for
    B with those of the wide patches added where the near ones left the pool undecided (0/255
    each): the wide patch's mean distances, and where the templates are flat over the near patch
    and those do not decide either, the wide patch's mean colour (_mean_colour_votes)."""
    raw_a, raw_b = raw
    tolerance_a, tolerance_b = tolerances
    wide_usable_count, wide_contrast = _patch_sums(usable, (contrast,), params.wide_patch_px)
    soft = wide_contrast >= params.min_wide_contrast * wide_usable_count
    contrasted = cv2.bitwise_or(sharp, _u8(soft))
    undecided = soft & (pool > 0) & (cv2.bitwise_or(raw_a, raw_b) == 0)
    if not undecided.any():
        return contrasted, raw_a, raw_b
    wide_count, wide_a, wide_b = _patch_sums(pool, distances, params.wide_patch_px)
    wide_margin = (params.vote_margin * params.patch_px / params.wide_patch_px) * wide_count
    wide_difference = wide_b - wide_a
    wide_votes_a = undecided & (wide_a <= tolerance_a * wide_count) & (wide_difference >= wide_margin)
    wide_votes_b = undecided & (wide_b <= tolerance_b * wide_count) & (wide_difference <= -wide_margin)
    if rivals is not None:
        wide_votes_a &= _stands_against_shifts(pool, wide_a, rivals[0], params.wide_patch_px, wide_margin)
        wide_votes_b &= _stands_against_shifts(pool, wide_b, rivals[1], params.wide_patch_px, wide_margin)
    if planes is not None and params.mean_colour_share > 0.0:
        flat = undecided & (sharp == 0) & ~(wide_votes_a | wide_votes_b)
        mean_a, mean_b = _mean_colour_votes(pool, planes, wide_count, params)
        wide_votes_a |= flat & mean_a
        wide_votes_b |= flat & mean_b
    return contrasted, cv2.bitwise_or(raw_a, _u8(wide_votes_a)), cv2.bitwise_or(raw_b, _u8(wide_votes_b))


def _mean_colour_votes(pool: np.ndarray, planes: tuple[colour.Planes, colour.Planes, colour.Planes],
                       count: np.ndarray, params: HierarchyParams) -> tuple[np.ndarray, np.ndarray]:
    """Where the frame's mean colour over the pool pixels of each wide_patch_px² patch votes for
    A, and for B (bool each): with m_I, m_A, m_B the mean colours and d the L1 distance,
    d(m_I, m_B) - d(m_I, m_A) >= max(share x d(m_A, m_B), floor) and d(m_I, m_A) <= share x
    d(m_A, m_B) (for B, the same swapped) — compared as sums over the ``count`` pixels of each
    patch, float32 (exact: integers far below 2^24)."""
    pixels, lit_a, lit_b = planes
    residual_a = _summed_colour_distance(pool, pixels, lit_a, params.wide_patch_px)
    residual_b = _summed_colour_distance(pool, pixels, lit_b, params.wide_patch_px)
    apart = _summed_colour_distance(pool, lit_a, lit_b, params.wide_patch_px)
    share = params.mean_colour_share
    needed = np.maximum(share * apart, params.mean_colour_floor * count)
    return ((residual_b - residual_a >= needed) & (residual_a <= share * apart),
            (residual_a - residual_b >= needed) & (residual_b <= share * apart))


def _summed_colour_distance(pool: np.ndarray, first: colour.Planes, second: colour.Planes,
                            patch_px: int) -> np.ndarray:
    """Over each patch_px² patch, the L1 norm of the per-channel sums of first - second over the
    pool's pixels: count times the L1 distance of the two mean colours (float32)."""
    total = np.zeros(pool.shape, np.float32)
    for one, other in zip(first, second):
        total += np.abs(_signed_pool_sum(pool, one, other, patch_px, cv2.CV_32F))
    return total


def _shifted_distances(pixels: colour.Planes, appearance: np.ndarray, box: tuple[int, int, int, int],
                       fit: template_fit.TemplateFit, margin_px: int) -> list[np.ndarray]:
    """The frame's distance (uint8) to the lit template at its fitted shift plus every shift up
    to ``margin_px`` each way, over the box."""
    dy0, dx0 = fit.shift_yx
    return [colour.distance(pixels, colour.lit_planes(colour.window(appearance, box, (dy0 + dy, dx0 + dx)), fit.gain))
            for dy in range(-margin_px, margin_px + 1) for dx in range(-margin_px, margin_px + 1)]


def _stands_against_shifts(pool: np.ndarray, own_sum: np.ndarray, shifted: list[np.ndarray], patch_px: int,
                           margin_sums: np.ndarray) -> np.ndarray:
    """Where the rival's patch sum over the pool, at its best shift, exceeds the side's own
    (``own_sum``, _pool_sum of its distance) by the margin (``margin_sums``: the margin times
    each patch's count), bool."""
    best = None
    for distance in shifted:
        rival_sum = _pool_sum(pool, distance, patch_px)
        best = rival_sum if best is None else np.minimum(best, rival_sum)
    return best - own_sum >= margin_sums


def _mostly(mask_u8: np.ndarray, patch_px: int) -> np.ndarray:
    """Where the 0/255 mask holds for most of the patch_px² patch (0/255): for a condition
    ``d <= t``, where the patch's median of d is within t."""
    sum_255 = cv2.boxFilter(mask_u8, cv2.CV_16U, (patch_px, patch_px), normalize=False,
                            borderType=cv2.BORDER_REPLICATE)
    return cv2.compare(sum_255, 255 * ((patch_px * patch_px) // 2), cv2.CMP_GT)  # type: ignore[call-overload]


def _at_most(distance: np.ndarray, threshold: float) -> np.ndarray:
    """distance <= threshold (0/255) for a uint8 image: OpenCV's threshold, which compares
    integers with the threshold's floor — the same test."""
    return cv2.threshold(distance, threshold, 255, cv2.THRESH_BINARY_INV)[1]


def _u8(condition: np.ndarray) -> np.ndarray:
    """A bool array as a 0/255 uint8 mask, OpenCV's form."""
    return condition.view(np.uint8) * np.uint8(255)


def _decide(usable_px: int, votes_a: int, votes_b: int, raw: tuple[int, int], undecided_px: int,
            params: HierarchyParams, beside: tuple[int, int] = (0, 0)) -> tuple[Relation, bool]:
    """Relation from the vote counts; second value: whether the evidence was conclusive.

    raw: per side, its votes before the opening; undecided_px: ambiguous and alike pixels that
    survive the coherence opening; beside: per side, its pixels beside a third body (_beside_third_body). A
    side's thin evidence is the larger of its raw votes and its pixels beside. A one-way verdict
    says the other side does not show; it is inconclusive when as many pixels as a side needs
    could be that side: coherent pixels matching both templates or where the templates look
    alike, or other_side_share of it in the other side's thin evidence
    (a strip too thin to survive the opening: a file's lip seen from afar, a sheet's edge beside
    a bar). An overlap with usable pixels, but fewer than min_overlap_px, is inconclusive; its
    relation is the majority of the raw votes."""
    if usable_px == 0:  # contact: the regions meet within the margin
        return Relation.INDEPENDENT, True
    raw_a, raw_b = raw
    thin_a, thin_b = max(raw_a, beside[0]), max(raw_b, beside[1])
    needed = _side_needs(votes_a + votes_b, params)
    a_seen, b_seen = votes_a >= needed, votes_b >= needed
    other_needed = params.other_side_share * needed
    if usable_px >= params.min_overlap_px:
        if a_seen and b_seen:
            return Relation.MUTUAL, True
        if a_seen:
            return Relation.ONE_WAY_UP, undecided_px < needed and thin_b < other_needed
        if b_seen:
            return Relation.ONE_WAY_DOWN, undecided_px < needed and thin_a < other_needed
    # Too small an overlap, or too little coherent evidence: the plain majority of every vote cast.
    if raw_a == raw_b == 0:
        return Relation.INDEPENDENT, False
    return (Relation.ONE_WAY_UP if raw_a >= raw_b else Relation.ONE_WAY_DOWN), False


def _beside_third_body(neither: np.ndarray, own: np.ndarray, other: np.ndarray, tolerance: float,
                       surroundings: np.ndarray | None, occluder: np.ndarray | None, params: HierarchyParams) -> int:
    """Pixels matched by neither template over their patch that each look like one side (its
    distance ``own``, the other's ``other``, uint8) one by one: within its tolerance, nearer it
    than the other template by vote_margin, and than the colours around the pair; counted in
    pairs (a 2 px opening) [px]. A strip of a sheet two or three pixels wide beside a third body,
    whose patches are mostly that body. The robot's own links (occluder) are not such a strip."""
    candidates = neither if occluder is None else cv2.bitwise_and(neither, cv2.bitwise_not(_u8(occluder)))
    nearer = cv2.add(own, int(params.vote_margin))
    looks = cv2.bitwise_and(cv2.bitwise_and(candidates, _at_most(own, tolerance)),
                            cv2.compare(other, nearer, cv2.CMP_GE))
    if surroundings is not None:
        looks = cv2.bitwise_and(looks, cv2.compare(surroundings, nearer, cv2.CMP_GE))
    return cv2.countNonZero(_open(looks, 2))


def _sides_that_look_like_themselves(relation: Relation, masks: dict[PixelLabel, np.ndarray],
                                     planes: tuple[colour.Planes, colour.Planes, colour.Planes],
                                     params: HierarchyParams) -> tuple[Relation, bool]:
    """The verdict with each side it names kept only if its votes' mean colour m_I is near its
    own lit template's m_X: d(m_I, m_X) <= side_colour_share x d(m_X, m_Y) + mean_colour_floor
    (L1, means over the side's votes, m_Y the other template's). A side that falls leaves the
    relation to the side that stands (or as it was, if none does), inconclusive."""
    pixels, lit_a, lit_b = planes
    a_named = relation in (Relation.ONE_WAY_UP, Relation.MUTUAL)
    b_named = relation in (Relation.ONE_WAY_DOWN, Relation.MUTUAL)
    a_stands = not a_named or _looks_like(masks[PixelLabel.VOTE_A], pixels, lit_a, lit_b, params)
    b_stands = not b_named or _looks_like(masks[PixelLabel.VOTE_B], pixels, lit_b, lit_a, params)
    if a_stands and b_stands:
        return relation, True
    if relation is Relation.MUTUAL and (a_stands or b_stands):
        return (Relation.ONE_WAY_UP if a_stands else Relation.ONE_WAY_DOWN), False
    return relation, False


def _looks_like(votes: np.ndarray, pixels: colour.Planes, lit_own: colour.Planes, lit_other: colour.Planes,
                params: HierarchyParams) -> bool:
    """Whether the frame's mean colour over the votes (0/255) is near the own template's, as
    _sides_that_look_like_themselves says."""
    count = cv2.countNonZero(votes)
    masked = np.empty_like(votes)

    def mean(colour_planes: colour.Planes) -> np.ndarray:
        # A sum over the masked planes: several times faster than cv2.mean's masked pass.
        return np.array([cv2.sumElems(cv2.bitwise_and(plane, votes, dst=masked))[0]
                         for plane in colour_planes]) / max(count, 1)
    own = mean(lit_own)
    return float(colour.l1(mean(pixels) - own)) <= \
        params.side_colour_share * float(colour.l1(own - mean(lit_other))) + params.mean_colour_floor


def _side_needs(total_votes_px: int, params: HierarchyParams) -> float:
    """The coherent votes a side needs to count as seen: min_side_votes_px, and min_side_fraction
    of all coherent votes [px]."""
    return max(params.min_side_votes_px, params.min_side_fraction * total_votes_px)


def _votes_deep_inside(votes: np.ndarray, other_mask: np.ndarray, other_shift_yx: tuple[int, int],
                       box: tuple[int, int, int, int], depth_px: int) -> int:
    """How many of the votes (0/255, over the box (y0, y1, x0, x1) of the frame) lie farther than
    depth_px inside the other region (HxW bool) both as given and as moved by its shift: their
    intersection's erosion by a (2d+1) square, taken over the box grown by d so that only the
    region's own edges count (the frame's edge is one)."""
    y0, y1, x0, x1 = box
    height, width = other_mask.shape
    top, bottom = max(y0 - depth_px, 0), min(y1 + depth_px, height)
    left, right = max(x0 - depth_px, 0), min(x1 + depth_px, width)
    region = _shifted_mask(other_mask, other_shift_yx, (top, bottom, left, right)) & other_mask[top:bottom, left:right]
    grown = cv2.compare(region.view(np.uint8), 0, cv2.CMP_GT)  # type: ignore[call-overload]
    deep = _erode(grown, depth_px)[y0 - top:y1 - top, x0 - left:x1 - left]
    return cv2.countNonZero(cv2.bitwise_and(votes, deep))


def _overlap_in_box(region_a: tuple[np.ndarray, tuple[int, int]], region_b: tuple[np.ndarray, tuple[int, int]],
                    margin_px: int) -> tuple[np.ndarray, tuple[int, int, int, int], int] | None:
    """R_A ∩ R_B, each region (HxW bool) moved by its shift (_shifted_mask, each way at most
    margin_px), over the overlap's bounding box grown by the margin: the overlap there (0/255
    uint8), the box (y0, y1, x0, x1) and the overlap's size [px]; None if it is empty.

    Taken over the regions' boxes grown by twice the margin, which hold the overlap's box grown
    by the margin (a shift moves a region's box by at most the margin), not over the frame."""
    height, width = region_a[0].shape
    search = [0, height, 0, width]
    for mask, _ in (region_a, region_b):
        left, top, box_width, box_height = cv2.boundingRect(mask.view(np.uint8))
        search = [max(search[0], top - 2 * margin_px), min(search[1], top + box_height + 2 * margin_px),
                  max(search[2], left - 2 * margin_px), min(search[3], left + box_width + 2 * margin_px)]
    sy0, sy1, sx0, sx1 = search
    if sy0 >= sy1 or sx0 >= sx1:
        return None
    overlap = _shifted_mask(*region_a, (sy0, sy1, sx0, sx1)) & _shifted_mask(*region_b, (sy0, sy1, sx0, sx1))
    bounds = _bounding_box(overlap)
    if bounds is None:
        return None
    left, top, box_width, box_height = bounds
    y0, y1 = max(sy0 + top - margin_px, 0), min(sy0 + top + box_height + margin_px, height)
    x0, x1 = max(sx0 + left - margin_px, 0), min(sx0 + left + box_width + margin_px, width)
    overlap_box = cv2.compare(overlap[y0 - sy0:y1 - sy0, x0 - sx0:x1 - sx0].view(np.uint8), 0,
                              cv2.CMP_GT)  # type: ignore[call-overload]
    return overlap_box, (y0, y1, x0, x1), cv2.countNonZero(overlap_box)


def _bounding_box(mask: np.ndarray) -> tuple[int, int, int, int] | None:
    """(left, top, width, height) of the bool mask's pixels [px], or None if it has none."""
    left, top, width, height = cv2.boundingRect(mask.view(np.uint8))
    return None if width == 0 else (left, top, width, height)


def _shifted_mask(mask: np.ndarray, shift_yx: tuple[int, int], box: tuple[int, int, int, int]) -> np.ndarray:
    """The region as its template, compared at ``shift_yx``, lies on the frame, over the box
    (y0, y1, x0, x1): mask[y + dy, x + dx] at (y, x), its edge rows and columns repeated beyond
    the frame (bool)."""
    return colour.window(mask.view(np.uint8), box, shift_yx).view(bool)


def _rgb(gain: np.ndarray) -> tuple[float, float, float]:
    return float(gain[0]), float(gain[1]), float(gain[2])


def _no_overlap_result() -> HierarchyResult:
    return HierarchyResult(relation=Relation.INDEPENDENT, overlap_px=0, usable_px=0, votes_a_px=0,
                           votes_b_px=0, ignored_px={label.name.lower(): 0 for label in _IGNORED_LABELS},
                           conclusive=True, gain_a=(1.0, 1.0, 1.0), gain_b=(1.0, 1.0, 1.0))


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


def _patch_count(pool: np.ndarray, patch_px: int, depth: int = cv2.CV_32F) -> np.ndarray:
    """How many pixels of each pixel's patch_px² patch are in the ``pool`` (0/255), float32 (or
    ``depth``: cv2.CV_16U or cv2.CV_16S for a patch of at most PATCH_PX_MAX a side)."""
    return cv2.boxFilter(cv2.bitwise_and(pool, 1), depth, (patch_px, patch_px), normalize=False,  # type: ignore[call-overload]
                         borderType=cv2.BORDER_CONSTANT)


def _patch_sums(pool: np.ndarray, images: tuple[np.ndarray, ...],
                patch_px: int) -> tuple[np.ndarray, ...]:
    """Over each pixel's patch_px² patch: how many of its pixels are in the ``pool`` (0/255), and
    each uint8 image's sum over them (float32 each, exact: integers far below 2^24) — so that
    their mean >= t is sum >= t x count."""
    return (_patch_count(pool, patch_px), *(_pool_sum(pool, image, patch_px) for image in images))


def _pool_sum(pool: np.ndarray, image: np.ndarray, patch_px: int) -> np.ndarray:
    """Over each pixel's patch_px² patch, the uint8 image's sum over the pixels in the ``pool``
    (0/255), float32 (exact: integers far below 2^24)."""
    return cv2.boxFilter(cv2.bitwise_and(image, pool), cv2.CV_32F, (patch_px, patch_px), normalize=False,
                         borderType=cv2.BORDER_CONSTANT)


def _signed_pool_sum(pool: np.ndarray, minuend: np.ndarray, subtrahend: np.ndarray | int, patch_px: int,
                     depth: int = cv2.CV_16S) -> np.ndarray:
    """Over each pixel's patch_px² patch, the sum of minuend - subtrahend (uint8 images, or a
    whole number) over the pixels in the ``pool`` (0/255): 16-bit signed (|sum| <= 255 x
    PATCH_PX_MAX² < 2^15), or ``depth`` (cv2.CV_32F for a wider patch)."""
    signed = cv2.subtract(minuend, subtrahend, mask=pool, dtype=cv2.CV_16S)  # type: ignore[arg-type]
    return cv2.boxFilter(signed, depth, (patch_px, patch_px), dst=signed if depth == cv2.CV_16S else None,
                         normalize=False, borderType=cv2.BORDER_CONSTANT)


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
