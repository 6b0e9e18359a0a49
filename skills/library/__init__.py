"""The skill library: task-level skills written against the World protocol (skills.world),
each declared with what it needs and promises, so a scene file binds them by name.

    entry = find_skill("place_on")                      # a LibrarySkill
    skill = entry.make(world, params, theta)            # a Skill (skills.skill lifecycle)

A scene binds a library skill to its own objects, hands and places (``skills:`` in the scene
file); the loader checks the binding against ``params`` and derives the step-level contract
(skills.contract) the task loader checks. More skills come from Python packages through the
``contact_executive.skills`` entry-point group: each entry point names a LibrarySkill, or a
sequence of them. Built-in skills cannot be replaced by a plugin.
"""

from __future__ import annotations

import importlib.metadata
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from skills.contract import SkillContract, ThetaSpec
from skills.skill import Skill

ENTRY_POINT_GROUP = "contact_executive.skills"


@dataclass(frozen=True)
class SkillParam:
    """A parameter a scene gives a library skill. kind: hand (left/right), object (one of the
    scene's), place (one of the scene's places), number, vector (a list of numbers); default:
    None when the scene must give it."""

    name: str
    kind: str
    meaning: str
    default: Any = None


@dataclass(frozen=True)
class LibrarySkill:
    """name and summary; moves: the parameter naming the object the skill's hand moves (bound
    to role A of the step's operation); theta: what Θ it takes (None: none; it runs with its own
    defaults, as a recovery); params; held_before / held_after: whether the moved object must be
    in the hand when it starts / is when it ends; recovers: library skills it may run before,
    as a step's recovery; make(world, params, theta) builds it."""

    name: str
    summary: str
    moves: str
    theta: ThetaSpec | None
    params: tuple[SkillParam, ...]
    make: Callable[[Any, Mapping[str, Any], np.ndarray | None], Skill]
    held_before: bool = False
    held_after: bool = False
    recovers: tuple[str, ...] = ()

    def contract(self, name: str, params: Mapping[str, Any],
                 scene_skills: Mapping[str, tuple[str, str]]) -> SkillContract:
        """The contract of this skill bound as the scene's ``name`` with ``params``;
        scene_skills: every scene skill's (library skill, moved object), to name what it recovers."""
        moved = params[self.moves]
        recovers = tuple(scene_name for scene_name, (library_name, _) in scene_skills.items()
                         if library_name in self.recovers)
        hands = tuple(str(params[param.name]) for param in self.params if param.kind == "hand")
        return SkillContract(name, self.summary, moved, self.theta,
                             held_before=moved if self.held_before else None,
                             held_after=moved if self.held_after else None, recovers=recovers, hands=hands)


def builtin_skills() -> dict[str, LibrarySkill]:
    from skills.library import insertion, placing, spatula
    return {entry.name: entry for module in (placing, insertion, spatula) for entry in module.SKILLS}


def all_skills() -> dict[str, LibrarySkill]:
    """Built-in skills and those the installed plugins expose."""
    found = builtin_skills()
    for point in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP):
        loaded = point.load()
        for entry in (loaded if isinstance(loaded, (list, tuple)) else [loaded]):
            if not isinstance(entry, LibrarySkill):
                raise TypeError(f"entry point {point.name} = {point.value} ({ENTRY_POINT_GROUP}) gives "
                                f"{type(entry).__name__}, not a LibrarySkill")
            found.setdefault(entry.name, entry)
    return found
