"""What the executive and the skills need from a world, and what evaluation reads beside it.

A backend (``contact_executive.worlds`` entry points; sims' PyBullet is the default) builds a
scene for one seed and returns a World, which the tree drives, and an Evaluation, which the
runner and the bench read between ticks — never from inside one.

    world.arms["right"]            an Arm (skills.robot): encoders, commands, the grip
    world.image_rgb()              the head camera's frame: RGB only, HxWx3 uint8
    world.step_control()           advance one control period (only the runner calls it)
    world.knowledge                what the robot knows: places, grips, the parts' sizes
    world.start_region(name)       a region as given at t = 0 (the paper assumes them given)
    world.skill(name, theta)       one of the scene's skills, with policy parameter Θ
"""

from __future__ import annotations

from collections.abc import Mapping
from contextlib import AbstractContextManager
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from perception.hierarchy import ObjectView, Relation
from perception.misalignment import PinholeCamera
from skills.robot import Arm
from skills.skill import Skill


class WorldBuildError(Exception):
    """A scene that parses but that a backend cannot build as written, for the seed's draws
    (a grip off its object): a mistake in the scene file, said in its terms; ``declared_at``:
    (line, column) in the scene file of what cannot be built, when known."""

    def __init__(self, message: str, declared_at: tuple[int, int] | None = None) -> None:
        super().__init__(message)
        self.declared_at = declared_at


@dataclass
class Knowledge:
    """What the robot knows and believes, world frame [m]; skills read it and update beliefs.

    places: the scene's declared places; parts: each object's part kind and the sizes the scene
    declares (drawn ones left out); transforms_object_to_tool: how each held object sits in its
    hand, as the robot believes (the declared grip, without its drawn offset); left_at: where the
    robot last put each object down (from its hand's pose as it let go); taken_from: where it
    last took hold of each (at t = 0: where the hand held it); tools_at_start: each holding
    hand's tool pose at t = 0 (4x4, tool to world, from its encoders); grip_force_n: a hand's grip [N]
    where a skill changed it from the arm's usual.
    """

    places: dict[str, np.ndarray]
    parts: dict[str, Mapping[str, Any]]
    transforms_object_to_tool: dict[str, np.ndarray]
    left_at: dict[str, np.ndarray] = field(default_factory=dict)
    taken_from: dict[str, np.ndarray] = field(default_factory=dict)
    tools_at_start: dict[str, np.ndarray] = field(default_factory=dict)
    grip_force_n: dict[str, float] = field(default_factory=dict)

    def place(self, name: str) -> np.ndarray:
        try:
            return self.places[name]
        except KeyError:
            raise KeyError(f"no place {name!r}; places: {', '.join(sorted(self.places))}") from None

    def size(self, object_name: str, field_name: str) -> float:
        """A size of an object's part the robot knows (declared, not drawn)."""
        value = self.parts[object_name].get(field_name)
        if value is None:
            raise KeyError(f"the robot does not know {object_name}'s {field_name} (drawn per seed, or not a field "
                           f"of its part); give the skill the value it should assume")
        return float(value)


@dataclass(frozen=True)
class StartRegion:
    """A region as given at t = 0: its view and its object's pose then (4x4, object to world);
    hull_object_m: for a convex solid, points in its frame whose projections' hull is its
    outline from anywhere (Nx3 [m]: a box's corners, a cylinder's rims; None for a shape not
    known so)."""

    view: ObjectView
    transform_object_to_world: np.ndarray
    hull_object_m: np.ndarray | None = None

    @property
    def sides_m(self) -> float:
        """How tall the solid's sides stand along its frame's z [m] (0 for a shape not known)."""
        return 0.0 if self.hull_object_m is None else float(np.ptp(self.hull_object_m[:, 2]))


class World(Protocol):
    """The executive's world. Decisions come from ``image_rgb`` and the arms' encoders only."""

    arms: Mapping[str, Arm]
    knowledge: Knowledge
    camera: PinholeCamera
    regions: Mapping[str, tuple[str, tuple[int, ...] | None]]

    @property
    def time_s(self) -> float:
        """Time since the world was built [s]."""

    @property
    def control_period_s(self) -> float:
        """One control period [s]."""

    def step_control(self) -> None:
        """Advance one control period."""

    def image_rgb(self) -> np.ndarray:
        """The head camera's frame now, HxWx3 uint8 RGB."""

    def start_region(self, region: str) -> StartRegion:
        """The region as given at t = 0."""

    def robot_mask(self) -> np.ndarray:
        """Where the robot's own links are in the current frame (HxW bool): its model drawn at its
        measured joint angles, a self-filter (what a real robot renders from its URDF)."""

    def oracle_view(self, region: str) -> ObjectView:
        """The region as it is now, rendered alone: the labelled oracle ablation (ground truth by
        declaration, for ``perception: oracle`` only)."""

    def skill(self, name: str, theta: np.ndarray | None = None) -> Skill:
        """One of the scene's skills with Θ (None: the skill's defaults, as recoveries run)."""


class Evaluation(Protocol):
    """Ground truth beside a World, for evaluation and logs only. Within ``sealed()`` every read
    raises, so the runner holds it over each tick and perception step."""

    def sealed(self) -> AbstractContextManager[None]:
        """A context in which reading the world's state raises."""

    def ground_truth(self) -> dict[str, bool]:
        """Each of the scene's truths now."""

    def region_now(self, region: str) -> ObjectView:
        """The region rendered alone as it is now."""

    def true_relation(self, region_a: str, region_b: str,
                      views: tuple[ObjectView, ObjectView] | None = None) -> Relation | None:
        """The occlusion relation the renderer shows now (None: a third body hides the overlap)."""

    def faults(self) -> list[str]:
        """Objects whose state is not physical or has left the station, in words."""

    def close(self) -> None:
        """End the world (both it and its Evaluation)."""
