"""Misalignment δ (Eq. 2) in pixels and, through a pinhole camera and a plane, in metres."""

import numpy as np
import pytest

from perception.misalignment import (
    PinholeCamera,
    Plane,
    misalignment_m,
    misalignment_px,
    pixel_to_plane_world,
    region_centroid_px,
)
from tests.perception.synthetic import rectangle

# Looking straight down from 1 m: camera x = world x, camera y = −world y, camera z = −world z.
DOWNWARD = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 1.0],
                     [0.0, 0.0, 0.0, 1.0]])
CAMERA = PinholeCamera(fx_px=200.0, fy_px=200.0, cx_px=79.5, cy_px=59.5,
                       transform_camera_to_world=DOWNWARD)
TABLE = Plane(point_world=np.zeros(3), normal_world=np.array([0.0, 0.0, 1.0]))


def test_centroid_is_column_then_row():
    np.testing.assert_allclose(region_centroid_px(rectangle(10, 20, 30, 50)), [39.5, 14.5])


def test_misalignment_px_is_centroid_difference_minus_goal():
    a, b = rectangle(10, 20, 30, 50), rectangle(10, 20, 40, 60)
    np.testing.assert_allclose(misalignment_px(a, b), [10.0, 0.0])
    np.testing.assert_allclose(misalignment_px(a, b, goal_offset_px=[10.0, 0.0]), [0.0, 0.0])


def test_principal_point_meets_the_table_below_the_camera():
    np.testing.assert_allclose(pixel_to_plane_world(CAMERA, [79.5, 59.5], TABLE), [0, 0, 0], atol=1e-12)


def test_twenty_pixels_right_at_one_metre_and_f200_is_ten_centimetres():
    point = pixel_to_plane_world(CAMERA, [99.5, 59.5], TABLE)
    np.testing.assert_allclose(point, [0.1, 0.0, 0.0], atol=1e-12)


def test_misalignment_m_lies_in_the_plane_and_subtracts_the_goal():
    a, b = rectangle(50, 70, 60, 80), rectangle(40, 60, 80, 100)  # b: 20 px right, 10 px up
    delta = misalignment_m(CAMERA, TABLE, a, b)
    np.testing.assert_allclose(delta, [0.1, 0.05, 0.0], atol=1e-12)
    np.testing.assert_allclose(misalignment_m(CAMERA, TABLE, a, b, goal_offset_world_m=[0.1, 0.05, 0.3]),
                               [0.0, 0.0, 0.0], atol=1e-12)


def test_plane_behind_the_camera_is_an_error():
    above = Plane(point_world=np.array([0.0, 0.0, 2.0]), normal_world=np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="behind the camera"):
        pixel_to_plane_world(CAMERA, [79.5, 59.5], above)


def test_empty_region_has_no_centroid():
    with pytest.raises(ValueError, match="mask is empty"):
        region_centroid_px(np.zeros((4, 4), bool))


def test_bad_camera_pose_shape_is_refused():
    with pytest.raises(ValueError, match="must be 4x4"):
        PinholeCamera(fx_px=1.0, fy_px=1.0, cx_px=0.0, cy_px=0.0, transform_camera_to_world=np.eye(3))
