"""Parts scenes are assembled from: pans, dishes, eggs, spatulas, sheets, folders, lids.

Every part is a rigid PyBullet body; thin and flexible things (paper, a fried egg's rim) are
thin convex shapes with Bullet's collision margin set to 0.1 mm (the default ~1 mm makes a 1 mm
sheet act 3 mm thick). Dimensions are [m], masses [kg], positions world frame, quaternions
(x, y, z, w). Each function returns the body id.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pybullet

from sims.part_specs import (
    BendingSheetSpec,
    BevelledDiscSpec,
    BoxSpec,
    CylinderSpec,
    DishSpec,
    EggSpec,
    FolderSpec,
    LidSpec,
    MeshSpec,
    PanSpec,
    SpatulaSpec,
    TraySpec,
    UrdfSpec,
)

THIN_MARGIN_M = 1e-4


def _finish(client: int, body: int, friction: float, links: int = 0) -> int:
    for link in range(-1, links):
        pybullet.changeDynamics(body, link, collisionMargin=THIN_MARGIN_M, lateralFriction=friction,
                                physicsClientId=client)
    return body


def ring_vertices(radii_heights: list[tuple[float, float]], segments: int = 24) -> list[list[float]]:
    """Vertices of a convex solid of revolution through (radius, height) rings, z up from 0."""
    return [[radius * math.cos(2 * math.pi * k / segments), radius * math.sin(2 * math.pi * k / segments),
             height] for radius, height in radii_heights for k in range(segments)]


def wedge_vertices(length_m: float, width_m: float, front_thickness_m: float,
                   back_thickness_m: float) -> list[list[float]]:
    """A flat-bottomed wedge along +x: thin front edge at +length/2, bottom at z = 0."""
    half_l, half_w = length_m / 2, width_m / 2
    return [[-half_l, -half_w, 0.0], [-half_l, half_w, 0.0], [half_l, -half_w, 0.0], [half_l, half_w, 0.0],
            [-half_l, -half_w, back_thickness_m], [-half_l, half_w, back_thickness_m],
            [half_l, -half_w, front_thickness_m], [half_l, half_w, front_thickness_m]]


# PyBullet's createVisualShapeArray crashes beyond 16 shapes (3.2.7), so the visible rim has
# fewer, wider segments than the colliding one.
_MAX_VISUAL_SHAPES = 16


@dataclass(frozen=True)
class Piece:
    """One primitive of a compound body: a box (half_extents [m]) or a cylinder (radius,
    length [m]) at a place and orientation (x, y, z, w) in the body's frame, with a colour."""

    kind: int
    position: tuple[float, float, float]
    orientation_xyzw: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    half_extents: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius_m: float = 0.0
    length_m: float = 0.0
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)


def box(half_extents, position, orientation_xyzw=(0.0, 0.0, 0.0, 1.0), rgba=(0.8, 0.8, 0.8, 1.0)) -> Piece:
    return Piece(pybullet.GEOM_BOX, tuple(position), tuple(orientation_xyzw), tuple(half_extents), rgba=rgba)


def cylinder(radius_m, length_m, position, rgba=(0.8, 0.8, 0.8, 1.0),
             orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> Piece:
    """A cylinder along its frame's z."""
    return Piece(pybullet.GEOM_CYLINDER, tuple(position), tuple(orientation_xyzw), radius_m=radius_m,
                 length_m=length_m, rgba=rgba)


def add_compound(client: int, colliding: list[Piece], visible: list[Piece], mass_kg: float,
                 position, orientation_xyzw=(0.0, 0.0, 0.0, 1.0), friction: float = 0.5) -> int:
    """One rigid body of several primitives; ``visible`` may be coarser than ``colliding``
    (at most 16 pieces). Visible pieces of another colour than the first are drawn by
    fixed links of their own, one per colour: PyBullet keeps one colour per link once
    any colour is changed (as ``sims.camera.render_alone`` does to hide bodies), so a
    two-coloured link — a lid with a black knob — would come back in one colour."""
    if len(visible) > _MAX_VISUAL_SHAPES:
        raise ValueError(f"at most {_MAX_VISUAL_SHAPES} visible pieces, got {len(visible)}")

    def arrays(pieces: list[Piece]) -> dict:
        return {"shapeTypes": [p.kind for p in pieces], "radii": [p.radius_m for p in pieces],
                "lengths": [p.length_m for p in pieces], "halfExtents": [list(p.half_extents) for p in pieces]}

    def visual_shape(pieces: list[Piece]) -> int:
        return pybullet.createVisualShapeArray(
            **arrays(pieces), visualFramePositions=[list(p.position) for p in pieces],
            visualFrameOrientations=[list(p.orientation_xyzw) for p in pieces],
            rgbaColors=[list(p.rgba) for p in pieces], physicsClientId=client)

    collision = pybullet.createCollisionShapeArray(
        **arrays(colliding), collisionFramePositions=[list(p.position) for p in colliding],
        collisionFrameOrientations=[list(p.orientation_xyzw) for p in colliding], physicsClientId=client)
    by_colour: dict[tuple[float, ...], list[Piece]] = {}
    for piece in visible:
        by_colour.setdefault(tuple(piece.rgba), []).append(piece)
    base, *others = by_colour.values()
    body = pybullet.createMultiBody(mass_kg, collision, visual_shape(base), position, orientation_xyzw,
                                    **_drawing_links([visual_shape(pieces) for pieces in others]),
                                    physicsClientId=client)
    return _finish(client, body, friction)


def _drawing_links(visual_shapes: list[int]) -> dict:
    """createMultiBody's link arguments for links that only draw: one per visual shape, fixed
    at the base's frame, 1 g, no collision — a colour of its own for each (a knob, a yolk)."""
    count = len(visual_shapes)
    return {"linkMasses": [0.001] * count, "linkCollisionShapeIndices": [-1] * count,
            "linkVisualShapeIndices": visual_shapes, "linkPositions": [(0, 0, 0)] * count,
            "linkOrientations": [(0, 0, 0, 1)] * count, "linkInertialFramePositions": [(0, 0, 0)] * count,
            "linkInertialFrameOrientations": [(0, 0, 0, 1)] * count, "linkParentIndices": [0] * count,
            "linkJointTypes": [pybullet.JOINT_FIXED] * count, "linkJointAxis": [(0, 0, 1)] * count}


def _pan_pieces(spec: PanSpec, rim_segments: int) -> list[Piece]:
    """Bottom disc, handle, rim boxes leaning out. The handle comes before the rim: PyBullet's
    closest-point query, which tells whether a hand's pads touch a part, sees only the first 16
    pieces of a compound, and the handle is what a hand holds."""
    pieces = [cylinder(spec.radius_m + 0.006, spec.bottom_thickness_m, (0, 0, spec.bottom_thickness_m / 2),
                       spec.rgba)]
    if spec.handle_length_m > 0:
        pieces.append(box((0.012, spec.handle_length_m / 2, 0.006),
                          (0, spec.radius_m + spec.handle_length_m / 2, spec.rim_height_m * 0.8), rgba=spec.rgba))
    segment_half = spec.radius_m * math.pi / rim_segments * 1.12
    middle = spec.radius_m + 0.004 + math.sin(spec.rim_lean_rad) * spec.rim_height_m / 2
    height = spec.bottom_thickness_m + math.cos(spec.rim_lean_rad) * spec.rim_height_m / 2
    for k in range(rim_segments):
        angle = 2 * math.pi * k / rim_segments
        pieces.append(box((0.002, segment_half, spec.rim_height_m / 2),
                          (middle * math.cos(angle), middle * math.sin(angle), height),
                          pybullet.getQuaternionFromEuler([0, -spec.rim_lean_rad, angle]), spec.rgba))
    return pieces


def add_pan(client: int, spec: PanSpec, position: tuple[float, float, float],
            orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """Pan (or pot) with its bottom's underside at ``position``."""
    visible_rim = _MAX_VISUAL_SHAPES - 1 - (spec.handle_length_m > 0)
    return add_compound(client, _pan_pieces(spec, spec.segments), _pan_pieces(spec, min(visible_rim, spec.segments)),
                        spec.mass_kg, position, orientation_xyzw, spec.friction)



def add_lid(client: int, spec: LidSpec, position: tuple[float, float, float],
            orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    pieces = [cylinder(spec.radius_m, 0.005, (0, 0, 0.0025), spec.rgba),
              cylinder(spec.ring_radius_m, 0.012, (0, 0, -0.006), spec.rgba),
              cylinder(0.015, spec.knob_height_m, (0, 0, 0.005 + spec.knob_height_m / 2), (0.1, 0.1, 0.1, 1.0))]
    return add_compound(client, pieces, pieces, spec.mass_kg, position, orientation_xyzw, spec.friction)


def add_egg(client: int, spec: EggSpec, position: tuple[float, float, float],
            orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """Egg with its bottom at ``position``."""
    collision, white = _bevelled_disc(client, spec, (0.97, 0.96, 0.92, 1.0))
    yolk = pybullet.createVisualShape(pybullet.GEOM_CYLINDER, radius=spec.radius_m * 0.38,
                                      length=0.004, rgbaColor=(1.0, 0.72, 0.05, 1.0),
                                      visualFramePosition=(spec.radius_m * 0.1, 0, spec.thickness_m / 2),
                                      physicsClientId=client)
    body = pybullet.createMultiBody(
        spec.mass_kg, collision, white, (position[0], position[1], position[2] + spec.thickness_m / 2),
        orientation_xyzw, **_drawing_links([yolk]), physicsClientId=client)
    return _finish(client, body, spec.friction)


def _bevelled_disc(client: int, spec: EggSpec | BevelledDiscSpec, rgba) -> tuple[int, int]:
    """Collision and visual shapes of a disc bevelled underneath and tapered on top, centred."""
    rings = [(spec.radius_m - spec.bevel_m, 0.0), (spec.radius_m, spec.bevel_height_m),
             (spec.radius_m - spec.taper_m, spec.thickness_m)]
    vertices = [[x, y, z - spec.thickness_m / 2] for x, y, z in ring_vertices(rings)]
    collision = pybullet.createCollisionShape(pybullet.GEOM_MESH, vertices=vertices, physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_MESH, vertices=vertices, indices=_hull_indices(len(rings), 24),
                                        rgbaColor=rgba, physicsClientId=client)
    return collision, visual


def add_bevelled_disc(client: int, spec: BevelledDiscSpec, position: tuple[float, float, float],
                      orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """A cookie with its bottom at ``position``."""
    collision, visual = _bevelled_disc(client, spec, spec.rgba)
    body = pybullet.createMultiBody(spec.mass_kg, collision, visual,
                                    (position[0], position[1], position[2] + spec.thickness_m / 2),
                                    orientation_xyzw, physicsClientId=client)
    return _finish(client, body, spec.friction)


def _hull_indices(rings: int, segments: int) -> list[int]:
    """Triangles of the ring solid's side walls and its two caps."""
    indices = []
    for ring in range(rings - 1):
        for k in range(segments):
            a, b = ring * segments + k, ring * segments + (k + 1) % segments
            c, d = a + segments, b + segments
            indices += [a, b, d, a, d, c]
    top = (rings - 1) * segments
    for k in range(1, segments - 1):
        indices += [0, k + 1, k, top, top + k, top + k + 1]
    return indices


def add_spatula(client: int, spec: SpatulaSpec, position: tuple[float, float, float],
                orientation_xyzw: tuple[float, float, float, float]) -> int:
    """Spatula whose blade centre (bottom face) is at ``position``."""
    blade_vertices = wedge_vertices(spec.blade_length_m, spec.blade_width_m, spec.front_thickness_m,
                                    spec.back_thickness_m)
    blade = pybullet.createCollisionShape(pybullet.GEOM_MESH, vertices=blade_vertices,
                                          physicsClientId=client)
    blade_visual = pybullet.createVisualShape(pybullet.GEOM_MESH, vertices=blade_vertices,
                                              indices=_wedge_indices(), rgbaColor=spec.rgba,
                                              physicsClientId=client)
    neck_half = (0.003, spec.blade_width_m / 2, 0.014)
    neck = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=neck_half, physicsClientId=client)
    # The neck is dark like the handle: seen over the egg it must not pass for the blade.
    neck_visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=neck_half,
                                             rgbaColor=(0.1, 0.1, 0.1, 1.0), physicsClientId=client)
    handle_half = (spec.handle_length_m / 2, 0.008, 0.005)
    handle = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=handle_half, physicsClientId=client)
    handle_visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=handle_half,
                                               rgbaColor=(0.1, 0.1, 0.1, 1.0), physicsClientId=client)
    neck_position = (-spec.blade_length_m / 2 - 0.006, 0.0, 0.012)
    rise = spec.handle_rise_rad
    handle_position = (-spec.blade_length_m / 2 - 0.01 - math.cos(rise) * spec.handle_length_m / 2, 0.0,
                       0.024 + math.sin(rise) * spec.handle_length_m / 2)
    body = pybullet.createMultiBody(
        spec.mass_kg * 0.6, blade, blade_visual, position, orientation_xyzw,
        linkMasses=[spec.mass_kg * 0.1, spec.mass_kg * 0.3],
        linkCollisionShapeIndices=[neck, handle], linkVisualShapeIndices=[neck_visual, handle_visual],
        linkPositions=[neck_position, handle_position],
        linkOrientations=[pybullet.getQuaternionFromEuler([0, -0.5, 0]),
                          pybullet.getQuaternionFromEuler([0, rise, 0])],  # +x down: rising to the back
        linkInertialFramePositions=[(0, 0, 0)] * 2, linkInertialFrameOrientations=[(0, 0, 0, 1)] * 2,
        linkParentIndices=[0, 0], linkJointTypes=[pybullet.JOINT_FIXED] * 2,
        linkJointAxis=[(0, 0, 1)] * 2, physicsClientId=client)
    return _finish(client, body, spec.friction, links=2)



def _wedge_indices() -> list[int]:
    return [0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6,
            1, 3, 5, 3, 7, 5]


def add_dish(client: int, spec: DishSpec, position: tuple[float, float, float],
             orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """A flat plate, fixed on the table, its underside at ``position``."""
    collision = pybullet.createCollisionShape(pybullet.GEOM_CYLINDER, radius=spec.radius_m,
                                              height=spec.thickness_m, physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_CYLINDER, radius=spec.radius_m,
                                        length=spec.thickness_m, rgbaColor=spec.rgba,
                                        physicsClientId=client)
    body = pybullet.createMultiBody(0.0, collision, visual,
                                    (position[0], position[1], position[2] + spec.thickness_m / 2),
                                    orientation_xyzw, physicsClientId=client)
    return _finish(client, body, spec.friction)


def add_box(client: int, half_extents: tuple[float, float, float], mass_kg: float,
            position: tuple[float, float, float], orientation_xyzw=(0, 0, 0, 1),
            rgba=(0.8, 0.8, 0.8, 1.0), friction: float = 0.5) -> int:
    """A box: a sheet when one half extent is a fraction of a millimetre."""
    collision = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half_extents,
                                              physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half_extents, rgbaColor=rgba,
                                        physicsClientId=client)
    body = pybullet.createMultiBody(mass_kg, collision, visual, position, orientation_xyzw,
                                    physicsClientId=client)
    return _finish(client, body, friction)


def add_bending_sheet(client: int, spec: BendingSheetSpec, position: tuple[float, float, float],
                      orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """The body's frame is the flat sheet's centre; link 0 is the leaf."""
    half_x, half_y, half_z = spec.half_extents_m
    leaf_half_y = half_y - spec.held_m / 2
    held_y = -half_y + spec.held_m / 2
    hinge_y = -half_y + spec.held_m
    held_mass = spec.mass_kg * spec.held_m / (2 * half_y)

    def shapes(half_extents, centre):
        return (pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half_extents,
                                              collisionFramePosition=centre, physicsClientId=client),
                pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half_extents, rgbaColor=spec.rgba,
                                           visualFramePosition=centre, physicsClientId=client))

    held_collision, held_visual = shapes((half_x, spec.held_m / 2, half_z), (0, held_y, 0))
    leaf_collision, leaf_visual = shapes((half_x, leaf_half_y, half_z), (0, leaf_half_y, 0))
    # The base's inertial frame stays at the body's frame (PyBullet reports a body's pose at it);
    # the held strip's mass is small and always in the hand.
    body = pybullet.createMultiBody(
        held_mass, held_collision, held_visual, position, orientation_xyzw,
        linkMasses=[spec.mass_kg - held_mass], linkCollisionShapeIndices=[leaf_collision],
        linkVisualShapeIndices=[leaf_visual], linkPositions=[(0, hinge_y, 0)],
        linkOrientations=[(0, 0, 0, 1)], linkInertialFramePositions=[(0, leaf_half_y, 0)],
        linkInertialFrameOrientations=[(0, 0, 0, 1)], linkParentIndices=[0],
        linkJointTypes=[pybullet.JOINT_REVOLUTE], linkJointAxis=[(1, 0, 0)], physicsClientId=client)
    pybullet.setJointMotorControl2(body, 0, pybullet.POSITION_CONTROL, targetPosition=0.0,
                                   force=spec.bend_torque_nm, physicsClientId=client)
    pybullet.changeDynamics(body, 0, jointLowerLimit=-spec.max_bend_rad, jointUpperLimit=spec.max_bend_rad,
                            physicsClientId=client)
    return _finish(client, body, spec.friction, links=1)


def add_folder(client: int, spec: FolderSpec, position: tuple[float, float, float],
               orientation_xyzw=(0, 0, 0, 1)) -> int:
    inside = spec.length_m - spec.lip_m
    opening_angle = math.atan2(spec.gap_m, inside)
    thickness = spec.sheet_thickness_m
    curl = spec.lip_curl_m
    # The front sheet leans down from the opening to the closed edge; its flare turns up, the
    # lip's edge curls down, so an edge that meets either is turned aside rather than stopped.
    pieces = [
        box((spec.width_m / 2, spec.length_m / 2, thickness / 2), (0, spec.length_m / 2, 0), rgba=spec.rgba),
        box((spec.width_m / 2, inside / 2 / math.cos(opening_angle), thickness / 2),
            (0, spec.lip_m + inside / 2, thickness + spec.gap_m / 2),
            pybullet.getQuaternionFromEuler([-opening_angle, 0, 0]), spec.rgba),
        box((spec.width_m / 2, spec.flare_m / 2, thickness / 2),
            (0, spec.lip_m - math.cos(spec.flare_rad) * spec.flare_m / 2,
             thickness + spec.gap_m + math.sin(spec.flare_rad) * spec.flare_m / 2),
            pybullet.getQuaternionFromEuler([-spec.flare_rad, 0, 0]), spec.rgba),
        box((spec.width_m / 2, curl / 2, thickness / 2),
            (0, -math.cos(spec.flare_rad) * curl / 2, -math.sin(spec.flare_rad) * curl / 2),
            pybullet.getQuaternionFromEuler([spec.flare_rad, 0, 0]), spec.rgba),
        # The fold between the lip and its curl is round, as bent paper is; two box corners
        # there would catch a sliding edge on a ledge a tenth of a millimetre high.
        cylinder(thickness / 2, spec.width_m, (0, 0, 0), spec.rgba,
                 pybullet.getQuaternionFromEuler([0, math.pi / 2, 0])),
    ]
    return add_compound(client, pieces, pieces, spec.mass_kg, position, orientation_xyzw, spec.friction)


def add_cylinder(client: int, spec: CylinderSpec, position: tuple[float, float, float],
                 orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """A cylinder (or disc) standing on its bottom's centre at ``position``."""
    pieces = [cylinder(spec.radius_m, spec.height_m, (0, 0, spec.height_m / 2), spec.rgba)]
    return add_compound(client, pieces, pieces, spec.mass_kg, position, orientation_xyzw, spec.friction)


def add_tray(client: int, spec: TraySpec, position: tuple[float, float, float],
             orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """A base plate with a 3 mm rim on its four sides, its bottom's centre at ``position``."""
    half_x, half_y = spec.half_extents_m
    rim_z = spec.thickness_m + spec.rim_height_m / 2
    half_rim = spec.rim_height_m / 2
    pieces = [box((half_x, half_y, spec.thickness_m / 2), (0, 0, spec.thickness_m / 2), rgba=spec.rgba),
              box((0.0015, half_y, half_rim), (half_x - 0.0015, 0, rim_z), rgba=spec.rgba),
              box((0.0015, half_y, half_rim), (-half_x + 0.0015, 0, rim_z), rgba=spec.rgba),
              box((half_x, 0.0015, half_rim), (0, half_y - 0.0015, rim_z), rgba=spec.rgba),
              box((half_x, 0.0015, half_rim), (0, -half_y + 0.0015, rim_z), rgba=spec.rgba)]
    return add_compound(client, pieces, pieces, spec.mass_kg, position, orientation_xyzw, spec.friction)


def add_urdf(client: int, spec: UrdfSpec, position: tuple[float, float, float],
             orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    body = pybullet.loadURDF(spec.file, position, orientation_xyzw, useFixedBase=spec.fixed,
                             globalScaling=spec.scale, physicsClientId=client)
    return _finish(client, body, spec.friction, links=pybullet.getNumJoints(body, physicsClientId=client))


def add_mesh(client: int, spec: MeshSpec, position: tuple[float, float, float],
             orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    scale = [spec.scale] * 3
    collision = pybullet.createCollisionShape(pybullet.GEOM_MESH, fileName=spec.file, meshScale=scale,
                                              physicsClientId=client)
    visual = pybullet.createVisualShape(pybullet.GEOM_MESH, fileName=spec.file, meshScale=scale,
                                        rgbaColor=spec.rgba, physicsClientId=client)
    body = pybullet.createMultiBody(spec.mass_kg, collision, visual, position, orientation_xyzw,
                                    physicsClientId=client)
    return _finish(client, body, spec.friction)


def _add_box_spec(client: int, spec: BoxSpec, position, orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    return add_box(client, spec.half_extents_m, spec.mass_kg, position, orientation_xyzw, spec.rgba,
                   spec.friction)


Builder = Callable[..., int]  # (client, spec, position, orientation_xyzw) -> body id
BUILDERS: dict[str, Builder] = {
    "box": _add_box_spec, "sheet": _add_box_spec, "cylinder": add_cylinder, "disc": add_cylinder,
    "tray": add_tray, "pan": add_pan, "lid": add_lid, "folder": add_folder, "bending_sheet": add_bending_sheet,
    "spatula": add_spatula, "egg": add_egg, "bevelled_disc": add_bevelled_disc, "dish": add_dish,
    "urdf": add_urdf, "mesh": add_mesh,
}


def apply_surface(client: int, body: int, lateral: float | None = None, spinning: float | None = None,
                  rolling: float | None = None, restitution: float | None = None) -> None:
    """Friction (lateral, spinning, rolling) and restitution on every link of a body."""
    values = {"lateralFriction": lateral, "spinningFriction": spinning, "rollingFriction": rolling,
              "restitution": restitution}
    given = {key: float(value) for key, value in values.items() if value is not None}
    if given:
        for link in range(-1, pybullet.getNumJoints(body, physicsClientId=client)):
            pybullet.changeDynamics(body, link, **given, physicsClientId=client)


def apply_texture(client: int, body: int, image: Path) -> None:
    """An image wrapped on every link of a body (its colours turned white so the image shows)."""
    texture = pybullet.loadTexture(str(image), physicsClientId=client)
    for link in range(-1, pybullet.getNumJoints(body, physicsClientId=client)):
        pybullet.changeVisualShape(body, link, textureUniqueId=texture, rgbaColor=(1, 1, 1, 1),
                                   physicsClientId=client)
