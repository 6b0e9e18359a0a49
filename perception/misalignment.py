"""Misalignment δ parallel to the contact surface (paper, Eq. 2): δ_t = (x_B − x_A) − g_t.

x_A, x_B are the objects' positions and g_t the goal offset of B from A. In the image they are
region centroids [px]; with a pinhole camera and the contact plane they become points on that
plane [m], and δ is the in-plane part of their difference.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PinholeCamera:
    """A pinhole camera: intrinsics [px] and its pose.

    The camera frame is OpenCV's: x right, y down, z forward along the optical axis.
    transform_camera_to_world: 4x4 homogeneous transform taking camera-frame points to world [m].
    """

    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    transform_camera_to_world: np.ndarray

    def __post_init__(self) -> None:
        transform = np.asarray(self.transform_camera_to_world, dtype=float)
        if transform.shape != (4, 4):
            raise ValueError(f"transform_camera_to_world must be 4x4, got shape {transform.shape}")
        if self.fx_px <= 0 or self.fy_px <= 0:
            raise ValueError(f"focal lengths must be positive, got fx={self.fx_px}, fy={self.fy_px}")
        object.__setattr__(self, "transform_camera_to_world", transform)

    def ray_world(self, pixel_uv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Origin [m] and unit direction (world frame) of the ray through pixel (u, v) [px]."""
        u, v = np.asarray(pixel_uv, dtype=float)
        direction_camera = np.array([(u - self.cx_px) / self.fx_px, (v - self.cy_px) / self.fy_px, 1.0])
        rotation = self.transform_camera_to_world[:3, :3]
        direction_world = rotation @ direction_camera
        return self.transform_camera_to_world[:3, 3].copy(), direction_world / np.linalg.norm(direction_world)


@dataclass(frozen=True)
class Plane:
    """A plane in the world: a point on it [m] and its normal (normalised on construction)."""

    point_world: np.ndarray
    normal_world: np.ndarray

    def __post_init__(self) -> None:
        normal = np.asarray(self.normal_world, dtype=float)
        length = np.linalg.norm(normal)
        if normal.shape != (3,) or length == 0.0:
            raise ValueError(f"normal_world must be a non-zero 3-vector, got {self.normal_world!r}")
        object.__setattr__(self, "normal_world", normal / length)
        object.__setattr__(self, "point_world", np.asarray(self.point_world, dtype=float))


def region_centroid_px(mask: np.ndarray) -> np.ndarray:
    """Centroid (u, v) [px] of a bool region; u is the column, v the row."""
    if not isinstance(mask, np.ndarray) or mask.dtype != bool or mask.ndim != 2:
        raise ValueError(f"mask must be a 2-D bool array, got {getattr(mask, 'dtype', type(mask))}")
    rows, cols = np.nonzero(mask)
    if rows.size == 0:
        raise ValueError("mask is empty: an empty region has no centroid")
    return np.array([cols.mean(), rows.mean()])


def misalignment_px(mask_a: np.ndarray, mask_b: np.ndarray,
                    goal_offset_px: np.ndarray = np.zeros(2)) -> np.ndarray:
    """δ in the image [px]: (centroid_B − centroid_A) − g, as (du, dv)."""
    return region_centroid_px(mask_b) - region_centroid_px(mask_a) - np.asarray(goal_offset_px, float)


def pixel_to_plane_world(camera: PinholeCamera, pixel_uv: np.ndarray, plane: Plane) -> np.ndarray:
    """The point [m, world] where the ray through pixel (u, v) meets the plane."""
    origin, direction = camera.ray_world(pixel_uv)
    facing = float(direction @ plane.normal_world)
    if abs(facing) < 1e-9:
        raise ValueError(f"the ray through pixel {tuple(pixel_uv)} runs parallel to the plane")
    distance = float((plane.point_world - origin) @ plane.normal_world) / facing
    if distance <= 0.0:
        raise ValueError(f"the plane lies behind the camera along the ray through pixel {tuple(pixel_uv)}")
    return origin + distance * direction


def misalignment_m(camera: PinholeCamera, plane: Plane, mask_a: np.ndarray, mask_b: np.ndarray,
                   goal_offset_world_m: np.ndarray = np.zeros(3)) -> np.ndarray:
    """δ on the contact plane [m, world]: (x_B − x_A) − g, with its normal component removed.

    x_A, x_B: the regions' centroids back-projected onto the plane; g: the goal offset of B from
    A in the world [m].
    """
    point_a = pixel_to_plane_world(camera, region_centroid_px(mask_a), plane)
    point_b = pixel_to_plane_world(camera, region_centroid_px(mask_b), plane)
    delta = point_b - point_a - np.asarray(goal_offset_world_m, dtype=float)
    return delta - (delta @ plane.normal_world) * plane.normal_world
