"""The head camera: its pinhole model agrees with PyBullet's renders."""

import cv2
import numpy as np
import pybullet
import pytest

from perception.misalignment import Plane, pixel_to_plane_world, region_centroid_px
from perception.tracker import project
from sims.camera import CameraSpec, render, render_alone
from sims.parts import add_compound, cylinder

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


@pytest.mark.parametrize("size_px", [(160, 120), (320, 240), (321, 241)])
def test_a_turned_boxs_outline_is_where_the_pinhole_projects_it(client, size_px):
    """Every pixel whose centre the projected box covers, and no other: the principal point is
    where TinyRenderer's raster has it (at ((W − 1)/2, (H − 1)/2) the outline sat 0.5 px left of
    and 0.5 px below the render's, at every size). Turned, so that its edges cross pixels at every
    fraction and half a pixel shows."""
    camera = CameraSpec(width_px=size_px[0], height_px=size_px[1], eye_world=(0.05, -0.1, 0.7))
    half_extents = np.array([0.05, 0.03, 0.02])
    for position, yaw_rad in (((0.0, 0.0, 0.02), 0.4), ((0.15, 0.1, 0.02), 0.9), ((-0.12, -0.08, 0.05), 2.0)):
        orientation_xyzw = pybullet.getQuaternionFromEuler((0.0, 0.0, yaw_rad))
        visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half_extents, physicsClientId=client)
        box = pybullet.createMultiBody(0.0, -1, visual, position, orientation_xyzw, physicsClientId=client)
        rendered = render(client, camera).body_id == box
        pybullet.removeBody(box, physicsClientId=client)
        rotation = np.array(pybullet.getMatrixFromQuaternion(orientation_xyzw)).reshape(3, 3)
        corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * half_extents
        pixels = project(camera.pinhole(), corners @ rotation.T + position)
        hull = cv2.convexHull(pixels.astype(np.float32)).reshape(-1, 2)
        inside = np.array([cv2.pointPolygonTest(hull, (float(u), float(v)), True)
                           for v, u in np.ndindex(rendered.shape)]).reshape(rendered.shape)
        assert not np.any(rendered & (inside < -0.1)) and not np.any(~rendered & (inside > 0.1))
        assert rendered.sum() > 50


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


def test_link_template_includes_what_the_bodys_other_links_cover_of_it(client):
    low = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=(0.05, 0.05, 0.001), rgbaColor=(0, 1, 0, 1),
                                     physicsClientId=client)
    high = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=(0.02, 0.02, 0.001), rgbaColor=(0, 0, 1, 1),
                                      physicsClientId=client)
    body = pybullet.createMultiBody(
        0.0, -1, low, (0, 0, 0), linkMasses=[0.0], linkCollisionShapeIndices=[-1], linkVisualShapeIndices=[high],
        linkPositions=[(0, 0, 0.01)], linkOrientations=[(0, 0, 0, 1)], linkInertialFramePositions=[(0, 0, 0)],
        linkInertialFrameOrientations=[(0, 0, 0, 1)], linkParentIndices=[0], linkJointTypes=[pybullet.JOINT_FIXED],
        linkJointAxis=[(0, 0, 1)], physicsClientId=client)
    before = render(client, CAMERA)
    base = render_alone(client, CAMERA, body, links=(-1,))
    under_the_link = (before.body_id == body) & (before.link_index == 0)
    assert under_the_link.sum() > 20 and base.mask[under_the_link].all()
    np.testing.assert_array_equal(before.rgb, render(client, CAMERA).rgb)


def test_templates_leave_a_two_coloured_compound_as_it_was(client):
    lid = add_compound(client, [cylinder(0.04, 0.005, (0, 0, 0))],
                       [cylinder(0.04, 0.005, (0, 0, 0), (0.85, 0.85, 0.3, 1.0)),
                        cylinder(0.01, 0.01, (0, 0, 0.005), (0.1, 0.1, 0.1, 1.0))], 0.3, (0.0, 0.0, 0.0))
    pot = add_box(client, (0.02, 0.02, 0.001), (0.08, 0.0, 0.0), (1, 0, 0, 1))
    before = render(client, CAMERA)
    render_alone(client, CAMERA, pot)
    after = render(client, CAMERA)
    assert (before.body_id == lid).sum() > 100
    np.testing.assert_array_equal(before.rgb, after.rgb)


def test_a_link_drawn_in_several_colours_is_refused(client):
    shapes = pybullet.createVisualShapeArray(
        [pybullet.GEOM_BOX, pybullet.GEOM_BOX], halfExtents=[[0.02, 0.02, 0.001], [0.01, 0.01, 0.002]],
        rgbaColors=[[1, 0, 0, 1], [0, 0, 0, 1]], physicsClientId=client)
    two_coloured = pybullet.createMultiBody(0.0, -1, shapes, (0, 0, 0), physicsClientId=client)
    other = add_box(client, (0.02, 0.02, 0.001), (0.08, 0.0, 0.0), (0, 1, 0, 1))
    with pytest.raises(ValueError, match=f"body {two_coloured} link -1 has visual shapes of several colours"):
        render_alone(client, CAMERA, other)
