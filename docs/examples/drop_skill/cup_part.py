"""cup: a part kind from a package — an open cup, a bottom and a wall of boxes.

A part kind is a frozen dataclass of its fields (sizes [m], mass [kg], colour RGBA) and a
``sims.part_specs.PartType`` naming it, with a ``build`` that makes the PyBullet body. PyBullet
and sims.parts are imported inside ``build`` only, so scene files that use the part validate
where the simulator is not installed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sims.part_specs import PartType


@dataclass(frozen=True)
class CupSpec:
    radius_m: float = 0.035
    height_m: float = 0.08
    wall_m: float = 0.004
    mass_kg: float = 0.2
    friction: float = 0.6
    rgba: tuple[float, float, float, float] = (0.9, 0.9, 0.85, 1.0)
    segments: int = 12


def build_cup(client: int, spec: CupSpec, position, orientation_xyzw=(0.0, 0.0, 0.0, 1.0)) -> int:
    """The bottom (a disc as thick as the wall), and ``segments`` boxes around it standing on it,
    its frame at the bottom's centre."""
    from sims.parts import add_compound, box, cylinder

    pieces = [cylinder(spec.radius_m, spec.wall_m, (0, 0, spec.wall_m / 2), spec.rgba)]
    half_width = spec.radius_m * math.tan(math.pi / spec.segments)
    for index in range(spec.segments):
        angle = 2 * math.pi * index / spec.segments
        middle = spec.radius_m - spec.wall_m / 2
        yaw = (0.0, 0.0, math.sin(angle / 2), math.cos(angle / 2))
        pieces.append(box((spec.wall_m / 2, half_width, spec.height_m / 2),
                          (middle * math.cos(angle), middle * math.sin(angle), spec.height_m / 2), yaw, spec.rgba))
    return add_compound(client, pieces, pieces, spec.mass_kg, position, orientation_xyzw, spec.friction)


CUP = PartType(CupSpec, "an open cup; frame at its bottom's centre", build=build_cup)
