"""Tracking a planar object's region with a particle filter (paper, Sec. IV-A).

State: the object's pose in the world, T_object_to_world (4x4). A planar object's image region
at pose T is its template (region and colours at t = 0, pose T0) carried by the homography the
plane induces between T0 and T, seen through the pinhole camera.

    motion (Eq. 1):     T_t⁽ᵏ⁾ = exp(n⁽ᵏ⁾) · ΔT_t^{s⁽ᵏ⁾} · T_{t−1}⁽ᵏ⁾    ΔT_t: the holding hand's
                                                                 motion over the frame [world],
                                                                 identity for an object lying
                                                                 still; n⁽ᵏ⁾ ~ N(0, diag(σ_v², σ_ω²))
        s⁽ᵏ⁾ ∈ [0, 1], the share of the hand's motion the object follows (ΔT^s: its origin moved
        s of the way the hand carries it, turned s of the hand's turn). A grasp slips — a file
        whose edge is stopped by the folder's lip stays while the hand slides on over it — so each
        particle carries its own s: kept from frame to frame, or with probability
        ``grip_change_probability`` drawn anew: 1 (held firm) with ``firm_grip_probability``,
        else 0 (stopped dead) or uniform in [0, 1] (slipping) with even odds. Without it the
        hand's motion carries every particle away from a stopped object faster than the noise
        can bring any back. The odds are per frame, set for 5 frames/s (the executive's rate):
        at a frame every Δt they would be 1 − (1 − p)^(Δt / 0.2 s), or a sheet the image cannot
        place (slid under another, its trailing edge under the hand) drifts towards "stopped".
    likelihood (Eq. 6): E = Ec^Cc · Ee
        Ee (Eq. 3–4) = 1 / (1 + exp(−Ge · (−D_ch + Ce))),  D_ch = mean distance [px] from the
                        particle's boundary pixels to the image's edges — Canny's in each colour
                        channel, together (one distance transform)
        Ec (Eq. 5)   = 1 − |R_c Δ R_e| / |R_e|, on samples of a band along the boundary: R_e the
                        band inside the particle's region, R_c where the image has the target's
                        colour (inside and out) — within ``colour_tolerance``, or, for a target
                        whose surroundings in the first frame are nearer its colour than that (a
                        white plate on a beige table), within half the distance between them
    non-shielded:       samples of the template that were hidden at the previous frame are not
                        scored: the caller's ``hidden`` mask (from the last hierarchy estimate)
                        grown by ``shield_margin_px`` — the estimate leaves the regions' own
                        boundaries unlabelled, and those are where the samples lie — looked up
                        both where the sample falls now (a still occluder: the front sheet) and
                        where it fell at the last estimate (the hidden part moving with the object:
                        a file sliding under the sheet hides more of itself each frame).

A convex solid whose sides show (a can standing in a hand, then on a coaster) is not planar:
its outline at t = 0 carries the sides seen from there, and carried flat to where it stands it
reaches past it. Given its hull (points in its frame whose projections' hull is its outline),
its region at pose T is that hull projected, its colours the template's carried by the plane's
homography and filled out to the hull from the nearest carried pixel, and its boundary and band
samples are taken anew from that region at each estimate (they are valid for the poses near it,
where the particles are).

Everything is numpy and OpenCV on arrays; randomness comes from the Generator passed in.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from perception.hierarchy import ObjectView
from perception.misalignment import PinholeCamera

MIN_COLOUR_TOLERANCE = 20.0  # L1 grey levels: a render's shading across one flat face stays within it


@dataclass(frozen=True)
class TrackerParams:
    """particles: how many poses are kept. translation_sigma_m, rotation_sigma_rad: the motion
    noise per frame. edge_gain (Ge) [1/px], edge_offset_px (Ce), colour_power (Cc): Eq. 4 and 6.
    band_px: how far inside and outside the boundary colour is sampled [px]. colour_tolerance:
    L1 over RGB within which a pixel has the target's colour. canny_low/high: edge thresholds.
    max_points: boundary and band samples kept per frame (spread evenly). grip_change_probability:
    per frame, how likely a particle's share s of the hand's motion is drawn anew, and
    firm_grip_probability how likely a new share is 1 (the motion model, above).
    shield_margin_px: how far past the hidden pixels the template counts as shielded [px]."""

    particles: int = 200
    translation_sigma_m: tuple[float, float, float] = (0.002, 0.002, 0.0005)
    rotation_sigma_rad: tuple[float, float, float] = (0.002, 0.002, 0.01)
    edge_gain: float = 2.0
    edge_offset_px: float = 3.0
    colour_power: float = 6.0
    band_px: int = 3
    colour_tolerance: float = 90.0
    canny_low: int = 40
    canny_high: int = 120
    max_points: int = 240
    grip_change_probability: float = 0.5
    firm_grip_probability: float = 0.5
    shield_margin_px: int = 3

    def __post_init__(self) -> None:
        if self.particles < 1 or self.max_points < 8 or self.band_px < 1 or self.shield_margin_px < 0:
            raise ValueError(f"TrackerParams needs particles >= 1, max_points >= 8, band_px >= 1, "
                             f"shield_margin_px >= 0; got {self.particles}, {self.max_points}, "
                             f"{self.band_px}, {self.shield_margin_px}")
        for name in ("grip_change_probability", "firm_grip_probability"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} is a probability, in [0, 1]; got {getattr(self, name)}")


@dataclass(frozen=True)
class TrackEstimate:
    """pose: the weighted mean pose (4x4, object to world); view: the template carried there
    (amodal mask and expected colours); likelihood: the best particle's E; effective_particles:
    1 / Σw², how many particles still carry the estimate; spread_world_m: the weighted standard
    deviation of the particles' positions (x, y, z) [m, world] before resampling — how far
    apart the poses the image cannot tell from each other lie (zero before the first frame);
    seen_share: the share of particles under which enough of the boundary was in sight to be
    judged (0: the object is hidden, and ``likelihood`` says nothing of it)."""

    pose: np.ndarray
    view: ObjectView
    likelihood: float
    effective_particles: float
    spread_world_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    seen_share: float = 1.0


def _rotation(axis_angle: np.ndarray) -> np.ndarray:
    """Rotation matrices (…x3x3) of axis-angle vectors (…x3), by Rodrigues' formula."""
    angle = np.linalg.norm(axis_angle, axis=-1, keepdims=True)
    axis = axis_angle / np.maximum(angle, 1e-12)
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    zero = np.zeros_like(x)
    skew = np.stack([np.stack([zero, -z, y], -1), np.stack([z, zero, -x], -1),
                     np.stack([-y, x, zero], -1)], -2)
    angle = angle[..., None]
    return np.eye(3) + np.sin(angle) * skew + (1 - np.cos(angle)) * skew @ skew


def _axis_angle(rotation: np.ndarray) -> np.ndarray:
    """The axis-angle vector (3,) of a rotation matrix turning less than π (one frame's turn of a
    hand): the inverse of ``_rotation``."""
    angle = np.arccos(np.clip((np.trace(rotation) - 1.0) / 2.0, -1.0, 1.0))
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]])
    sine = np.sin(angle)
    return axis * (angle / (2.0 * sine)) if sine > 1e-9 else axis / 2.0


def project(camera: PinholeCamera, points_world: np.ndarray) -> np.ndarray:
    """Pixels (…x2, u, v) of world points (…x3); points behind the camera come out far away."""
    world_to_camera = np.linalg.inv(camera.transform_camera_to_world)
    return _pixels_of_camera_points(camera, points_world @ world_to_camera[:3, :3].T + world_to_camera[:3, 3])


def _pixels_of_camera_points(camera: PinholeCamera, in_camera: np.ndarray) -> np.ndarray:
    """The pinhole's pixels (…x2) of points in the camera frame (…x3, OpenCV axes)."""
    depth = np.maximum(in_camera[..., 2], 1e-6)
    return np.stack([camera.fx_px * in_camera[..., 0] / depth + camera.cx_px,
                     camera.fy_px * in_camera[..., 1] / depth + camera.cy_px], -1)


def back_project_to_plane(camera: PinholeCamera, pixels: np.ndarray, plane_to_world: np.ndarray) -> np.ndarray:
    """World points where the rays through ``pixels`` (Nx2) meet the plane z = 0 of a frame."""
    rotation = camera.transform_camera_to_world[:3, :3]
    origin = camera.transform_camera_to_world[:3, 3]
    rays = np.stack([(pixels[:, 0] - camera.cx_px) / camera.fx_px,
                     (pixels[:, 1] - camera.cy_px) / camera.fy_px, np.ones(len(pixels))], -1) @ rotation.T
    normal, point = plane_to_world[:3, 2], plane_to_world[:3, 3]
    distance = ((point - origin) @ normal) / (rays @ normal)
    return origin + distance[:, None] * rays


class PlanarTracker:
    """Tracks one planar object, or a convex solid. ``initial`` is its template at t = 0 (region
    and colours from an unoccluded view) and ``initial_pose`` its pose then (4x4, object to
    world; the plane is the object frame's z = 0, through the visible face); ``hull_object_m``:
    a solid's hull points in its frame (Nx3 [m]) — its region is then drawn from them (above)."""

    def __init__(self, camera: PinholeCamera, initial: ObjectView, initial_pose: np.ndarray,
                 rng: np.random.Generator, params: TrackerParams = TrackerParams(),
                 hull_object_m: np.ndarray | None = None) -> None:
        if not initial.mask.any():
            raise ValueError("initial.mask is empty: a tracker needs the object's region at t = 0")
        if hull_object_m is not None and (np.ndim(hull_object_m) != 2 or np.shape(hull_object_m)[1] != 3
                                          or len(hull_object_m) < 3):
            raise ValueError(f"hull_object_m is Nx3 points, N >= 3; got shape {np.shape(hull_object_m)}")
        self.camera, self.params, self.rng = camera, params, rng
        self._world_to_camera = np.linalg.inv(camera.transform_camera_to_world)
        self.template = initial
        self.initial_pose = np.asarray(initial_pose, float)
        self._hull = None if hull_object_m is None else np.asarray(hull_object_m, float)
        self.particles = np.repeat(self.initial_pose[None], params.particles, axis=0)
        self.follow_share = np.ones(params.particles)
        self.weights = np.full(params.particles, 1.0 / params.particles)
        self._take_samples(initial, self.initial_pose)
        # Outside the region the target's colour is judged against its median colour.
        self._typical_colour = np.median(initial.appearance[initial.mask].astype(np.float32), axis=0)
        self._tolerance: float | None = None  # set from the first frame's surroundings
        rows, cols = np.nonzero(initial.mask)
        corners = np.array([[cols.min(), rows.min()], [cols.max(), rows.min()], [cols.max(), rows.max()],
                            [cols.min(), rows.max()]], float)
        self._corners_px = corners.astype(np.float32)
        to_object = np.linalg.inv(self.initial_pose)
        self._corners_object = back_project_to_plane(camera, corners, self.initial_pose) @ to_object[:3, :3].T \
            + to_object[:3, 3]
        self.estimate = self._estimate_view(self.initial_pose, 1.0)

    def step(self, image: np.ndarray, hand_motion_world: np.ndarray | None = None,
             hidden: np.ndarray | None = None) -> TrackEstimate:
        """One frame: predict with the hand's motion (4x4 world delta, None: still), weigh by
        the image, resample. ``hidden``: HxW bool, where the object was covered last frame."""
        params = self.params
        if hand_motion_world is not None:
            self.particles = self._follow(np.asarray(hand_motion_world, float))
        self.particles = self._perturb(self.particles)
        if self._tolerance is None:
            self._tolerance = self._colour_tolerance(image)
        if hidden is not None and params.shield_margin_px:
            size = 2 * params.shield_margin_px + 1
            hidden = cv2.dilate(hidden.astype(np.uint8), np.ones((size, size), np.uint8)) > 0
        likelihood, seen = self._likelihood(image, self.particles, hidden)
        weights = self.weights * likelihood
        total = weights.sum()
        self.weights = weights / total if total > 0 else np.full(params.particles, 1.0 / params.particles)
        best = float(likelihood.max())
        effective = float(1.0 / np.sum(self.weights ** 2))
        mean = _mean_pose(self.particles, self.weights)
        offsets = self.particles[:, :3, 3] - mean[:3, 3]
        spread = np.sqrt(self.weights @ offsets ** 2)
        self._resample()
        self.estimate = self._estimate_view(mean, best, effective, spread, float(np.mean(seen)))
        if self._hull is not None:
            self._take_samples(self.estimate.view, mean)
        return self.estimate

    def propose(self, pose: np.ndarray, share: float) -> None:
        """Put ``share`` of the particles (drawn at random; their weights are even after
        resampling) at ``pose`` (4x4, object to world), held firm: a hypothesis from outside the
        image — where the robot's hand, by its encoders, has just set the object down — that
        the next frames weigh against the others."""
        if not 0.0 <= share <= 1.0:
            raise ValueError(f"share is a fraction of the particles, in [0, 1]; got {share}")
        chosen = self.rng.random(len(self.particles)) < share
        self.particles[chosen] = np.asarray(pose, float)
        self.follow_share[chosen] = 1.0

    def rest_at_height_of(self, pose: np.ndarray) -> None:
        """Give every particle the height and tilt of ``pose`` (4x4, object to world), each
        keeping its position across the table and its turn about the vertical: a solid no hand
        holds rests as it was set down, and a camera looking down cannot see its height — its
        outline only grows a little nearer the camera, and particles drifted up 5 cm scored as
        well as those where the hand set it down (a 1.2 cm box on a coaster, seed 9)."""
        pose = np.asarray(pose, float)
        up = np.array([0.0, 0.0, 1.0])
        tilt = _rotation(-np.arctan2(pose[1, 0], pose[0, 0]) * up) @ pose[:3, :3]
        yaws = np.arctan2(self.particles[:, 1, 0], self.particles[:, 0, 0])
        self.particles[:, :3, :3] = _rotation(yaws[:, None] * up) @ tilt
        self.particles[:, 2, 3] = pose[2, 3]

    @property
    def drawn_from_hull(self) -> bool:
        """Whether the region is a solid's, drawn from its hull."""
        return self._hull is not None

    def view_at(self, pose: np.ndarray) -> ObjectView:
        """The region at ``pose`` (4x4, object to world), its amodal mask and colours: the
        template carried there, or the solid's hull drawn there."""
        return self._estimate_view(pose, self.estimate.likelihood).view

    # --- internals -----------------------------------------------------------------------------
    def _take_samples(self, view: ObjectView, pose: np.ndarray) -> None:
        """The boundary, inner and outer band samples of ``view`` (seen at ``pose``), in the
        object's frame on its plane, and the colours the inner ones should show."""
        boundary_px, inner_px, outer_px = _band_samples(view.mask.astype(np.uint8), self.params.band_px,
                                                        self.params.max_points)
        to_object = np.linalg.inv(pose)
        self._points = {name: (back_project_to_plane(self.camera, px.astype(float), pose)
                               @ to_object[:3, :3].T + to_object[:3, 3])
                        for name, px in (("boundary", boundary_px), ("inner", inner_px), ("outer", outer_px))}
        self._colours = view.appearance[inner_px[:, 1], inner_px[:, 0]].astype(np.float32)

    def _colour_tolerance(self, image: np.ndarray) -> float:
        """L1 within which a pixel has the target's colour: the set tolerance, or half the distance
        from the target's median colour to its surroundings' where those are nearer than it (at
        least MIN_COLOUR_TOLERANCE)."""
        height, width = image.shape[:2]
        pixels = self._pixels(self.initial_pose[None], self._points["outer"])[0]
        u = np.clip(np.rint(pixels[:, 0]).astype(int), 0, width - 1)
        v = np.clip(np.rint(pixels[:, 1]).astype(int), 0, height - 1)
        surroundings = np.median(image[v, u].astype(np.float32), axis=0)
        gap = float(np.abs(surroundings - self._typical_colour).sum())
        if gap >= self.params.colour_tolerance:
            return self.params.colour_tolerance
        return max(MIN_COLOUR_TOLERANCE, gap / 2.0)

    def _follow(self, hand_motion_world: np.ndarray) -> np.ndarray:
        """Each particle moved by its share s of the hand's motion; some shares drawn anew."""
        count = len(self.particles)
        redrawn = self.rng.random(count) < self.params.grip_change_probability
        draw = self.rng.random(count)
        firm = self.params.firm_grip_probability
        # Past the firm grasps, half are stopped dead (s = 0: the file's edge against the
        # lip), half slip part of the way.
        fresh = np.where(draw < firm, 1.0, np.where(draw < (1.0 + firm) / 2.0, 0.0, self.rng.random(count)))
        self.follow_share = np.where(redrawn, fresh, self.follow_share)
        share = self.follow_share[:, None]
        origins = self.particles[:, :3, 3]
        carried = origins @ hand_motion_world[:3, :3].T + hand_motion_world[:3, 3]
        moved = self.particles.copy()
        moved[:, :3, 3] = origins + share * (carried - origins)
        moved[:, :3, :3] = _rotation(share * _axis_angle(hand_motion_world[:3, :3])[None]) @ self.particles[:, :3, :3]
        return moved

    def _perturb(self, poses: np.ndarray) -> np.ndarray:
        count = len(poses)
        noise = np.zeros((count, 4, 4))
        noise[:, :3, :3] = _rotation(self.rng.normal(0.0, 1.0, (count, 3)) * np.array(self.params.rotation_sigma_rad))
        noise[:, :3, 3] = self.rng.normal(0.0, 1.0, (count, 3)) * np.array(self.params.translation_sigma_m)
        noise[:, 3, 3] = 1.0
        # Turn each pose about its own origin, then shift it: the noise lives at the object.
        perturbed = poses.copy()
        perturbed[:, :3, :3] = noise[:, :3, :3] @ poses[:, :3, :3]
        perturbed[:, :3, 3] = poses[:, :3, 3] + noise[:, :3, 3]
        return perturbed

    def _pixels(self, poses: np.ndarray, points_object: np.ndarray) -> np.ndarray:
        """Pixels (PxNx2) of object-frame points under each of P poses: object to camera
        composed first, then every pose's rotation applied in one matrix product (N x 3P)."""
        object_to_camera = self._world_to_camera[None] @ poses
        count = len(poses)
        rotations = object_to_camera[:, :3, :3].transpose(2, 0, 1).reshape(3, 3 * count)
        in_camera = (points_object @ rotations).reshape(len(points_object), count, 3).transpose(1, 0, 2) \
            + object_to_camera[:, None, :3, 3]
        return _pixels_of_camera_points(self.camera, in_camera)

    def _likelihood(self, image: np.ndarray, poses: np.ndarray,
                    hidden: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
        """Each pose's E (Eq. 6), and whether enough of its boundary was in sight to judge it."""
        params = self.params
        height, width = image.shape[:2]
        # Edges in any colour channel: a white plate on a beige table of the same brightness has none in grey.
        edges = np.zeros((height, width), np.uint8)
        for channel in cv2.split(image):
            cv2.bitwise_or(edges, cv2.Canny(channel, params.canny_low, params.canny_high), dst=edges)
        # Capped: with no edge at all the transform is ~FLT_MAX, and 100 px is as bad as any.
        distance = np.minimum(cv2.distanceTransform(255 - edges, cv2.DIST_L2, 3), 100.0)

        def pixel_indices(pixels: np.ndarray):
            u = np.clip(np.rint(pixels[..., 0]).astype(int), 0, width - 1)
            v = np.clip(np.rint(pixels[..., 1]).astype(int), 0, height - 1)
            return u, v

        def lookup(samples: str):
            pixels = self._pixels(poses, self._points[samples])
            u, v = pixel_indices(pixels)
            inside = (pixels[..., 0] >= 0) & (pixels[..., 0] < width) \
                & (pixels[..., 1] >= 0) & (pixels[..., 1] < height)
            if hidden is None:
                return u, v, inside
            last_u, last_v = pixel_indices(self._pixels(self.estimate.pose[None], self._points[samples])[0])
            return u, v, inside & ~hidden[v, u] & ~hidden[last_v, last_u][None]

        u, v, usable = lookup("boundary")
        counted = np.maximum(usable.sum(axis=1), 1)
        chamfer = np.where(usable, distance[v, u], 0.0).sum(axis=1) / counted
        exponent = np.clip(-params.edge_gain * (-chamfer + params.edge_offset_px), -50.0, 50.0)
        edge_term = 1.0 / (1.0 + np.exp(exponent))

        u, v, inner_ok = lookup("inner")
        tolerance = params.colour_tolerance if self._tolerance is None else self._tolerance
        inner_match = np.abs(image[v, u].astype(np.float32) - self._colours[None]).sum(-1) <= tolerance
        u, v, outer_ok = lookup("outer")
        outer_match = np.abs(image[v, u].astype(np.float32) - self._typical_colour).sum(-1) <= tolerance
        region = np.maximum(inner_ok.sum(axis=1), 1)
        differing = (inner_ok & ~inner_match).sum(axis=1) + (outer_ok & outer_match).sum(axis=1)
        colour_term = np.clip(1.0 - differing / region, 0.0, 1.0)
        seen = usable.sum(axis=1) >= 4
        return np.where(seen, colour_term ** params.colour_power * edge_term, 1e-6), seen

    def _resample(self) -> None:
        count = self.params.particles
        positions = (self.rng.random() + np.arange(count)) / count
        indices = np.minimum(np.searchsorted(np.cumsum(self.weights), positions), count - 1)
        self.particles = self.particles[indices]
        self.follow_share = self.follow_share[indices]
        self.weights = np.full(count, 1.0 / count)

    def _estimate_view(self, pose: np.ndarray, likelihood: float, effective: float | None = None,
                       spread_world_m: np.ndarray | None = None, seen_share: float = 1.0) -> TrackEstimate:
        corners = project(self.camera, self._corners_object @ pose[:3, :3].T + pose[:3, 3]).astype(np.float32)
        homography = cv2.getPerspectiveTransform(self._corners_px, corners)
        height, width = self.template.mask.shape
        mask = cv2.warpPerspective(self.template.mask.astype(np.uint8), homography, (width, height),
                                   flags=cv2.INTER_NEAREST) > 0
        appearance = cv2.warpPerspective(self.template.appearance, homography, (width, height),
                                         flags=cv2.INTER_NEAREST)
        if self._hull is not None:
            outline = project(self.camera, self._hull @ pose[:3, :3].T + pose[:3, 3])
            hull_mask = _hull_mask(outline, (height, width))
            appearance = _filled_from_nearest(appearance, mask, hull_mask, self._typical_colour)
            mask = hull_mask
        return TrackEstimate(pose=pose, view=ObjectView(mask=mask, appearance=appearance),
                             likelihood=likelihood,
                             effective_particles=float(self.params.particles if effective is None else effective),
                             spread_world_m=np.zeros(3) if spread_world_m is None else spread_world_m,
                             seen_share=seen_share)


def _band_samples(mask_u8: np.ndarray, band_px: int, max_points: int) -> tuple[np.ndarray, ...]:
    """Pixels (Nx2, u v) on the region's boundary, a band just inside it and one just outside,
    each thinned evenly to at most max_points."""
    kernel = np.ones((3, 3), np.uint8)
    boundary = mask_u8 - cv2.erode(mask_u8, kernel)
    inner = cv2.erode(mask_u8, kernel, iterations=band_px) - cv2.erode(mask_u8, kernel, iterations=band_px + 1)
    outer = cv2.dilate(mask_u8, kernel, iterations=band_px + 1) - cv2.dilate(mask_u8, kernel, iterations=band_px)
    samples = []
    for band in (boundary, inner, outer):
        rows, cols = np.nonzero(band)
        points = np.stack([cols, rows], -1)
        if len(points) > max_points:
            points = points[np.linspace(0, len(points) - 1, max_points).astype(int)]
        samples.append(points)
    return tuple(samples)


def _hull_mask(points_px: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """HxW bool: the pixels whose centres (integer u, v) lie inside the convex hull of the
    points (Nx2, u v) — as a renderer's raster covers them; a drawn polygon would also take every
    pixel its outline touches, half a pixel all round (a can's region 8 % too large)."""
    height, width = shape
    mask = np.zeros(shape, bool)
    corners = cv2.convexHull(np.asarray(points_px, np.float32)).reshape(-1, 2).astype(float)
    low = np.maximum(np.ceil(corners.min(0)).astype(int), 0)
    high = np.minimum(np.floor(corners.max(0)).astype(int), [width - 1, height - 1])
    if len(corners) < 3 or np.any(high < low):
        return mask
    u, v = np.meshgrid(np.arange(low[0], high[0] + 1), np.arange(low[1], high[1] + 1))
    following = np.roll(corners, -1, axis=0)
    edges = following - corners
    # Twice the signed area: which side of each edge is inside.
    orientation = np.sign(np.sum(corners[:, 0] * following[:, 1] - following[:, 0] * corners[:, 1]))
    cross = edges[:, 0, None, None] * (v[None] - corners[:, 1, None, None]) \
        - edges[:, 1, None, None] * (u[None] - corners[:, 0, None, None])
    mask[low[1]:high[1] + 1, low[0]:high[0] + 1] = np.all(orientation * cross >= 0.0, axis=0)
    return mask


def _filled_from_nearest(appearance: np.ndarray, known: np.ndarray, region: np.ndarray,
                         fallback_rgb: np.ndarray) -> np.ndarray:
    """``appearance`` (HxWx3) within ``region``: its own colour where ``known``, elsewhere the
    nearest known pixel's (a solid's side the template did not show from where it was taken),
    ``fallback_rgb`` all over where no known pixel is in it; black outside the region."""
    known = known & region
    filled = np.zeros_like(appearance)
    if not known.any():
        filled[region] = np.asarray(fallback_rgb).astype(appearance.dtype)
        return filled
    # Each pixel's label is its nearest zero pixel's, counted in row-major order from 1.
    _, labels = cv2.distanceTransformWithLabels((~known).astype(np.uint8), cv2.DIST_L2, 5,
                                                labelType=cv2.DIST_LABEL_PIXEL)
    rows, cols = np.nonzero(known)
    nearest = labels[region] - 1
    filled[region] = appearance[rows[nearest], cols[nearest]]
    return filled


def _mean_pose(poses: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Weighted mean: translations averaged, rotations by the chordal mean (SVD projection)."""
    mean = np.eye(4)
    mean[:3, 3] = weights @ poses[:, :3, 3]
    summed = np.einsum("p,pij->ij", weights, poses[:, :3, :3])
    u, _, vt = np.linalg.svd(summed)
    rotation = u @ vt
    if np.linalg.det(rotation) < 0:
        u[:, -1] *= -1
        rotation = u @ vt
    mean[:3, :3] = rotation
    return mean
