"""drop_onto: carry the held object over a place, ``height_m`` above it, and let go.

A skill is a factory ``make(world, params, theta)`` returning a Skill (skills.skill: start, step,
cancel — never blocking), written against the World protocol (skills.world): the arms, the
control period, and the robot's Knowledge — the scene's declared places and how it believes it
holds each object. It never reads where things really are; the camera's δ corrects Θ.
"""

from __future__ import annotations

import numpy as np

from skills.contract import ThetaSpec
from skills.frames import tool_pose_for, transform
from skills.library import LibrarySkill, SkillParam
from skills.motion import CartesianPath, Hold, Release, SkillSequence, Waypoint
from skills.primitives import slide


def make_drop_onto(world, params, theta):
    """Θ: the aim's standoff from the place (x, y) [m]: the object is dropped over place − Θ."""
    hand, name = params["hand"], params["object"]
    arm, period = world.arms[hand], world.control_period_s
    standoff = np.zeros(2) if theta is None else np.asarray(theta, float)
    over = world.knowledge.place(params["onto"]) + np.array([*(-standoff), params["height_m"]])
    object_to_tool = world.knowledge.transforms_object_to_tool[name]

    def plan(tool_now):
        return [Waypoint(tool_pose_for(transform(over), object_to_tool), 1.2)]
    return SkillSequence(params["name"], [
        CartesianPath(f"carry_{name}", arm, plan, period),
        Release(f"drop_{name}", arm),
        Hold("let_it_fall", arm, 0.4, period),
        slide("retreat", arm, np.array(params["retreat_m"], float), 0.8, period)])


DROP_ONTO = LibrarySkill(
    name="drop_onto", summary="carry the held object over a place and let it fall", moves="object",
    theta=ThetaSpec((2,), "the aim's standoff from the place along x and y", "m", -0.1, 0.1),
    params=(SkillParam("hand", "hand", "the hand that holds it"),
            SkillParam("object", "object", "what it drops"),
            SkillParam("onto", "place", "where it falls"),
            SkillParam("height_m", "number", "the object's frame above the place when it is let go [m]", 0.04),
            SkillParam("retreat_m", "vector", "how the hand withdraws after (x, y, z) [m, world]", (0.0, -0.15, 0.15))),
    make=make_drop_onto, held_before=True)
