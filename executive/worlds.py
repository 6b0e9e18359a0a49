"""World backends, found by name in the ``contact_executive.worlds`` entry-point group: the
executive never imports a simulator; it asks the chosen backend to build a scene.

A backend is an object with ``name``, ``summary``, ``part_kinds()`` (the parts its scenes may
use, as plain data: loading it must not load a simulator) and ``build(scene, draws, gui)``
returning a (skills.world.World, skills.world.Evaluation) pair. sims' PyBullet is ``pybullet``,
the default. A Python package adds one with::

    [project.entry-points."contact_executive.worlds"]
    my_robot = "my_package.backend:BACKEND"
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Mapping
from typing import Any, Protocol

import numpy as np

from executive.errors import choices_hint
from skills.scene import PartKind, SceneSpec, draw_all
from skills.world import Evaluation, World

ENTRY_POINT_GROUP = "contact_executive.worlds"
DEFAULT_WORLD = "pybullet"


class WorldBackend(Protocol):
    name: str
    summary: str

    def part_kinds(self) -> dict[str, PartKind]:
        """The parts scene files may use with this backend, and their fields."""

    def ready(self) -> None:
        """Load the simulator (or connect to the robot's drivers); ImportError when it cannot."""

    def build(self, scene: SceneSpec, draws: Mapping[str, Any], gui: bool = False) -> tuple[World, Evaluation]:
        """The scene for one set of draws."""


class UnknownWorld(LookupError):
    """A world backend name no installed package provides; names the ones there are."""


def load_world(name: str = DEFAULT_WORLD) -> WorldBackend:
    points = {point.name: point for point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)}
    if name not in points:
        raise UnknownWorld(f"no world backend {name!r}{choices_hint(name, points)} (installed packages register "
                           f"them in the {ENTRY_POINT_GROUP!r} entry-point group)")
    return points[name].load()


def build_world(scene: SceneSpec, seed: int, fixed_draws: Mapping[str, Any] | None = None, gui: bool = False,
                world: str = DEFAULT_WORLD) -> tuple[World, Evaluation, dict[str, Any]]:
    """The scene for one seed (its draws from ``np.random.default_rng(seed)``, some fixed by
    name), built by the named backend; with the draws made."""
    draws = draw_all(scene.draws, np.random.default_rng(seed), fixed_draws)
    built_world, evaluation = load_world(world).build(scene, draws, gui)
    return built_world, evaluation, draws
