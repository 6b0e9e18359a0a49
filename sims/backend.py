"""The PyBullet world backend, registered as ``pybullet`` in the ``contact_executive.worlds``
entry-point group. Importing this module loads no physics: the part catalogue is plain data,
so the task loader checks scene files without PyBullet; ``build`` imports it."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sims.part_specs import part_kinds as _part_kinds
from skills.scene import PartKind, SceneSpec


class PyBulletBackend:
    name = "pybullet"
    summary = "PyBullet, headless (DIRECT) or with a window: two Pandas at a table, a head camera"

    def part_kinds(self) -> dict[str, PartKind]:
        return _part_kinds()

    def ready(self) -> None:
        import sims.world  # noqa: F401  (PyBullet and the arms' models load here)

    def build(self, scene: SceneSpec, draws: Mapping[str, Any], gui: bool = False):
        from sims.world import build
        return build(scene, draws, gui)


BACKEND = PyBulletBackend()
