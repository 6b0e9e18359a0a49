"""The executive's camera: frames, each region's view, and perception's verdict on pairs.

Regions come either from the camera ("tracked", the default: executive.tracking follows them
frame by frame at PERCEPTION_PERIOD_S, as the paper's tracker does), or from the simulator's
renderer ("oracle": each object rendered alone — ground truth, kept for ablation and labelled
so in the logs). The relation and δ always come from perception on the camera frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from executive.specs import DeltaSpec
from executive.tracking import RegionTracking
from perception.hierarchy import (HierarchyParams, HierarchyResult, ObjectView, Relation,
                                  estimate_hierarchy)
from perception.misalignment import Plane, misalignment_m, region_centroid_px, pixel_to_plane_world
from perception.overlay import check_picture, write_png
from sims.camera import Frame

_AXES = {"x": 0, "y": 1}
PERCEPTION_PERIOD_S = 0.2  # tracked regions are updated from a frame this often
# Regions are trusted to a pixel, rendered or tracked (tracked ones are ~1 px off the rendered
# ones, bench/tracking.py): at the default 2 px the thin strip where an egg just rests on the
# blade's edge is all margin and votes nothing.
CHECK_HIERARCHY = HierarchyParams(boundary_margin_px=1)


@dataclass(frozen=True)
class Observation:
    """One check's outcome. delta_m: the components the step uses [m]; delta_norm_m: their
    norm (None when the step uses none); frame_path: the picture of the check, if saved."""

    relation: Relation
    result: HierarchyResult | None
    delta_m: np.ndarray
    delta_norm_m: float | None
    frame_path: str | None


class Eye:
    """Renders the station's head camera and asks perception about pairs of regions."""

    def __init__(self, station, regions: dict[str, tuple[str, tuple[int, ...] | None]],
                 frames_dir: Path | None, tracking: RegionTracking | None = None,
                 pairs: tuple[tuple[str, str], ...] = ()) -> None:
        self.station = station
        self.regions = regions
        self.frames_dir = frames_dir
        self.tracking = tracking
        self.pairs = pairs
        self.mode = "tracked" if tracking is not None else "oracle"
        self.params = CHECK_HIERARCHY
        self.frames_taken = 0
        self.pinhole = station.spec.camera.pinhole()
        self._hidden: dict[str, np.ndarray] = {}
        self._estimates: dict[tuple[str, str], HierarchyResult] = {}  # this frame's, by pair

    def view(self, region: str) -> ObjectView:
        if self.tracking is not None:
            return self.tracking.view(region)
        obj, links = self.regions[region]
        return self.station.template(obj, links)

    def frame(self) -> Frame:
        self.frames_taken += 1
        return self.station.render()

    def perceive(self) -> Frame:
        """A frame; tracked regions follow into it, and what each pair hides of the other
        (from the hierarchy at this frame) is kept for the next frame's non-shielded scoring."""
        frame = self.frame()
        self._estimates = {}
        if self.tracking is not None:
            self.tracking.step(frame.rgb, self._hidden)
            self._hidden = self._occlusions(frame.rgb)
        return frame

    def _occlusions(self, image: np.ndarray) -> dict[str, np.ndarray]:
        """What each region's pair partners cover of it, from this frame's hierarchy; the
        estimates are kept for a check of the same pair on the same frame."""
        hidden: dict[str, np.ndarray] = {}
        for region_a, region_b in self.pairs:
            view_a, view_b = self.view(region_a), self.view(region_b)
            if not view_a.mask.any() or not view_b.mask.any():
                continue
            result = estimate_hierarchy(image, view_a, view_b, self.params)
            self._estimates[(region_a, region_b)] = result
            for region, mask in zip((region_a, region_b), result.hidden_masks(image.shape[:2])):
                hidden[region] = hidden[region] | mask if region in hidden else mask
        return hidden

    def check_pair(self, region_a: str, region_b: str, delta: DeltaSpec, label: str) -> Observation:
        """Relation of A to B in a fresh frame, δ on the contact plane, and a saved picture."""
        frame = self.perceive()
        view_a, view_b = self.view(region_a), self.view(region_b)
        if not view_a.mask.any() or not view_b.mask.any():
            hidden = region_a if not view_a.mask.any() else region_b
            return Observation(Relation.INDEPENDENT, None, np.zeros(len(delta.components)), None,
                               self._save(frame, None, None, None, f"{label}: {hidden} not in view"))
        result = self._estimates.get((region_a, region_b)) or estimate_hierarchy(frame.rgb, view_a, view_b,
                                                                                 self.params)
        delta_m, delta_norm = self._delta(view_a, view_b, delta)
        # OpenCV's fonts have no Greek: |d| is |δ|.
        title = f"{label}  |d| {'-' if delta_norm is None else f'{delta_norm * 1e3:.0f} mm'}"
        return Observation(result.relation, result, delta_m, delta_norm,
                           self._save(frame, view_a, view_b, result, title))

    def delta_m(self, view_a: ObjectView, view_b: ObjectView, delta: DeltaSpec) -> np.ndarray | None:
        """δ between two regions as the step measures it; None when it measures none or a region
        is out of view. (The runner scores a tracked δ with it on the rendered regions.)"""
        if not delta.components or not (view_a.mask.any() and view_b.mask.any()):
            return None
        return self._delta(view_a, view_b, delta)[0]

    def centroids_on_plane(self, region_a: str, region_b: str, plane_z_m: float) -> np.ndarray:
        """Both regions' centroids on the plane z = plane_z_m, as a 2x3 array [m, world]."""
        plane = Plane(np.array([0.0, 0.0, plane_z_m]), np.array([0.0, 0.0, 1.0]))
        points = []
        for region in (region_a, region_b):
            mask = self.view(region).mask
            if not mask.any():
                return np.full((2, 3), np.nan)
            points.append(pixel_to_plane_world(self.pinhole, region_centroid_px(mask), plane))
        return np.array(points)

    def _delta(self, view_a: ObjectView, view_b: ObjectView, delta: DeltaSpec) -> tuple[np.ndarray, float | None]:
        if not delta.components:
            return np.zeros(0), None
        plane = Plane(np.array([0.0, 0.0, delta.plane_z_m]), np.array([0.0, 0.0, 1.0]))
        goal = np.array([*delta.goal_offset_m, 0.0])
        full = misalignment_m(self.pinhole, plane, view_a.mask, view_b.mask, goal)
        chosen = np.array([full[_AXES[axis]] for axis in delta.components])
        return chosen, float(np.linalg.norm(chosen))

    def _save(self, frame: Frame, view_a, view_b, result, title: str) -> str | None:
        if self.frames_dir is None:
            return None
        self.frames_dir.mkdir(parents=True, exist_ok=True)
        path = self.frames_dir / f"check_{self.frames_taken:04d}.png"
        if result is None:
            write_png(path, frame.rgb)
        else:
            write_png(path, check_picture(frame.rgb, view_a, view_b, result, title=title, scale=3,
                                          focus_padding_px=40))
        return str(path)
