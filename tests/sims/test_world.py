"""The PyBullet world builds what a scene file says: parts from files beside it, surfaces,
textures, seeded draws, what the robot knows apart from what was drawn."""

import shutil

import cv2
import numpy as np
import pybullet
import pybullet_data
import pytest

from executive.loader import read_scene
from executive.worlds import build_world
from perception.tracker import project

SCENE = """\
format: contact-executive/scene/1
scene: files
description: parts from files beside the scene
draws:
  shift: {uniform: [-0.02, 0.02]}
  cube_spin: {choice: [0.0, 45.0, 90.0]}
objects:
  cube:
    part: urdf
    file: cube.urdf           # pybullet_data's 1 m cube
    scale: 0.05
    pose: {position_m: [0.35, 0.0, 0.026], offset_m: [$shift, 0.0], rpy_deg: [0, 0, $cube_spin]}
    surface: {lateral_friction: 0.9, spinning_friction: 0.01, rolling_friction: 0.002, restitution: 0.3}
  block:
    part: mesh
    file: cube.obj
    scale: 0.04
    mass_kg: 0.2
    pose: {position_m: [0.3, -0.1, 0.03]}
  card:
    part: box
    half_extents_m: [0.04, 0.03, 0.002]
    texture: card.png
    pose: {position_m: [0.2, 0.0, 0.002]}
regions:
  cube: cube
  block: block
skills:
  push: {skill: place_on, hand: right, object: cube, onto: cube, rest_height_m: 0.03}
truths:
  cube_up: {above: cube, z_m: 0.0}
"""


@pytest.fixture
def scene_file(tmp_path):
    for name in ("cube.urdf", "cube.obj"):
        shutil.copy(f"{pybullet_data.getDataPath()}/{name}", tmp_path / name)
    shutil.copy(f"{pybullet_data.getDataPath()}/checker_blue.png", tmp_path / "card.png")
    path = tmp_path / "files.yaml"
    path.write_text(SCENE)
    return path


def test_parts_from_files_beside_the_scene_are_built_with_their_surfaces(scene_file):
    world, evaluation, draws = build_world(read_scene(scene_file), 4)
    try:
        station = world.station
        client = station.client_id
        cube = station.body("cube")
        lateral, restitution, rolling, spinning = (pybullet.getDynamicsInfo(cube, -1, physicsClientId=client)[i]
                                                   for i in (1, 5, 6, 7))
        assert (lateral, restitution, rolling, spinning) == pytest.approx((0.9, 0.3, 0.002, 0.01))
        position, orientation = station.pose("cube")
        assert position[0] == pytest.approx(0.35 + draws["shift"], abs=2e-3)
        yaw_deg = np.degrees(pybullet.getEulerFromQuaternion(orientation)[2])
        assert yaw_deg == pytest.approx(draws["cube_spin"], abs=0.5)
        assert station.pose("block")[0][2] > 0.0 and evaluation.ground_truth() == {"cube_up": True}
        # The robot knows the cube's declared place, not where the draw put it.
        np.testing.assert_allclose(world.knowledge.place("cube"), [0.35, 0.0, 0.026])
        assert world.start_region("block").view.mask.any()
    finally:
        evaluation.close()


def test_the_same_seed_draws_the_same_scene_and_another_seed_another(scene_file):
    scene = read_scene(scene_file)
    firsts = [build_world(scene, seed) for seed in (4, 4, 5)]
    try:
        poses = [np.concatenate(world.station.pose("cube")) for world, _, _ in firsts]
        np.testing.assert_array_equal(poses[0], poses[1])
        assert not np.array_equal(poses[0], poses[2])
    finally:
        for _, evaluation, _ in firsts:
            evaluation.close()


LID_SCENE = """\
format: contact-executive/scene/1
scene: coloured
description: a lid coloured per link
objects:
  lid:
    part: lid
    link_rgba: [[0.8, 0.2, 0.2, 1.0], [0.1, 0.1, 0.9, 1.0]]   # the disc red, the knob blue
    pose: {position_m: [0.3, 0.0, 0.0]}
regions:
  lid: lid
skills:
  put: {skill: place_on, hand: right, object: lid, onto: lid, rest_height_m: 0.03}
truths:
  lid_down: {below: lid, z_m: 0.05}
"""


def test_each_link_takes_the_colour_the_scene_gives_it(tmp_path):
    path = tmp_path / "coloured.yaml"
    path.write_text(LID_SCENE)
    world, evaluation, _ = build_world(read_scene(path), 0)
    try:
        client, lid = world.station.client_id, world.station.body("lid")
        colours = {shape[1]: shape[7] for shape in pybullet.getVisualShapeData(lid, physicsClientId=client)}
        assert colours[-1] == pytest.approx((0.8, 0.2, 0.2, 1.0)) and colours[0] == pytest.approx((0.1, 0.1, 0.9, 1.0))
    finally:
        evaluation.close()


def test_more_colours_than_the_part_has_links_is_refused_when_built(tmp_path):
    path = tmp_path / "coloured.yaml"
    path.write_text(LID_SCENE.replace("[0.1, 0.1, 0.9, 1.0]]", "[0.1, 0.1, 0.9, 1.0], null, [0, 0, 0, 1]]"))
    with pytest.raises(Exception, match="lid.link_rgba gives 4 colours; a lid as built here has 2 link"):
        build_world(read_scene(path), 0)


SIDES_SCENE = """\
format: contact-executive/scene/1
scene: sides
description: a tea box on a coaster beside a tray
objects:
  coaster: {part: disc, radius_m: 0.05, height_m: 0.006, mass_kg: 0.0, pose: {position_m: [0.32, 0.02, 0.0]}}
  tea: {part: box, half_extents_m: [0.04, 0.028, 0.02], pose: {position_m: [0.32, 0.02, 0.026]}}
  tray: {part: tray, half_extents_m: [0.07, 0.055], pose: {position_m: [0.3, -0.15, 0.0]}}
regions: {coaster: coaster, tea: tea, tray: tray}
skills:
  put_tea: {skill: place_on, hand: right, object: tea, onto: coaster, rest_height_m: 0.027}
truths:
  tea_on_coaster: {contact: [tea, coaster]}
"""


def test_a_region_is_given_with_its_parts_hull_which_outlines_it_where_it_stands(tmp_path):
    """A box's corners and a disc's rims, their sides as tall as their sizes; a tray's hull is
    not known (its sides 0). Projected from the pose given with it, the hull covers the region's
    pixels: the box's all and only, the disc's to a 32-gon's edge."""
    path = tmp_path / "sides.yaml"
    path.write_text(SIDES_SCENE)
    world, evaluation, _ = build_world(read_scene(path), 0)
    try:
        starts = {name: world.start_region(name) for name in ("tea", "coaster", "tray")}
        assert [starts[name].sides_m for name in ("tea", "coaster", "tray")] == pytest.approx([0.04, 0.006, 0.0])
        assert starts["tray"].hull_object_m is None
        for name, least_iou in (("tea", 1.0), ("coaster", 0.95)):
            start = starts[name]
            pose = start.transform_object_to_world
            pixels = project(world.camera, start.hull_object_m @ pose[:3, :3].T + pose[:3, 3])
            hull = cv2.convexHull(pixels.astype(np.float32)).reshape(-1, 2)
            inside = np.array([cv2.pointPolygonTest(hull, (float(u), float(v)), False) >= 0
                               for v, u in np.ndindex(start.view.mask.shape)]).reshape(start.view.mask.shape)
            iou = (inside & start.view.mask).sum() / (inside | start.view.mask).sum()
            assert iou >= least_iou, name
    finally:
        evaluation.close()


BOX_OBJ_CORNERS = [(x, y, z) for x in (-0.04, 0.04) for y in (-0.028, 0.028) for z in (-0.02, 0.02)]
# Face-centre and inner vertices first: none lies on the hull's corners, the outline.
BOX_OBJ = "".join(f"v {x} {y} {z}\n" for x, y, z in [(0.0, 0.0, 0.0), (0.04, 0.0, 0.0), (0.0, 0.0, 0.02)]
                  + BOX_OBJ_CORNERS) + "".join(
    f"f {a + 3} {b + 3} {c + 3}\n" for a, b, c in [(1, 3, 4), (1, 4, 2), (5, 6, 8), (5, 8, 7), (1, 2, 6), (1, 6, 5),
                                                   (3, 7, 8), (3, 8, 4), (1, 5, 7), (1, 7, 3), (2, 4, 8), (2, 8, 6)])


@pytest.mark.parametrize("convex", [True, False])
def test_a_mesh_declared_convex_is_outlined_by_its_outermost_vertices(tmp_path, convex):
    """The tea box as an OBJ mesh: declared convex, its hull is its eight corners (not its inner
    or face-centre vertices) and outlines its region at t = 0; not declared, no hull is known and
    its region is carried as seen."""
    (tmp_path / "tea.obj").write_text(BOX_OBJ)
    path = tmp_path / "sides.yaml"
    mesh = (f"tea: {{part: mesh, file: tea.obj, convex: {str(convex).lower()}, "
            "pose: {position_m: [0.32, 0.02, 0.026]}}")
    path.write_text(SIDES_SCENE.replace(
        "tea: {part: box, half_extents_m: [0.04, 0.028, 0.02], pose: {position_m: [0.32, 0.02, 0.026]}}", mesh))
    world, evaluation, _ = build_world(read_scene(path), 0)
    try:
        start = world.start_region("tea")
        if not convex:
            assert start.hull_object_m is None and start.sides_m == 0.0
            return
        assert sorted(map(tuple, np.round(start.hull_object_m, 6))) == sorted(BOX_OBJ_CORNERS)
        pose = start.transform_object_to_world
        pixels = project(world.camera, start.hull_object_m @ pose[:3, :3].T + pose[:3, 3])
        hull = cv2.convexHull(pixels.astype(np.float32)).reshape(-1, 2)
        inside = np.array([cv2.pointPolygonTest(hull, (float(u), float(v)), False) >= 0
                           for v, u in np.ndindex(start.view.mask.shape)]).reshape(start.view.mask.shape)
        assert (inside & start.view.mask).sum() / (inside | start.view.mask).sum() >= 0.99
    finally:
        evaluation.close()
