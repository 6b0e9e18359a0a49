"""Putting a held object onto a place and taking it off again (Op.1 and Op.3; Op.2), and the
recovery that squeezes harder before another try.

The skills aim at the robot's *knowledge* — the place's declared position, the grip as
declared — and Θ moves the aim: the object is aimed at place − Θ (x, y) [m]. When the hand is
empty the skill first reaches for the object where the robot last left it (its hand's pose when
it let go, or at t = 0) and grips: the robot knows only where it put the object, not where the
object went after.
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
from skills.motion import CartesianPath, Grasp, Hold, Release, SkillSequence, Waypoint
from skills.primitives import slide

STANDOFF = ThetaSpec((2,), "the aim's standoff from the place along x and y (aimed at place − Θ)", "m", -0.1, 0.1)
_HAND = SkillParam("hand", "hand", "the hand that holds the object")
_OBJECT = SkillParam("object", "object", "what the hand moves")
_RETREAT = SkillParam("retreat_m", "vector", "how the hand withdraws after letting go (x, y, z) [m, world]",
                      (0.0, 0.0, 0.08))
_RISE_FIRST = SkillParam("rise_first_m", "number",
                         "how far the open hand rises straight up before it withdraws (clear of a knob) [m]", 0.0)


def take_hold(world, hand: str, object_name: str, reach_above_m: float = 0.06) -> list:
    """If the hand does not hold the object: reach above where the robot last left it, go down
    and grip with the hand's grip now. Empty when it holds it already."""
    arm = world.arms[hand]
    if arm.held_object() == object_name:
        return []
    knowledge = world.knowledge
    grip = transform(knowledge.left_at[object_name]) @ np.linalg.inv(knowledge.transforms_object_to_tool[object_name])
    above = grip.copy()
    above[2, 3] += reach_above_m
    knowledge.taken_from[object_name] = knowledge.left_at[object_name].copy()
    period = world.control_period_s
    return [CartesianPath(f"reach_{object_name}", arm, lambda _: [Waypoint(above, 0.8), Waypoint(grip, 0.5)], period),
            Grasp(f"grip_{object_name}", arm, object_name, knowledge.grip_force_n.get(hand), period)]


def let_go(world, hand: str, object_name: str, retreat_m=(0.0, 0.0, 0.08), rise_first_m: float = 0.0) -> list:
    """Open the hand, rise ``rise_first_m`` [m] straight up (open fingers about a lid's knob
    would drag the lid, and the pot it sits in, along a slanting path), then withdraw by
    ``retreat_m`` (x, y, z) [m, world]: up, and aside where the hand would hide the object
    from the camera."""
    arm = world.arms[hand]
    period = world.control_period_s
    motions: list = [Release(f"release_{object_name}", arm)]
    if rise_first_m > 0.0:
        motions.append(slide("rise", arm, np.array([0.0, 0.0, rise_first_m]), max(0.5, 4.0 * rise_first_m), period))
    retreat = np.asarray(retreat_m, float)
    return motions + [slide("retreat", arm, retreat, max(0.5, 4.0 * float(np.linalg.norm(retreat))), period)]


def make_place_on(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Carry the object up to ``clearance_m`` above both where it is and the place's rest height,
    over the aim (place − Θ), ``approach_m`` above its rest, lower it to rest (its frame
    ``rest_height_m`` above the place), hold, let go, withdraw."""
    hand, name = params["hand"], params["object"]
    arm, period = world.arms[hand], world.control_period_s
    standoff = np.zeros(2) if theta is None else np.asarray(theta, float)
    aim = world.knowledge.place(params["onto"]) + np.array([*(-standoff), 0.0])
    rest = aim + [0, 0, params["rest_height_m"]]

    def plan(tool_now: pin.SE3):
        now = held_position(world, name, tool_now)
        clear_z = max(now[2], params["rest_height_m"] + 0.002) + params["clearance_m"]
        world.knowledge.left_at[name] = rest.copy()
        return [held_waypoint(world, name, transform(np.array([*now[:2], clear_z])), 0.6),
                held_waypoint(world, name, transform(rest + [0, 0, params["approach_m"]]), 1.0),
                held_waypoint(world, name, transform(rest), 0.8)]
    return SkillSequence(params["name"], take_hold(world, hand, name) + [
        CartesianPath(f"lower_{name}", arm, plan, period), Hold(f"settle_{name}", arm, 0.3, period)]
        + let_go(world, hand, name, params["retreat_m"], params["rise_first_m"]))


def make_take_off(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Lift the object ``lift_m`` briskly, carry it ``carry_height_m`` above the aside place − Θ,
    set it down with its frame ``rest_height_m`` above the place, let go, withdraw."""
    hand, name = params["hand"], params["object"]
    arm, period = world.arms[hand], world.control_period_s
    standoff = np.zeros(2) if theta is None else np.asarray(theta, float)
    aside = world.knowledge.place(params["to"]) + np.array([*(-standoff), 0.0])

    def plan(tool_now: pin.SE3):
        now = held_position(world, name, tool_now)
        world.knowledge.left_at[name] = aside + [0, 0, params["rest_height_m"]]
        return [held_waypoint(world, name, transform(now + [0, 0, params["lift_m"]]), params["lift_s"]),
                held_waypoint(world, name, transform(aside + [0, 0, params["carry_height_m"]]), 1.0),
                held_waypoint(world, name, transform(aside + [0, 0, params["rest_height_m"]]), 0.6)]
    return SkillSequence(params["name"], take_hold(world, hand, name) + [
        CartesianPath(f"lift_{name}_aside", arm, plan, period)]
        + let_go(world, hand, name, params["retreat_m"], params["rise_first_m"]))


def make_grip_harder(world, params: Mapping[str, Any], theta: np.ndarray | None):
    """Open the hand; its next grip squeezes ``factor`` times its usual. Where the object dropped
    back is where the robot last took it from (where it was held at t = 0, or last gripped)."""
    hand, name = params["hand"], params["object"]
    knowledge = world.knowledge
    knowledge.grip_force_n[hand] = params["factor"] * world.arms[hand].grip_force_n
    knowledge.left_at[name] = knowledge.taken_from[name].copy()
    return Release("open_hand", world.arms[hand])


SKILLS = (
    LibrarySkill("place_on", "carry the held object over a place and lower it onto it", "object", STANDOFF,
                 (_HAND, _OBJECT, SkillParam("onto", "place", "where it goes"),
                  SkillParam("rest_height_m", "number", "its frame's height above the place when it rests [m]"),
                  SkillParam("clearance_m", "number", "how high it is carried over things [m]", 0.06),
                  SkillParam("approach_m", "number", "how far above its rest it comes down from [m]", 0.05),
                  _RETREAT, _RISE_FIRST),
                 make_place_on),
    LibrarySkill("take_off", "lift the object off what it rests on and set it down at an aside place", "object",
                 ThetaSpec((2,), "standoff from the aside place along x and y", "m", -0.1, 0.1),
                 (_HAND, _OBJECT, SkillParam("to", "place", "where it is set down"),
                  SkillParam("lift_m", "number", "how high it is lifted first [m]", 0.08),
                  SkillParam("lift_s", "number", "how fast: the lift's duration [s]", 0.35),
                  SkillParam("carry_height_m", "number", "its height while carried [m]", 0.09),
                  SkillParam("rest_height_m", "number", "its frame's height above the place at rest [m]", 0.012),
                  _RETREAT, _RISE_FIRST),
                 make_take_off),
    LibrarySkill("grip_harder", "open the hand: its next grip, where the object was taken, squeezes harder",
                 "object", None,
                 (_HAND, _OBJECT, SkillParam("factor", "number", "the next grip's force over the usual", 2.0)),
                 make_grip_harder, recovers=("take_off",)),
)
