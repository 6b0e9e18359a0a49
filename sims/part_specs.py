"""The parts scenes are assembled from, as data: each kind's fields with their defaults, the
frame its pose places, and its grip anchors. No simulation here (sims.parts builds them), so
the task loader can check a scene file without PyBullet.

Dimensions [m], masses [kg] (0: fixed in place), colours RGBA in [0, 1], friction coefficients
without unit.
"""

from __future__ import annotations

import importlib.metadata
import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields

import numpy as np

from skills.scene import PartKind


@dataclass(frozen=True)
class PanSpec:
    """A frying pan or a pot: flat bottom, a rim of boxes leaning out by ``rim_lean_rad`` (0 for
    a pot's wall), a handle along +y of its frame (none when ``handle_length_m`` is 0)."""

    radius_m: float = 0.16
    bottom_thickness_m: float = 0.004
    rim_height_m: float = 0.03
    rim_lean_rad: float = 0.35
    handle_length_m: float = 0.16
    mass_kg: float = 0.8
    friction: float = 0.4
    rgba: tuple[float, float, float, float] = (0.18, 0.18, 0.2, 1.0)
    segments: int = 28


@dataclass(frozen=True)
class LidSpec:
    """A pot lid: a disc, a ring underneath that seats inside the pot's wall, a knob on top.
    The body's frame is the disc's bottom centre."""

    radius_m: float = 0.10
    ring_radius_m: float = 0.087
    knob_height_m: float = 0.03
    mass_kg: float = 0.5
    friction: float = 0.6
    rgba: tuple[float, float, float, float] = (0.85, 0.85, 0.3, 1.0)


@dataclass(frozen=True)
class EggSpec:
    """A fried egg: a disc whose edge is bevelled underneath (a thin, lifting rim) and tapered
    on top, with a yolk. radius_m is the widest radius, at bevel_height_m above the bottom."""

    radius_m: float = 0.04
    thickness_m: float = 0.006
    bevel_m: float = 0.006
    bevel_height_m: float = 0.0015
    taper_m: float = 0.01
    mass_kg: float = 0.05
    friction: float = 0.4


@dataclass(frozen=True)
class BevelledDiscSpec:
    """A cookie, a pancake: a disc bevelled underneath and tapered on top like the egg, of one
    colour. Its pose is its bottom's centre."""

    radius_m: float = 0.035
    thickness_m: float = 0.008
    bevel_m: float = 0.004
    bevel_height_m: float = 0.002
    taper_m: float = 0.004
    mass_kg: float = 0.02
    friction: float = 0.5
    rgba: tuple[float, float, float, float] = (0.72, 0.5, 0.25, 1.0)


@dataclass(frozen=True)
class SpatulaSpec:
    """A turner: a wedge blade (thin front edge along +x), a neck rising at the back, and a
    handle up to the grasp point. Dimensions [m]."""

    blade_length_m: float = 0.08
    blade_width_m: float = 0.08
    front_thickness_m: float = 0.0005
    back_thickness_m: float = 0.003
    handle_rise_rad: float = 0.7
    handle_length_m: float = 0.20
    mass_kg: float = 0.12
    friction: float = 0.25
    rgba: tuple[float, float, float, float] = (0.15, 0.35, 0.85, 1.0)


@dataclass(frozen=True)
class DishSpec:
    radius_m: float = 0.10
    thickness_m: float = 0.006
    friction: float = 0.7
    rgba: tuple[float, float, float, float] = (0.55, 0.75, 0.95, 1.0)


@dataclass(frozen=True)
class BendingSheetSpec:
    """A plastic sheet held along its −y edge: a strip ``held_m`` long that the hand holds, and
    a leaf, the rest, hinged to it about x. The hinge lumps the sheet's bending into one joint
    that holds its shape up to ``bend_torque_nm`` [N·m] and gives beyond it, up to ``max_bend_rad``
    either way, so a leading edge pushed against an edge bends aside instead of stopping the hand."""

    half_extents_m: tuple[float, float, float] = (0.09, 0.13, 0.0005)
    held_m: float = 0.04
    mass_kg: float = 0.03
    bend_torque_nm: float = 0.3
    max_bend_rad: float = 0.5
    friction: float = 0.3
    rgba: tuple[float, float, float, float] = (0.85, 0.12, 0.1, 1.0)


@dataclass(frozen=True)
class FolderSpec:
    """A paper folder: a back sheet, and a front sheet joined to it along the closed edge (+y)
    and sprung open by ``gap_m`` at the opening, where the back sheet's lip of ``lip_m`` sticks
    out beyond the front; the front sheet's edge flares up by ``flare_rad`` over ``flare_m`` and
    the lip's edge curls down by as much over ``lip_curl_m``, as paper does where it was bent.
    The body's frame sits at the middle of the back sheet's opening edge, +y into the folder, +z
    out of its front."""

    width_m: float = 0.19
    length_m: float = 0.23
    lip_m: float = 0.025
    gap_m: float = 0.005
    flare_m: float = 0.012
    flare_rad: float = 0.5
    lip_curl_m: float = 0.008
    sheet_thickness_m: float = 0.001
    mass_kg: float = 0.05
    friction: float = 0.3
    rgba: tuple[float, float, float, float] = (0.1, 0.6, 0.25, 1.0)


@dataclass(frozen=True)
class BoxSpec:
    """A box, or a sheet when one half extent is a fraction of a millimetre. Its frame is its
    centre; mass 0 fixes it in place."""

    half_extents_m: tuple[float, float, float] = (0.05, 0.05, 0.05)
    mass_kg: float = 0.1
    friction: float = 0.5
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)


@dataclass(frozen=True)
class CylinderSpec:
    """A cylinder along its z, or a disc when short (a coaster, a cookie). Its frame is its
    bottom's centre; mass 0 fixes it in place."""

    radius_m: float = 0.04
    height_m: float = 0.01
    mass_kg: float = 0.05
    friction: float = 0.5
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)


@dataclass(frozen=True)
class TraySpec:
    """A flat tray or baking sheet: a base plate with a low rim on its four sides. Its frame is
    the base's bottom centre; mass 0 fixes it in place."""

    half_extents_m: tuple[float, float] = (0.12, 0.16)
    thickness_m: float = 0.004
    rim_height_m: float = 0.015
    mass_kg: float = 0.0
    friction: float = 0.5
    rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.62, 1.0)


@dataclass(frozen=True)
class UrdfSpec:
    """A URDF file (relative to the scene file), scaled; fixed: its base stays where it is put.
    Its frame is the URDF's base link."""

    file: str = ""
    scale: float = 1.0
    fixed: bool = False
    friction: float = 0.5


@dataclass(frozen=True)
class MeshSpec:
    """A Wavefront OBJ file (relative to the scene file), scaled, collision as its convex hull.
    Its frame is the mesh's origin. ``convex``: the mesh is a convex solid (a box, a can, a jar),
    so its vertices outline it from anywhere and a tracked region is drawn from them; False (a
    mug, whose handle leaves a gap its hull would fill): its region is carried as it was seen."""

    file: str = ""
    scale: float = 1.0
    mass_kg: float = 0.1
    friction: float = 0.5
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    convex: bool = False


# An anchor: where a hand holds the part, in the part's frame [m], and the unit axis along
# which a grip may sit further on or back (``held.along_m``: along the handle).
Anchor = tuple[np.ndarray, np.ndarray]


def pan_handle_end(spec: PanSpec) -> Anchor:
    """Near the handle's end; along the handle (+y)."""
    return (np.array([0.0, spec.radius_m + spec.handle_length_m - 0.03, spec.rim_height_m * 0.8]),
            np.array([0.0, 1.0, 0.0]))


def spatula_handle(spec: SpatulaSpec) -> Anchor:
    """Near the handle's end, in the spatula's (blade) frame; along the rising handle, to its end."""
    rise = spec.handle_rise_rad
    reach = spec.handle_length_m * 0.85
    return (np.array([-spec.blade_length_m / 2 - 0.01 - math.cos(rise) * reach, 0.0, 0.024 + math.sin(rise) * reach]),
            np.array([-math.cos(rise), 0.0, math.sin(rise)]))


def lid_knob(spec: LidSpec) -> Anchor:
    """The knob's top; along the knob (z)."""
    return np.array([0.0, 0.0, spec.knob_height_m]), np.array([0.0, 0.0, 1.0])


CYLINDER_HULL_POINTS = 32  # around each rim: the polygon's sides fall 0.5 % of the radius inside the circle
MESH_HULL_DIRECTIONS = 256  # about 13 deg apart: what none picks out lies within 1 % of the extent inside the rest


def box_hull_m(spec: BoxSpec) -> np.ndarray:
    """The box's eight corners in its frame (its centre) [m]."""
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return signs * np.asarray(spec.half_extents_m, float)


def cylinder_hull_m(spec: CylinderSpec) -> np.ndarray:
    """Points around the bottom rim (z = 0, its frame) and the top rim (z = height) [m]."""
    angles = np.linspace(0.0, 2.0 * np.pi, CYLINDER_HULL_POINTS, endpoint=False)
    rim = np.stack([spec.radius_m * np.cos(angles), spec.radius_m * np.sin(angles)], -1)
    return np.concatenate([np.column_stack([rim, np.full(len(rim), height)]) for height in (0.0, spec.height_m)])


def mesh_hull_m(spec: MeshSpec) -> np.ndarray | None:
    """A convex mesh's outermost vertices in its frame, scaled [m]: the vertices farthest along
    MESH_HULL_DIRECTIONS directions spread over the sphere (every vertex of its hull that a
    direction picks out; a hull's projection from anywhere is theirs to within the angle between
    directions); None unless ``spec.convex``."""
    if not spec.convex:
        return None
    with open(spec.file, encoding="utf-8") as obj:
        vertices = np.array([[float(value) for value in line.split()[1:4]] for line in obj
                             if line.startswith("v ")], float) * spec.scale
    # A Fibonacci sphere: directions spread evenly, the same for every mesh.
    index = np.arange(MESH_HULL_DIRECTIONS) + 0.5
    polar = np.arccos(1.0 - 2.0 * index / MESH_HULL_DIRECTIONS)
    azimuth = np.pi * (1.0 + 5.0 ** 0.5) * index
    directions = np.column_stack([np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth), np.cos(polar)])
    return vertices[np.unique(np.argmax(vertices @ directions.T, axis=0))]


@dataclass(frozen=True)
class PartType:
    """A part kind: its spec's dataclass, what its pose places, its anchors (name → the anchor
    from its spec: position in the part's frame and the axis a grip slides along), the fields
    that name files, a convex solid kind's hull (``hull_m(spec)``: points in the part's frame,
    Nx3 [m], whose projections' hull is its outline from anywhere; None: not known, or not
    convex, as a pan's), and — for a kind from a
    package — ``build(client, spec, position, orientation_xyzw) → body id`` (the built-in kinds'
    builders are sims.parts.BUILDERS). A package's builder imports PyBullet inside itself, so
    scene files validate without it."""

    spec: type
    summary: str
    anchors: dict[str, Callable] = field(default_factory=dict)
    files: tuple[str, ...] = ()
    build: Callable[..., int] | None = None
    hull_m: Callable[..., np.ndarray | None] | None = None

    def kind(self, name: str) -> PartKind:
        return PartKind(name, self.summary, {each.name: each.default for each in fields(self.spec)},
                        tuple(self.anchors), self.files)


PART_TYPES: dict[str, PartType] = {
    "box": PartType(BoxSpec, "a box; frame at its centre; mass 0 fixes it", hull_m=box_hull_m),
    "sheet": PartType(BoxSpec, "a thin box: give half_extents_m with a small z", hull_m=box_hull_m),
    "cylinder": PartType(CylinderSpec, "a cylinder along z; frame at its bottom centre; mass 0 fixes it",
                         hull_m=cylinder_hull_m),
    "disc": PartType(CylinderSpec, "a short cylinder; frame at its bottom centre", hull_m=cylinder_hull_m),
    "tray": PartType(TraySpec, "a flat tray with a low rim; frame at its bottom centre; mass 0 fixes it"),
    "pan": PartType(PanSpec, "a pan or a pot; frame at its bottom's underside centre, handle along +y",
                    {"handle_end": pan_handle_end}),
    "lid": PartType(LidSpec, "a pot lid with a knob; frame at the disc's bottom centre", {"knob": lid_knob}),
    "folder": PartType(FolderSpec, "a paper folder with a lip; frame at the back sheet's opening edge, "
                       "+y into it"),
    "bending_sheet": PartType(BendingSheetSpec, "a plastic sheet that bends beyond a torque; frame at its centre"),
    "spatula": PartType(SpatulaSpec, "a turner; frame at the blade's bottom centre, front edge +x",
                        {"handle": spatula_handle}),
    "egg": PartType(EggSpec, "a fried egg; its pose is its bottom's centre"),
    "bevelled_disc": PartType(BevelledDiscSpec, "a cookie or pancake, bevelled underneath; its pose is its "
                              "bottom's centre"),
    "dish": PartType(DishSpec, "a flat plate fixed on the table; its pose is its underside's centre"),
    "urdf": PartType(UrdfSpec, "a URDF file", files=("file",)),
    "mesh": PartType(MeshSpec, "an OBJ mesh file", files=("file",), hull_m=mesh_hull_m),
}


ENTRY_POINT_GROUP = "contact_executive.parts"


def part_types() -> dict[str, PartType]:
    """The built-in part kinds and those installed packages expose through the
    ``contact_executive.parts`` entry-point group (the entry point's name is the kind's; each
    names a PartType with its ``build``; built-in kinds cannot be replaced)."""
    found = dict(PART_TYPES)
    for point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        part = point.load()
        if not isinstance(part, PartType) or part.build is None:
            raise TypeError(f"entry point {point.name!r} ({point.value}) is not a PartType with a build function")
        found.setdefault(point.name, part)
    return found


def part_type(name: str) -> PartType:
    """One part kind by name (built in, else from a package)."""
    return PART_TYPES[name] if name in PART_TYPES else part_types()[name]


def part_kinds() -> dict[str, PartKind]:
    return {name: part.kind(name) for name, part in part_types().items()}
