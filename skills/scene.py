"""A scene as data: what a world builds, what the robot knows, and how a run is judged.

A scene file (``format: contact-executive/scene/1``, parsed by ``executive.scene_file``) becomes
a SceneSpec; a world backend (sims: PyBullet) builds it for one seed. Nothing here simulates.

Values that vary per seed are *draws*, made in file order from the run's seeded
``np.random.Generator``; other values name a draw as ``$name``. The robot knows the scene's
declared values (places, the parts' sizes that are not drawn, the grips without their drawn
offsets), never a draw — skills plan from ``Knowledge``, the camera corrects the rest.

Frames: world x forward from the robot, y to its left, z up, the table top at z = 0 [m];
rotations as roll, pitch, yaw about fixed x, y, z [deg].
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from skills.contract import SkillContract

Value = float | str | tuple["Value", ...]  # a number, "$draw", or a list of them


@dataclass(frozen=True)
class Draw:
    """One seeded draw. kind: ``uniform`` (low, high: scalars or equal-length lists), ``choice``
    (one of ``choices``), ``polar`` (a planar offset: distance uniform in [low, high] [m],
    direction uniform on the circle; two values x, y)."""

    name: str
    kind: str
    low: tuple[float, ...] = ()
    high: tuple[float, ...] = ()
    choices: tuple[float, ...] = ()

    def sample(self, rng: np.random.Generator) -> float | np.ndarray:
        if self.kind == "uniform":
            if len(self.low) == 1:
                return float(rng.uniform(self.low[0], self.high[0]))
            return rng.uniform(np.array(self.low), np.array(self.high))
        if self.kind == "choice":
            return float(self.choices[int(rng.integers(len(self.choices)))])
        distance, angle = rng.uniform(self.low[0], self.high[0]), rng.uniform(-np.pi, np.pi)
        return np.array([distance * np.cos(angle), distance * np.sin(angle)])


DRAW_KINDS = ("uniform", "choice", "polar")


def draw_all(draws: tuple[Draw, ...], rng: np.random.Generator,
             fixed: Mapping[str, Any] | None = None) -> dict[str, float | np.ndarray]:
    """Every draw in order; ``fixed`` replaces some by name (drawn all the same, so the others
    keep their values: one folder, many trials)."""
    values = {draw.name: draw.sample(rng) for draw in draws}
    values.update({name: np.asarray(value, float) if np.ndim(value) else float(value)
                   for name, value in (fixed or {}).items()})
    return values


def resolve(value: Value, draws: Mapping[str, Any]) -> float | np.ndarray:
    """A value with its draws filled in: a float, or an array for a list."""
    if isinstance(value, str):
        return draws[value[1:]]
    if isinstance(value, tuple):
        return np.array([float(resolve(entry, draws)) for entry in value])
    return float(value)


def nominal(value: Value) -> float | np.ndarray | None:
    """What the robot knows of a value: itself when nothing in it is drawn, else None."""
    if isinstance(value, str):
        return None
    if isinstance(value, tuple):
        entries = [nominal(entry) for entry in value]
        return None if any(entry is None for entry in entries) else np.array(entries, float)
    return float(value)


def references(value: Value) -> list[str]:
    if isinstance(value, str):
        return [value[1:]]
    if isinstance(value, tuple):
        return [name for entry in value for name in references(entry)]
    return []


@dataclass(frozen=True)
class PoseSpec:
    """position_m (x, y, z), plus ``offset_m`` (2 or 3 values, typically drawn) that the robot
    does not know; rpy_deg, turning the object about ``pivot_m`` (a point in its own frame; its
    origin by default: a card twisted about the edge it is held by); relative_to: another object
    whose position the position is from (its drawn offsets included: the egg lies in the pan
    wherever the pan is)."""

    position_m: Value = (0.0, 0.0, 0.0)
    offset_m: Value | None = None
    rpy_deg: Value = (0.0, 0.0, 0.0)
    relative_to: str | None = None
    pivot_m: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class GripSpec:
    """How a hand holds an object at t = 0: the tool frame in the object's frame, at the part's
    named ``anchor`` (or the object's origin) plus ``position_m``, turned by ``rpy_deg``
    (default: the tool pointing down), plus ``offset_m`` and ``along_m`` (along the anchor's
    axis: further up a handle) — how far off this trial's grip is, which the robot does not know.
    What of it lies across the fingers (the tool's y) the closing fingers take up where it would
    leave one pad short of the object: it is held in their middle."""

    hand: str
    anchor: str | None = None
    position_m: Value = (0.0, 0.0, 0.0)
    rpy_deg: Value = (180.0, 0.0, 0.0)
    offset_m: Value | None = None
    along_m: Value | None = None
    declared_at: tuple[int, int] | None = None  # (line, column) of `held:` in its scene file, for building's errors


@dataclass(frozen=True)
class ObjectSpec:
    """One object: its part kind with the kind's fields, where it lies, what holds it.
    surface: lateral/spinning/rolling friction and restitution applied over the part's own;
    texture: an image file wrapped on every link; files: paths a part reads (urdf, mesh),
    resolved against the scene file; link_rgba: a colour (RGBA in [0, 1]) per link, the base's
    first, then links 0, 1, … (as regions count them; None keeps a link's own)."""

    name: str
    part: str
    fields: dict[str, Value]
    pose: PoseSpec = PoseSpec()
    held: GripSpec | None = None
    surface: dict[str, Value] = field(default_factory=dict)
    texture: Path | None = None
    link_rgba: tuple[tuple[float, float, float, float] | None, ...] = ()


@dataclass(frozen=True)
class ArmSetup:
    """An arm's base: (x [m], y [m], yaw [deg]) on the table, None: the station's usual place;
    grip_force_n: the strongest pull its grip holds before the object slips [N], None: usual."""

    mount: tuple[float, float, float] | None = None
    grip_force_n: Value | None = None


@dataclass(frozen=True)
class PhysicsSetup:
    time_step_s: float = 1.0 / 480.0
    control_period_s: float = 1.0 / 120.0
    solver_iterations: int = 60


@dataclass(frozen=True)
class CameraSetup:
    """The head camera: from eye_m towards target_m, up_world the image's up; vertical field of
    view [deg]; image size [px]."""

    width_px: int = 320
    height_px: int = 240
    fov_vertical_deg: float = 50.0
    eye_m: tuple[float, float, float] = (0.25, 0.0, 0.9)
    target_m: tuple[float, float, float] = (0.27, 0.0, 0.0)
    up_world: tuple[float, float, float] = (1.0, 0.0, 0.0)


@dataclass(frozen=True)
class Predicate:
    """A ground-truth test (evaluation only). kind: one of PREDICATE_KINDS; objects: the objects
    it is about; number: its threshold; parts: the sub-predicates of all / any / not."""

    kind: str
    objects: tuple[str, ...] = ()
    number: float = 0.0
    parts: tuple[Predicate, ...] = ()


# kind -> (how many objects, what its number means; None: no number)
PREDICATE_KINDS: dict[str, tuple[int, str | None]] = {
    "all": (0, None), "any": (0, None), "not": (0, None),
    "contact": (2, None),                     # the two touch
    "mutual": (2, None), "over": (2, None),   # the rendered occlusion relation (A over B)
    "apart": (2, None),
    "centred": (2, "within_m"),               # A's origin within so far of B's, horizontally
    "farther": (2, "beyond_m"),               # A's origin beyond so far of B's, horizontally
    "upright": (1, "within_deg"),             # A's z axis within so far of vertical
    "above": (1, "z_m"),                      # A's origin higher than z
    "below": (1, "z_m"),
    "at_rest": (1, "below_m_s"),              # A moves slower than this
}


@dataclass(frozen=True)
class SkillBinding:
    """A scene's skill: ``skill`` names one in the library, ``params`` fill its parameters
    (objects, hands and places of this scene; numbers)."""

    name: str
    skill: str
    params: dict[str, Any]


@dataclass(frozen=True)
class SceneSpec:
    """A parsed scene file. regions: region name -> (object, links; None: all its links);
    deformable: objects whose region perception cuts anew each frame; places: what the robot
    knows of where things are, world [m]; contracts: each skill's, as the task loader checks."""

    name: str
    description: str
    path: Path
    physics: PhysicsSetup
    camera: CameraSetup
    arms: dict[str, ArmSetup]
    draws: tuple[Draw, ...]
    objects: tuple[ObjectSpec, ...]
    places: dict[str, tuple[float, float, float]]
    regions: dict[str, tuple[str, tuple[int, ...] | None]]
    deformable: tuple[str, ...]
    skills: dict[str, SkillBinding]
    contracts: dict[str, SkillContract]
    truths: dict[str, Predicate]
    settle_s: float = 0.25

    @property
    def skill_names(self) -> tuple[str, ...]:
        return tuple(self.skills)

    @property
    def object_names(self) -> tuple[str, ...]:
        return tuple(spec.name for spec in self.objects)

    @property
    def held_at_start(self) -> tuple[str, ...]:
        return tuple(spec.name for spec in self.objects if spec.held is not None)

    def object(self, name: str) -> ObjectSpec:
        return next(spec for spec in self.objects if spec.name == name)


@dataclass(frozen=True)
class PartKind:
    """A kind of part a backend can build: its fields and their defaults (sizes [m], masses
    [kg], colours RGBA in [0, 1]), the names of its grip anchors, and what its frame is."""

    name: str
    summary: str
    fields: dict[str, Any]
    anchors: tuple[str, ...] = ()
    files: tuple[str, ...] = ()  # fields that name a file, relative to the scene file
