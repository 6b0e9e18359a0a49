"""Sliding a held thin object into (Op.7) or over (Op.8) one held in the other hand, Alg. 2's Θ
the wrist's bend.

The hand brings the object flat, ``held_above_m`` over the entry edge's declared place and
``start_gap_m`` short of it, the tool turned as it was at t = 0 (the hand's grip, however it
holds the sheet) and the slide along world +y; bends the wrist by Θ about world x (positive
lifts the leading edge) and slides ``slide_m`` along +y.
``lead_m`` is how far the leading edge is ahead of the grip, as the robot knows its grip. The
still object's real edge sits off the declared place by the set-up's skew, and the grip off its
declared place in the moving hand: Θ learns both.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pinocchio as pin

from skills.contract import ThetaSpec
from skills.frames import transform
from skills.library import LibrarySkill, SkillParam
from skills.motion import CartesianPath, Waypoint

BEND = ThetaSpec((1,), "the wrist's bend about x (positive: leading edge up)", "deg", -20.0, 10.0)


def make_insert(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Back to the start, bend the wrist to Θ [deg], slide in."""
    bend_deg = params["bend_deg"] if theta is None else float(np.atleast_1d(theta)[0])
    edge = world.knowledge.place(params["entry"])
    tool_turn = world.knowledge.tools_at_start[params["hand"]][:3, :3]

    def tool_pose(bend: float, slide_m: float) -> np.ndarray:
        grip = edge + np.array([0.0, -params["start_gap_m"] - params["lead_m"] + slide_m, params["held_above_m"]])
        return transform(grip, pin.rpy.rpyToMatrix(np.radians(bend), 0, 0) @ tool_turn)

    def plan(_: pin.SE3):
        return [Waypoint(tool_pose(0.0, 0.0), 0.8), Waypoint(tool_pose(bend_deg, 0.0), 0.5),
                Waypoint(tool_pose(bend_deg, params["slide_m"]), 1.5)]
    return CartesianPath(params["name"], world.arms[params["hand"]], plan, world.control_period_s)


SKILLS = (
    LibrarySkill("insert", "bend the wrist and slide the held object in along +y", "object", BEND,
                 (SkillParam("hand", "hand", "the hand that holds the moving object"),
                  SkillParam("object", "object", "the moving object"),
                  SkillParam("entry", "place", "the still object's entry edge, middle, as declared"),
                  SkillParam("lead_m", "number", "how far the leading edge is ahead of the grip along +y [m]"),
                  SkillParam("start_gap_m", "number", "from the leading edge to the entry edge before the slide [m]",
                             0.05),
                  SkillParam("held_above_m", "number", "how far above the entry edge it is held [m]", 0.02),
                  SkillParam("slide_m", "number", "how far it slides [m]", 0.20),
                  SkillParam("bend_deg", "number", "the bend without a Θ [deg]", -6.0)),
                 make_insert, held_before=True, held_after=True),
)
