"""A turner's skills (the paper's Experiment 2): scoop (Op.5), lift (Op.4), tip onto a place
(Op.3), withdraw (Op.6), and shaking the pan as the scoop's recovery.

As in the paper the skills aim at *nominal* places — the food at the pan's declared centre, the
plate where it is declared — with the turner as the robot believes it is held; the camera says
how far off things really are. The blade's pose: its bottom centre, its front edge along +x,
pitched by ``pitch_rad`` about y (positive: front edge down). The turner's ``blade_length_m`` and
``blade_width_m`` and the pan's ``radius_m`` and ``bottom_thickness_m`` come from what the robot
knows of those parts.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pinocchio as pin

from skills.contract import ThetaSpec
from skills.frames import transform
from skills.library import LibrarySkill, SkillParam
from skills.library.holding import held_position, held_waypoint
from skills.motion import CartesianPath, SkillSequence

BLADE_PITCH_RAD = 0.05  # front edge down, so the edge rides on the pan
BLADE_PRESS_M = 0.003
MIN_PUSH_M = 0.09  # the blade's shortest push along the pan

_HAND = SkillParam("hand", "hand", "the hand that holds the turner")
_TOOL = SkillParam("tool", "object", "the turner (a spatula part)")
_PAN = SkillParam("pan", "object", "the pan the food lies in (a pan part)")


def _blade_pose(centre_world: np.ndarray, pitch_rad: float = BLADE_PITCH_RAD) -> np.ndarray:
    return transform(centre_world, pin.rpy.rpyToMatrix(0.0, pitch_rad, 0.0))


def _pan_centre(world, params) -> np.ndarray:
    return world.knowledge.place(params["pan"])


def make_scoop(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Push the blade along the pan (+x) under the food's nominal place (the pan's centre),
    ending with the blade's centre Θ[0] short of it (negative: beyond) and Θ[1] to its right
    (−y). The blade comes down behind the nominal food, or further back when Θ says the food
    lies further back, so that it always pushes at least MIN_PUSH_M; an aim outside the pan is
    brought back to the pan's bottom (the blade's back at the near rim at the furthest, its
    front push at most to the far rim, its sides inside)."""
    entries = np.zeros(2) if theta is None else np.atleast_1d(np.asarray(theta, float))
    standoff_m = float(entries[0])
    lateral_m = float(entries[1]) if entries.size > 1 else 0.0
    knowledge, tool, pan = world.knowledge, params["tool"], params["pan"]
    half = knowledge.size(tool, "blade_length_m") / 2
    radius = knowledge.size(pan, "radius_m")
    centre = _pan_centre(world, params)
    surface_z = centre[2] + knowledge.size(pan, "bottom_thickness_m")
    end_x = min(centre[0] - standoff_m, centre[0] + radius)
    start_x = min(centre[0] - params["food_radius_m"] - 0.01 - half, end_x - MIN_PUSH_M)
    start_x = max(start_x, centre[0] - radius + half)
    end_x = max(end_x, start_x + MIN_PUSH_M)
    lateral_limit = radius - knowledge.size(tool, "blade_width_m") / 2
    y_world = centre[1] - float(np.clip(lateral_m, -lateral_limit, lateral_limit))
    height = surface_z - BLADE_PRESS_M + np.sin(BLADE_PITCH_RAD) * half  # the edge pressed onto the pan
    start, end = np.array([start_x, y_world, height]), np.array([end_x, y_world, height])

    def plan(_: pin.SE3):
        return [held_waypoint(world, tool, _blade_pose(start + [0, 0, 0.03]), 1.0),
                held_waypoint(world, tool, _blade_pose(start), 0.5),
                held_waypoint(world, tool, _blade_pose(end), 1.2)]
    return CartesianPath(params["name"], world.arms[params["hand"]], plan, world.control_period_s)


def make_lift(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Tip the blade's front up, raise it by Θ [m] and carry it ``carry_y_m`` along y, so the
    camera sees whether the food moves with the blade."""
    height_m = params["height_m"] if theta is None else float(np.atleast_1d(theta)[0])
    tool = params["tool"]

    def plan(tool_now: pin.SE3):
        centre = held_position(world, tool, tool_now)
        return [held_waypoint(world, tool, _blade_pose(centre + [-0.005, 0, 0.01], -0.1), 0.5),
                held_waypoint(world, tool, _blade_pose(centre + [-0.01, 0, height_m], -0.1), 1.0),
                held_waypoint(world, tool, _blade_pose(centre + [-0.01, params["carry_y_m"], height_m], -0.1), 0.8)]
    return CartesianPath(params["name"], world.arms[params["hand"]], plan, world.control_period_s, settle_s=0.5)


def make_tip_onto(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Carry the food over the place less Θ [m] along y, lower it and tip the front down so the
    food slides off."""
    standoff_m = 0.0 if theta is None else float(np.atleast_1d(theta)[0])
    tool, place = params["tool"], world.knowledge.place(params["onto"])
    over = place + np.array([0.0, -standoff_m, 0.09])
    low = place + np.array([0.0, -standoff_m, 0.03])

    def plan(_: pin.SE3):
        return [held_waypoint(world, tool, _blade_pose(over, -0.1), 1.5),
                held_waypoint(world, tool, _blade_pose(low, 0.0), 0.8),
                held_waypoint(world, tool, _blade_pose(low + [0.0, 0, -0.012], 0.35), 0.8)]
    return CartesianPath(params["name"], world.arms[params["hand"]], plan, world.control_period_s, settle_s=0.5)


def make_withdraw(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Pull the blade back (−x) by Θ [m] and up, out from under the food."""
    distance_m = params["distance_m"] if theta is None else float(np.atleast_1d(theta)[0])
    tool = params["tool"]

    def plan(tool_now: pin.SE3):
        centre = held_position(world, tool, tool_now)
        return [held_waypoint(world, tool, _blade_pose(centre + [-distance_m, 0, 0.0], 0.1), 0.8),
                held_waypoint(world, tool, _blade_pose(centre + [-distance_m, 0, 0.06], 0.0), 0.6)]
    return CartesianPath(params["name"], world.arms[params["hand"]], plan, world.control_period_s)


def make_shake(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Lift the blade clear, then jerk the pan (held by ``pan_hand``) away from the robot by
    ``amplitude_m`` and bring it back slowly, three times: the food's inertia keeps it while the
    pan jerks, so food the blade pushed ahead slides back towards the middle."""
    period, tool, pan = world.control_period_s, params["tool"], params["pan"]
    centre = _pan_centre(world, params)

    def clear(tool_now: pin.SE3):
        blade = held_position(world, tool, tool_now)
        return [held_waypoint(world, tool, _blade_pose(blade + [-0.03, 0, 0.05]), 0.5),
                held_waypoint(world, tool, _blade_pose(centre + [-0.07, 0, 0.08]), 0.6)]

    def shake(_: pin.SE3):
        out = transform(centre + [params["amplitude_m"], 0, 0.001])
        waypoints = []
        for _ in range(3):
            waypoints += [held_waypoint(world, pan, out, 0.12), held_waypoint(world, pan, transform(centre), 0.7)]
        return waypoints
    return SkillSequence(params["name"], [
        CartesianPath("clear_spatula", world.arms[params["hand"]], clear, period),
        CartesianPath("shake", world.arms[params["pan_hand"]], shake, period, settle_s=0.4)])


SKILLS = (
    LibrarySkill("scoop", "push the blade along the pan under the food", "tool",
                 ThetaSpec((1, 2), "the blade's aim short of the food's nominal place along x, then to its right (−y)",
                           "m", -0.15, 0.15),
                 (_HAND, _TOOL, _PAN,
                  SkillParam("food_radius_m", "number", "the food's radius the robot assumes [m]", 0.04)),
                 make_scoop, held_before=True, held_after=True),
    LibrarySkill("lift", "tip the blade's front up and raise it", "tool",
                 ThetaSpec((1,), "height", "m", 0.0, 0.2),
                 (_HAND, _TOOL, SkillParam("height_m", "number", "the height without a Θ [m]", 0.08),
                  SkillParam("carry_y_m", "number", "how far it is carried along y after [m]", -0.06)),
                 make_lift, held_before=True, held_after=True),
    LibrarySkill("tip_onto", "carry the food over a place and tip it off the blade", "tool",
                 ThetaSpec((1,), "standoff from the place along y", "m", -0.1, 0.1),
                 (_HAND, _TOOL, SkillParam("onto", "place", "where the food goes")),
                 make_tip_onto, held_before=True, held_after=True),
    LibrarySkill("withdraw", "pull the blade back and up, out from under the food", "tool",
                 ThetaSpec((1,), "distance pulled back", "m", 0.0, 0.3),
                 (_HAND, _TOOL, SkillParam("distance_m", "number", "the distance without a Θ [m]", 0.12)),
                 make_withdraw, held_before=True, held_after=True),
    LibrarySkill("shake", "jerk the pan so the food slides back to its middle", "pan", None,
                 (_HAND, _TOOL, _PAN, SkillParam("pan_hand", "hand", "the hand that holds the pan"),
                  SkillParam("amplitude_m", "number", "how far the pan is jerked [m]", 0.03)),
                 make_shake, held_before=True, held_after=True, recovers=("scoop",)),
)
