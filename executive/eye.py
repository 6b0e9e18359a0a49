"""The executive's camera: frames, each region's view, and perception's verdict on pairs.

Regions come either from the camera ("tracked", the default: executive.tracking follows them
frame by frame at PERCEPTION_PERIOD_S, as the paper's tracker does), or from the simulator's
renderer ("oracle": each object rendered alone — ground truth, kept for ablation and labelled
so in the logs). The relation and δ always come from perception on the camera frame.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from executive.specs import DeltaSpec
from executive.tracking import RegionTracking, explains_nothing
from perception.hierarchy import HierarchyParams, HierarchyResult, ObjectView, Relation, estimate_hierarchy
from perception.misalignment import Plane, misalignment_m, pixel_to_plane_world, region_centroid_px
from perception.overlay import cannot_tell_picture, check_picture, write_png
from skills.world import World

_AXES = {"x": 0, "y": 1}
PERCEPTION_PERIOD_S = 0.2  # tracked regions are updated from a frame this often
# Regions are trusted to a pixel, rendered or tracked (tracked ones are ~1 px off the rendered
# ones, bench/tracking.py): at the default 2 px the thin strip where an egg just rests on the
# blade's edge is all margin and votes nothing.
CHECK_HIERARCHY = HierarchyParams(boundary_margin_px=1)
# But a check whose goal is mutual does not reach it on a strip along a region's edge: at one end
# a tracked region can be several pixels off (sleeve_over_card seed 715: the sleeve's mouth 4 px
# past the real one; the card beside it, 3 px of it inside the sleeve's region, passed for the
# card over the sleeve — "inside", a false success). 3 px, not 4: card_into_envelope's card over
# the envelope's lip shows 5 px deep at 320x240. Other goals keep the verdict as it is: a mutual
# blade and egg (pushed, a miss) still moves the aim by δ — with the rule, serve_egg seed 513 could
# not tell and ran out of scoops.
MUTUAL_GOAL_DEPTH_PX = 3
# What a pair hides of each other, for the tracker: without the third-body test, whose ring of
# surroundings takes in the robot's hand (a check masks it; the tracker follows what it holds),
# and a pale soap beside a pale hand would be "hidden" wherever it shows; and without a borrowed
# tolerance: it matches less of a template too hidden to measure its own (a printed notebook
# inside the plain tray's region), and what matches neither is "hidden" for the tracker — with
# it, notebook_back_on_tray's seed 505 lost the notebook and failed; without it, the run is the
# one before tolerances were borrowed, tick for tick.
TRACKING_HIERARCHY = replace(CHECK_HIERARCHY, palette_size=0, borrowed_tolerance=0.0)


HIDDEN_SHARE = 0.5
# A region cut anew each frame (the egg) whose cut failed is lost when less than this share of its
# stand-in shows the colour it is expected to show where it lies: in sight the egg shows 0.8-0.96
# of them (serve_egg), a cookie tipped onto a plate 0.44-0.49 (its cut kept all the same), a last
# region left where the egg was pushed away from 0.3 or none.
LOST_MATCH_SHARE = 0.5
# How far a region's centre may be off, in pixels, before any tracking doubt: a rendered mask
# centre is good to a fraction of a pixel (its whole boundary averages), a graph cut's to about one.
RENDERED_CENTRE_PX = 0.25
CUT_CENTRE_PX = 1.0


def _horizontal_plane(z_m: float) -> Plane:
    """The plane z = z_m [m, world], δ's contact planes."""
    return Plane(np.array([0.0, 0.0, z_m]), np.array([0.0, 0.0, 1.0]))


@dataclass(frozen=True)
class Observation:
    """One check's outcome.

    relation: the pair's relation, or None when the camera cannot tell (``cannot_tell`` says
    why: a region out of view or lost, or votes that do not decide) — never a guess.
    delta_m: the components the step uses [m] — None when a region is out of view or lost,
    measured when both are seen even if the votes do not decide S; delta_norm_m: their norm
    (None when the step uses none, or δ is unmeasured); delta_bound_m: how far |δ| may be off
    [m] — one standard deviation of each region's centre on the δ plane (its tracking spread
    and its pixels' size there), combined over the components used; frame_path: the picture,
    if saved.
    """

    relation: Relation | None
    result: HierarchyResult | None
    delta_m: np.ndarray | None
    delta_norm_m: float | None
    frame_path: str | None
    delta_bound_m: float = 0.0
    cannot_tell: str | None = None


class Eye:
    """Takes the world's head camera frames and asks perception about pairs of regions."""

    def __init__(self, world: World, frames_dir: Path | None, tracking: RegionTracking | None = None,
                 pairs: tuple[tuple[str, str], ...] = ()) -> None:
        self.world = world
        self.frames_dir = frames_dir
        self.tracking = tracking
        self.pairs = pairs
        self.mode = "tracked" if tracking is not None else "oracle"
        self.params = CHECK_HIERARCHY
        self.frames_taken = 0
        self.pinhole = world.camera
        self._hidden: dict[str, np.ndarray] = {}  # what any pair partner covers of each region
        self._hidden_by: dict[tuple[str, str], np.ndarray] = {}  # (region, partner): what the partner covers
        self._robot: np.ndarray | None = None  # where the robot's links are in the last tracked frame

    def view(self, region: str) -> ObjectView:
        if self.tracking is not None:
            return self.tracking.view(region)
        return self.world.oracle_view(region)  # the labelled ablation: ground truth by declaration

    def frame(self) -> np.ndarray:
        """The camera's RGB frame now."""
        self.frames_taken += 1
        return self.world.image_rgb()

    def perceive(self) -> np.ndarray:
        """A frame; tracked regions follow into it, and what each pair hides of the other
        (from the hierarchy at this frame) is kept for the next frame's non-shielded scoring."""
        frame = self.frame()
        self._robot = None
        if self.tracking is not None:
            self._robot = self.world.robot_mask()
            self.tracking.step(frame, self._hidden, self._robot)
            self._hidden_by = self._occlusions(frame)
            self._hidden = {}
            for (region, _), mask in self._hidden_by.items():
                self._hidden[region] = self._hidden[region] | mask if region in self._hidden else mask
        return frame

    def _occlusions(self, image: np.ndarray) -> dict[tuple[str, str], np.ndarray]:
        """What each pair partner covers of each region, {(region, partner): HxW bool}, from this
        frame's hierarchy."""
        hidden: dict[tuple[str, str], np.ndarray] = {}
        for region_a, region_b in self.pairs:
            view_a, view_b = self.view(region_a), self.view(region_b)
            if not view_a.mask.any() or not view_b.mask.any():
                continue
            result = estimate_hierarchy(image, view_a, view_b, TRACKING_HIERARCHY)
            hidden_a, hidden_b = result.hidden_masks(image.shape[:2])
            hidden[region_a, region_b], hidden[region_b, region_a] = hidden_a, hidden_b
        return hidden

    def check_pair(self, region_a: str, region_b: str, delta: DeltaSpec, label: str,
                   expect: Relation | None = None) -> Observation:
        """Relation of A to B in a fresh frame, δ on the contact plane with its bound, and a
        saved picture — or why the camera cannot tell. ``expect``: the relation the check's
        goal wants, if any (mutual asks each side to show MUTUAL_GOAL_DEPTH_PX deep)."""
        frame = self.perceive()
        view_a, view_b = self.view(region_a), self.view(region_b)
        unseen = self._unseen(region_a, view_a, region_b) or self._unseen(region_b, view_b, region_a)
        if unseen:
            return Observation(None, None, None, None,
                               self._save(frame, view_a, view_b, None, f"{label}: cannot tell, {unseen}"),
                               cannot_tell=unseen)
        # The robot's own links vote for neither region: a white hand is not a white envelope.
        robot = self._robot_links()
        params = replace(self.params, mutual_depth_px=MUTUAL_GOAL_DEPTH_PX) if expect is Relation.MUTUAL \
            else self.params
        result = estimate_hierarchy(frame, view_a, view_b, params, occluder_mask=robot)
        # Both regions are seen: δ is measured whether or not the votes decide S.
        delta_m, delta_norm = self._delta(view_a, view_b, delta)
        bound = self._delta_bound_m(region_a, region_b, delta)
        # OpenCV's fonts have no Greek: |d| is |δ|, +- its bound.
        delta_text = "-" if delta_norm is None else f"{delta_norm * 1e3:.0f} +- {bound * 1e3:.0f} mm"
        if not result.conclusive:
            reason = (f"the votes do not decide ({result.votes_a_px} px for {region_a}, {result.votes_b_px} px "
                      f"for {region_b} of {result.usable_px} usable)")
            return Observation(None, result, delta_m, delta_norm,
                               self._save(frame, view_a, view_b, result, f"{label}: cannot tell  |d| {delta_text}"),
                               delta_bound_m=bound, cannot_tell=reason)
        return Observation(result.relation, result, delta_m, delta_norm,
                           self._save(frame, view_a, view_b, result, f"{label}  |d| {delta_text}"),
                           delta_bound_m=bound)

    def _unseen(self, region: str, view: ObjectView, partner: str) -> str | None:
        """Why the region cannot be judged in this frame against ``partner``, or None: out of
        view, or a tracked region lost — a planar one whose best pose explains almost nothing of
        what of it is in sight, or a cut one that no cut found and whose expected colours barely
        show where its last region stands in (the egg pushed out of the pan), unless the partner
        covers most of it (the egg under the blade shows none of itself) and the cut standing in
        showed its colours when it was kept. Only the partner: where the egg was, the pan under it
        shows. And only a sound cut: one that leaked into something of the egg's colours (a
        dish's highlight) and then lost the egg lies over the partner, not under it."""
        if not view.mask.any():
            return f"{region} is not in view"
        if self.tracking is None:
            return None
        estimate = self._track_estimate(region)
        stand_in = self.tracking.stand_in_shares(region)
        if estimate is not None and explains_nothing(estimate):
            return self._lost(region, view, f"it explains {estimate.likelihood:.2f} of the frame")
        if stand_in is None or stand_in[0] >= LOST_MATCH_SHARE:
            return None
        stand_in_share, kept_share = stand_in
        why = f"no cut found it; only {stand_in_share:.2f} of it shows its colours"
        hidden = self._hidden_by.get((region, partner))
        if hidden is not None and _share_covered(view, hidden) >= HIDDEN_SHARE:
            if kept_share >= LOST_MATCH_SHARE:
                return None
            why += f", and the cut standing in showed {kept_share:.2f} of them"
        return self._lost(region, view, why)

    def _lost(self, region: str, view: ObjectView, why: str) -> str:
        """The reason a lost region cannot be judged, saying so when the robot's links cover
        most of it (HIDDEN_SHARE): a hand that withdrew straight up over a small object hides
        it from the camera above, which a retreat aside would not."""
        under_robot = _share_covered(view, self._robot_links())
        if under_robot >= HIDDEN_SHARE:
            return f"{region}'s region is lost under the robot's links ({under_robot:.0%} of it behind them; {why})"
        return f"{region}'s region is lost ({why})"

    def _robot_links(self) -> np.ndarray:
        """Where the robot's links are in the frame (HxW bool): the last tracked frame's, else now."""
        return self._robot if self._robot is not None else self.world.robot_mask()

    def _track_estimate(self, region: str):
        """The particle filter's estimate of a tracked planar region, else None."""
        return None if self.tracking is None else self.tracking.planar_estimate(region)

    def _delta_bound_m(self, region_a: str, region_b: str, delta: DeltaSpec) -> float:
        """√(Σ over the components used of σ_A² + σ_B²) [m]: each region's centre σ on the δ
        plane, from its pixels' size there and, when tracked, its particles' spread."""
        if not delta.components:
            return 0.0
        axes = [_AXES[axis] for axis in delta.components]
        variance = 0.0
        for region in (region_a, region_b):
            sigma = self._centre_sigma_m(region, delta.plane_z_m)
            variance += float(np.sum(sigma[axes] ** 2))
        return float(np.sqrt(variance))

    def _centre_sigma_m(self, region: str, plane_z_m: float) -> np.ndarray:
        """σ of the region's centre along world x and y on the plane z = plane_z_m [m]."""
        pixel_m = self._pixel_size_m(self.view(region).mask, plane_z_m)
        estimate = self._track_estimate(region)
        if estimate is None:
            centre_px = RENDERED_CENTRE_PX if self.tracking is None else CUT_CENTRE_PX
            return np.full(2, centre_px * pixel_m)
        return np.sqrt(estimate.spread_world_m[:2] ** 2 + (RENDERED_CENTRE_PX * pixel_m) ** 2)

    def _pixel_size_m(self, mask: np.ndarray, plane_z_m: float) -> float:
        """How far one pixel at the mask's centroid spans on the plane z = plane_z_m [m]."""
        plane = _horizontal_plane(plane_z_m)
        centre = region_centroid_px(mask)
        step = pixel_to_plane_world(self.pinhole, centre + np.array([1.0, 0.0]), plane)
        return float(np.linalg.norm(step - pixel_to_plane_world(self.pinhole, centre, plane)))

    def delta_m(self, view_a: ObjectView, view_b: ObjectView, delta: DeltaSpec) -> np.ndarray | None:
        """δ between two regions as the step measures it; None when it measures none or a region
        is out of view. (The runner scores a tracked δ with it on the rendered regions.)"""
        if not delta.components or not (view_a.mask.any() and view_b.mask.any()):
            return None
        return self._delta(view_a, view_b, delta)[0]

    def centroids_on_plane(self, region_a: str, region_b: str, plane_z_m: float) -> np.ndarray:
        """Both regions' centroids on the plane z = plane_z_m, as a 2x3 array [m, world]."""
        return self.mask_centroids_on_plane((self.view(region_a).mask, self.view(region_b).mask), plane_z_m)

    def mask_centroids_on_plane(self, masks: tuple[np.ndarray, ...], plane_z_m: float) -> np.ndarray:
        """Each mask's centroid on the plane z = plane_z_m (Nx3 [m, world]); all NaN when one is empty."""
        plane = _horizontal_plane(plane_z_m)
        if not all(mask.any() for mask in masks):
            return np.full((len(masks), 3), np.nan)
        return np.array([pixel_to_plane_world(self.pinhole, region_centroid_px(mask), plane) for mask in masks])

    def _delta(self, view_a: ObjectView, view_b: ObjectView, delta: DeltaSpec) -> tuple[np.ndarray, float | None]:
        if not delta.components:
            return np.zeros(0), None
        plane = _horizontal_plane(delta.plane_z_m)
        goal = np.array([*delta.goal_offset_m, 0.0])
        full = misalignment_m(self.pinhole, plane, view_a.mask, view_b.mask, goal)
        chosen = np.array([full[_AXES[axis]] for axis in delta.components])
        return chosen, float(np.linalg.norm(chosen))

    def _save(self, frame: np.ndarray, view_a: ObjectView, view_b: ObjectView,
              result: HierarchyResult | None, title: str) -> str | None:
        """The check's picture in frames_dir: the votes and verdict, or (result None: a region
        lost or out of view) the regions where the check found them, with why."""
        if self.frames_dir is None:
            return None
        self.frames_dir.mkdir(parents=True, exist_ok=True)
        path = self.frames_dir / f"check_{self.frames_taken:04d}.png"
        picture = cannot_tell_picture(frame, view_a, view_b, title, scale=3, focus_padding_px=40) if result is None \
            else check_picture(frame, view_a, view_b, result, title=title, scale=3, focus_padding_px=40)
        write_png(str(path), picture)
        return str(path)


def _share_covered(view: ObjectView, cover: np.ndarray) -> float:
    """The share of the region's pixels (a non-empty mask) that ``cover`` (HxW bool) covers."""
    return np.count_nonzero(cover & view.mask) / np.count_nonzero(view.mask)
