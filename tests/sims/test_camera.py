"""The head camera: its pinhole model agrees with PyBullet's renders."""

import numpy as np
import pybullet
import pytest

from perception.misalignment import Plane, pixel_to_plane_world, region_centroid_px
from sims.camera import CameraSpec, render, render_alone

CAMERA = CameraSpec(width_px=160, height_px=120, eye_world=(0.05, -0.1, 0.7))


@pytest.fixture
def client():
    client_id = pybullet.connect(pybullet.DIRECT)
    yield client_id
    pybullet.disconnect(client_id)


def add_box(client_id, half_extents, position, rgba):
    visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half_extents,
                                        rgbaColor=rgba, physicsClientId=client_id)
    return pybullet.createMultiBody(0.0, -1, visual, position, physicsClientId=client_id)


def test_box_centroid_back_projects_to_its_world_position(client):
    box = add_box(client, (0.03, 0.03, 0.001), (0.08, 0.05, 0.0), (1, 0, 0, 1))
    frame = render(client, CAMERA)
    table = Plane(point_world=np.array([0.0, 0.0, 0.001]), normal_world=np.array([0.0, 0.0, 1.0]))
    point = pixel_to_plane_world(CAMERA.pinhole(), region_centroid_px(frame.body_id == box), table)
    metres_per_px = 0.7 / CAMERA.pinhole().fy_px
    np.testing.assert_allclose(point[:2], [0.08, 0.05], atol=metres_per_px)


def test_segmentation_separates_bodies_and_links(client):
    low = add_box(client, (0.05, 0.05, 0.001), (0.0, 0.0, 0.0), (0, 1, 0, 1))
    high = add_box(client, (0.02, 0.02, 0.001), (0.0, 0.0, 0.01), (0, 0, 1, 1))
    frame = render(client, CAMERA)
    assert {low, high} <= set(np.unique(frame.body_id))
    assert set(np.unique(frame.link_index[frame.body_id >= 0])) == {-1}
    assert np.all(frame.body_id[frame.body_id < 0] == -1)


def test_template_alone_is_amodal_and_leaves_colours_as_they_were(client):
    low = add_box(client, (0.05, 0.05, 0.001), (0.0, 0.0, 0.0), (0, 1, 0, 1))
    high = add_box(client, (0.02, 0.02, 0.001), (0.0, 0.0, 0.01), (0, 0, 1, 1))
    before = render(client, CAMERA)
    template = render_alone(client, CAMERA, low)
    hidden_under_high = template.mask & (before.body_id == high)
    assert hidden_under_high.sum() > 20
    assert np.all(template.appearance[hidden_under_high, 1] > 100)  # green where high was
    after = render(client, CAMERA)
    np.testing.assert_array_equal(before.rgb, after.rgb)
