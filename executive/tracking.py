"""Regions from the camera, as the paper gets them: each region's template and pose are taken
once at t = 0 (the paper's given R(0) and pose), then followed frame by frame — planar objects
by the particle filter, moved by the holding hand's motion from the robot's own kinematics,
deformable ones (the egg) by graph cuts seeded with their last region.

The simulator is read at t = 0 only, for what the paper assumes given; after that the regions
come from frames and the robot's joint encoders.
"""

from __future__ import annotations

from dataclasses import replace

import cv2
import numpy as np

from perception.hierarchy import ObjectView
from perception.misalignment import region_centroid_px
from perception.registration import register
from perception.segment import (
    SegmentParams,
    best_label_match_shift,
    expected_labels,
    only_match_shift,
    reference_colours,
    segment_deformable,
)
from perception.tracker import PlanarTracker, TrackerParams, TrackEstimate, back_project_to_plane, project
from skills.world import World

# Fewer samples than the tracker's defaults: checks need a region every 0.2 s, and the
# simulator's render already costs ~65 ms a frame.
EXECUTIVE_TRACKER = TrackerParams(max_points=160)
# Where a hand lets go of an object, this share of its particles is put where the hand, by its
# encoders and the grip as the robot believes it, set the object down: carried under the hand,
# the object is mostly out of sight, and the particles that stayed where it was taken from can
# explain its absence there as "covered" (the notebook's region left on the tray it was taken off).
RELEASE_PROPOSAL_SHARE = 0.5
# A tracked region in sight whose best pose explains less than this of the frame is lost, not
# followed (the lid left on the pot while the hand thought to hold it moved away; the pot
# lifted with a lid stuck on it; the pot knocked over, the lid down where it stood) — whatever
# covers the rest of it: the likelihood scores only what was in sight.
LOST_LIKELIHOOD = 0.05
SEEN_SHARE = 0.5
# What no hand holds moves only when pushed: a twentieth of the noise keeps it from wandering
# under what covers it (the pot under the lid: at a quarter it drifted 4 px in 14 s).
RESTING_TRACKER = replace(EXECUTIVE_TRACKER, translation_sigma_m=(0.0001, 0.0001, 0.00003),
                          rotation_sigma_rad=(0.0001, 0.0001, 0.0005))
# How far a planar region's centre may be off, in pixels, where the frame registers it
# (perception.registration): a third of a pixel, three times the worst of fifty noisy discs
# (tests/perception/test_registration.py) — a render's shading and a lid's tilt are not in those.
REGISTERED_CENTRE_PX = 0.35
# A solid whose sides show this much or more in the frame it was taken in at t = 0 [px] is
# drawn from its hull (perception.tracker), not carried as its outline then: that outline
# carries the sides seen from there, and where the solid is set down others show — a 9 cm can's
# side showed 8 px in its hand, and carried flat onto the coaster its region reached past it into
# the coaster (the check read `mutual`), and a 2.4 cm soap bar's region, placed by its colours,
# sat 0.5-0.75 px off the bar. A sheet's sides show a tenth of a pixel.
SIDES_SHOW_PX = 0.5


def _translated(image: np.ndarray, shift_px: np.ndarray) -> np.ndarray:
    """The image (mask or colours) moved by (dx, dy) pixels, emptiness filling in behind."""
    matrix = np.array([[1, 0, shift_px[0]], [0, 1, shift_px[1]]], np.float32)
    height, width = image.shape[:2]
    return cv2.warpAffine(image, matrix, (width, height), flags=cv2.INTER_NEAREST)


class DeformableRegion:
    """A region cut anew each frame; its expected colours are the t = 0 template's, shifted with
    the region's centroid. A cut whose area is more than ``max_area_ratio`` times the t = 0
    region's, or less than its inverse, has leaked into something of the same colours (the egg
    into the white hand) or lost most of the object: the moved last region stands in for it.
    ``match_share``: the share of the region that showed its expected colours where this frame
    placed it (1 at t = 0); ``cut_kept``: whether this frame's cut became the region (False: the
    last one stands in); ``kept_share``: the match_share of the frame whose cut was last kept —
    together, how sure the region is of itself."""

    max_area_ratio = 1.5
    search_radius_px = 24  # an egg sliding off a tipped blade moves ~15 px in 0.2 s
    # A search result replaces staying put (or moving with the carrier) only when it matches
    # clearly better: while the blade covers the egg, the white hand nearby can match its white.
    search_margin = 0.15
    # Showing less than this of its colours where it stands in, the region is looked for over
    # the whole frame (a cookie knocked 60 px across the pan by the scoop in 0.2 s), and taken up
    # where at least found_again_share of it shows them, unless a second place comes within
    # search_margin of that: in sight the egg shows 0.8-0.96 of its colours.
    search_anywhere_below = 0.5
    found_again_share = 0.7

    def __init__(self, template: ObjectView) -> None:
        self.template = template
        self.colours = reference_colours(template.appearance, template.mask)
        self._tolerance = SegmentParams().colour_tolerance
        self.view = template
        self._centroid0 = np.argwhere(template.mask).mean(0)
        self.match_share = 1.0
        self.cut_kept = True
        self.kept_share = 1.0

    def step(self, image: np.ndarray, candidate_shifts_px: list[np.ndarray],
             robot_mask: np.ndarray | None = None) -> ObjectView:
        """Cut the region from a prior: the last region staying put or moving as something held
        under it moved, whichever lands its expected colours where the image shows them —
        unless a search within ``search_radius_px`` of those finds a clearly better match (the
        egg slid off the blade), or, where even that shows too little of them, the only place in
        the whole frame that shows them well (the cookie knocked across the pan). Matching where
        the colours lie, not only which, keeps the egg's region off the white hand: the hand has
        no yolk; and ``robot_mask`` (HxW bool, the robot's links drawn at its joints) is never
        the object: while the blade covers the egg, the white hand beside it is not a better
        match."""
        expected = expected_labels(self.view.mask, self.view.appearance, self.colours, self._tolerance)

        def best(radius_px: int) -> tuple[np.ndarray, float]:
            found = [best_label_match_shift(image, self.view.mask, expected, self.colours, self._tolerance,
                                            radius_px, centre, robot_mask)
                     for centre in [np.zeros(2), *candidate_shifts_px]]
            return max(found, key=lambda shift_and_share: shift_and_share[1])

        shift, share = best(0)
        searched, searched_share = best(self.search_radius_px)
        found = searched_share > share + self.search_margin
        self.match_share = searched_share if found else share
        shift = searched if found else shift
        if self.match_share < self.search_anywhere_below:
            anywhere = only_match_shift(image, self.view.mask, expected, self.colours, self._tolerance,
                                        self.found_again_share, self.search_margin, robot_mask)
            if anywhere is not None:
                shift, self.match_share = best_label_match_shift(image, self.view.mask, expected, self.colours,
                                                                 self._tolerance, 0, anywhere[0], robot_mask)
        prior = self._shifted(shift)
        if not prior.any():  # moved out of the image: no cut, the last region stands in
            self.cut_kept = False
            return self.view
        region = segment_deformable(image, prior, colours=self.colours, excluded=robot_mask)
        ratio = np.count_nonzero(region) / np.count_nonzero(self.template.mask)
        self.cut_kept = bool(1.0 / self.max_area_ratio <= ratio <= self.max_area_ratio)
        if self.cut_kept:
            self.kept_share = self.match_share
        else:
            region = prior
        moved = (np.argwhere(region).mean(0) - self._centroid0)[::-1]
        self.view = ObjectView(mask=region, appearance=_translated(self.template.appearance, moved))
        return self.view

    def _shifted(self, shift_px: np.ndarray) -> np.ndarray:
        return _translated(self.view.mask.astype(np.uint8), shift_px) > 0


class RegionTracking:
    """Follows the named regions of a world (skills.world.World) from camera frames, from the
    regions it gives at t = 0."""

    def __init__(self, world: World, names, deformable: tuple[str, ...], rng: np.random.Generator) -> None:
        self.world = world
        self.regions = {name: world.regions[name] for name in names}
        self.followers: dict[str, PlanarTracker | DeformableRegion] = {}
        self._reference_colours: dict[str, np.ndarray] = {}
        self._registered: dict[str, TrackEstimate] = {}
        self._set_down_at: dict[str, np.ndarray] = {}  # region: its object's pose where a hand last let it go
        self._tool_poses = self._hand_poses()
        for name, (obj, _) in self.regions.items():
            start = world.start_region(name)
            if obj in deformable:
                self.followers[name] = DeformableRegion(start.view)
            else:
                params = EXECUTIVE_TRACKER if obj in self._tool_poses else RESTING_TRACKER
                sides_px = sides_reach_px(world.camera, start.transform_object_to_world, start.sides_m)
                hull = start.hull_object_m if sides_px >= SIDES_SHOW_PX else None
                self.followers[name] = PlanarTracker(world.camera, start.view, start.transform_object_to_world, rng,
                                                     params, hull)
                if hull is None:  # a solid drawn from its hull is placed by its outline instead (_register)
                    self._reference_colours[name] = reference_colours(start.view.appearance, start.view.mask)

    def _hand_poses(self) -> dict[str, np.ndarray]:
        """Each arm's tool pose now, from its joint encoders, by the object it holds."""
        poses = {}
        for arm in self.world.arms.values():
            held = arm.held_object()
            if held is not None:
                poses[held] = arm.kinematics.transform_tool_to_world(arm.joint_positions_rad()).homogeneous
        return poses

    def planar_estimate(self, name: str) -> TrackEstimate | None:
        """The estimate of a planar region (pose, spread, likelihood): the particle filter's,
        moved onto the frame where the frame registers it (its spread then the registration's);
        None for a deformable one."""
        follower = self.followers[name]
        if isinstance(follower, DeformableRegion):
            return None
        return self._registered.get(name, follower.estimate)

    def stand_in_shares(self, name: str) -> tuple[float, float] | None:
        """For a region cut anew each frame whose cut this frame was not kept (the last region
        stands in): the share of it that showed its expected colours where it was placed, and
        the share the standing cut showed when it was kept (DeformableRegion.match_share,
        kept_share); None when the cut was kept, and for a planar region."""
        follower = self.followers[name]
        if not isinstance(follower, DeformableRegion) or follower.cut_kept:
            return None
        return follower.match_share, follower.kept_share

    def view(self, name: str) -> ObjectView:
        follower = self.followers[name]
        if isinstance(follower, DeformableRegion):
            return follower.view
        return self._registered.get(name, follower.estimate).view

    def step(self, image: np.ndarray, hidden: dict[str, np.ndarray], robot_mask: np.ndarray | None = None) -> None:
        """Follow every region into ``image``; ``hidden``: where each was covered last frame;
        ``robot_mask``: where the robot's links are in this frame (HxW bool, from its model at its
        joints) — no deformable region is cut on them. (Planar regions are scored on them: a
        held sheet's particles, shielded under the hand frame after frame, would spread along
        its path by the grip-slip hypotheses that only the image prunes.)

        Planar regions go first; a deformable one may then be carried by a held region it lay
        on (the egg by the blade in the hand under it) before it is cut anew.
        """
        hands = self._hand_poses()
        before = {name: self.view(name).mask for name in self.followers}
        planar = {name: f for name, f in self.followers.items() if isinstance(f, PlanarTracker)}
        for name, tracker in planar.items():
            obj = self.regions[name][0]
            motion = None
            if obj in hands and obj in self._tool_poses:
                motion = hands[obj] @ np.linalg.inv(self._tool_poses[obj])
            elif obj in self._tool_poses:  # let go since the last frame, where the hand was then
                grip = self.world.knowledge.transforms_object_to_tool[obj]
                self._set_down_at[name] = self._tool_poses[obj] @ grip
                tracker.propose(self._set_down_at[name], RELEASE_PROPOSAL_SHARE)
            elif name in self._set_down_at and explains_nothing(tracker.estimate):
                # The hand hid the object as it let go, and the image pruned the particles put
                # where it set it down before it could show them right: they stay a hypothesis
                # while the region is lost, for the frame that shows the object to take up.
                tracker.propose(self._set_down_at[name], RELEASE_PROPOSAL_SHARE)
            if tracker.drawn_from_hull and obj not in hands:
                tracker.rest_at_height_of(self._set_down_at.get(name, tracker.initial_pose))
            tracker.step(image, motion, hidden.get(name))
        self._registered = {}
        for name, tracker in planar.items():
            registered = self._register(name, tracker, image, robot_mask)
            if registered is not None:
                self._registered[name] = registered
        in_hand = [name for name in planar if self.regions[name][0] in hands]
        for name, follower in self.followers.items():
            if isinstance(follower, DeformableRegion):
                follower.step(image, self._carrier_shifts_px(before, name, in_hand), robot_mask)
        self._tool_poses = hands

    def _register(self, name: str, tracker: PlanarTracker, image: np.ndarray,
                  robot_mask: np.ndarray | None) -> TrackEstimate | None:
        """The tracker's estimate moved in its object's plane by the shift at which the frame
        shows the region (perception.registration), its spread REGISTERED_CENTRE_PX there;
        None where the frame does not place it. A solid drawn from its hull is placed by its outline,
        one colour against what is around it. The particles are left as they are."""
        estimate = tracker.estimate
        if tracker.drawn_from_hull:
            # A solid's shades fall where its faces turn to the light now, not where its template
            # had them: it is placed by its outline, one colour against what is around it.
            colours = np.median(estimate.view.appearance[estimate.view.mask].astype(np.float32), axis=0)[None]
        else:
            colours = self._reference_colours[name]
        registration = register(image, estimate.view, colours, excluded=robot_mask)
        if registration is None:
            return None
        centre = region_centroid_px(estimate.view.mask)
        pixels = np.array([centre, centre + registration.shift_px, centre + [1.0, 0.0]])
        origin, moved, one_pixel = back_project_to_plane(tracker.camera, pixels, estimate.pose)
        pose = estimate.pose.copy()
        pose[:3, 3] += moved - origin
        sigma_m = REGISTERED_CENTRE_PX * float(np.linalg.norm(one_pixel - origin))
        return replace(estimate, pose=pose, view=tracker.view_at(pose),
                       spread_world_m=np.array([sigma_m, sigma_m, estimate.spread_world_m[2]]))

    def _carrier_shifts_px(self, before: dict[str, np.ndarray], name: str,
                           carriers: list[str]) -> list[np.ndarray]:
        """(dx, dy) of each held region the deformable one lay on, since the last frame."""
        shifts = [carrier_shift_px(before[name], before[carrier], self.view(carrier).mask) for carrier in carriers]
        return [shift for shift in shifts if shift is not None]


def explains_nothing(estimate: TrackEstimate) -> bool:
    """Whether a planar region is lost: in sight (SEEN_SHARE of its particles had enough of its
    boundary to judge) and its best pose explains less than LOST_LIKELIHOOD of the frame."""
    return estimate.seen_share >= SEEN_SHARE and estimate.likelihood < LOST_LIKELIHOOD


def sides_reach_px(camera, transform_object_to_world: np.ndarray, sides_m: float) -> float:
    """How far apart [px] the camera sees the top and the bottom of sides ``sides_m`` tall [m],
    standing along the object frame's z at its origin: the width a solid's side shows beside its
    face (0 for a sheet)."""
    if sides_m <= 0.0:
        return 0.0
    origin, up = transform_object_to_world[:3, 3], transform_object_to_world[:3, 2]
    top, bottom = project(camera, np.array([origin + 0.5 * sides_m * up, origin - 0.5 * sides_m * up]))
    return float(np.linalg.norm(top - bottom))


def carrier_shift_px(region: np.ndarray, carrier_before: np.ndarray, carrier_now: np.ndarray) -> np.ndarray | None:
    """(dx, dy) [px] the carrier's centroid moved since the last frame, when ``region`` (a
    deformable object's last mask) lay on it then; None when it did not, or the carrier left."""
    if not np.count_nonzero(region & carrier_before) or not carrier_now.any():
        return None
    return (np.argwhere(carrier_now).mean(0) - np.argwhere(carrier_before).mean(0))[::-1]

