"""Serving a fried egg with a spatula (paper, Experiment 2): Op.5 scoop, Op.4 lift, Op.3 place
on the dish, Op.6 withdraw; shaking the pan is the recovery.

The right hand holds the spatula, the left the pan's handle (the pan rests on the table); the
dish stands to the right. As in the paper, the skills aim at *nominal* places — the egg at the
pan's centre, the dish where it should be — and the camera says how far off things really are.

Why scoops fail here, physically: the blade's thin front edge must get under the egg's bevelled
rim. Where friction between blade and egg drags the egg more than the pan holds it, the egg
slides ahead of the blade instead, until the pan's rim stops it, so a push that ends too soon
leaves the egg pushed, not scooped. How soon is too soon depends on the pan's and the blade's
friction, on where the egg lies (near the far rim it is stopped early) and on its size and
bevel — all drawn per seed. An egg half on the blade tips off as it is lifted.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from sims.parts import (
    DishSpec,
    EggSpec,
    PanSpec,
    SpatulaSpec,
    add_dish,
    add_egg,
    add_pan,
    add_spatula,
    pan_handle_end_local,
    spatula_grip_local,
)
from sims.scenes.holding import TOOL_DOWN, put_in_hand, tool_pose_for
from sims.station import PhysicsSpec, Station, StationSpec, transform
from skills.contract import SkillContract, ThetaSpec
from skills.motion import CartesianPath, SkillSequence, Waypoint
from skills.skill import Skill

PAN_CENTRE_WORLD = np.array([0.28, 0.05, 0.0])
DISH_CENTRE_WORLD = np.array([0.24, -0.26, 0.0])
# The thin blade and the egg's rim need thin collision margins (sims.parts) and a fine step.
# 1/480 s with 40 iterations runs ~7x real time; 1/960 s with 150 runs ~2x and scoops less
# often (seeds 0-9, standoff 0 m: 0/10 against 2/10 here; -0.1 m: 3/10 against 6/10).
EGG_PHYSICS = PhysicsSpec(time_step_s=1.0 / 480.0, control_period_s=1.0 / 120.0, solver_iterations=40)
BLADE_PITCH_RAD = 0.05  # front edge down, so the edge rides on the pan
BLADE_PRESS_M = 0.003
NOMINAL_EGG_RADIUS_M = 0.04  # what the robot assumes; each egg's own size is drawn per seed
MIN_PUSH_M = 0.09  # the blade's shortest push along the pan


@dataclass(frozen=True)
class EggSceneParams:
    """What varies per seed.

    egg: its size, bevel and friction; egg_offset_m: where it lies relative to the pan centre
    (x away from the robot, y to its left); pan_friction, blade_friction: the surfaces'
    coefficients; grip_offset_m: the spatula's shift along its handle in the hand.
    """

    egg: EggSpec
    egg_offset_m: tuple[float, float]
    pan_friction: float
    blade_friction: float
    grip_offset_m: float


def sample_params(rng: np.random.Generator) -> EggSceneParams:
    radius = rng.uniform(0.036, 0.044)
    egg = EggSpec(radius_m=radius, thickness_m=rng.uniform(0.005, 0.007),
                  bevel_m=rng.uniform(0.003, 0.008), taper_m=rng.uniform(0.006, 0.012),
                  mass_kg=rng.uniform(0.04, 0.06), friction=1.0)
    distance = rng.uniform(0.0, 0.035)
    angle = rng.uniform(-np.pi, np.pi)
    return EggSceneParams(egg=egg, egg_offset_m=(distance * np.cos(angle), distance * np.sin(angle)),
                          pan_friction=rng.uniform(0.15, 0.7), blade_friction=rng.uniform(0.1, 0.5),
                          grip_offset_m=rng.uniform(-0.01, 0.01))


class EggSpatulaScene:
    """Objects: spatula (right hand), egg, pan (left hand), dish. Skills: see ``skill_names``."""

    name = "egg_spatula"
    skill_names = ("scoop", "lift", "place_on_dish", "withdraw", "shake_pan")
    contracts = {contract.name: contract for contract in (
        SkillContract("scoop", "push the blade along the pan under the egg", "spatula",
                      ThetaSpec((1, 2), "the blade's aim short of the egg's nominal place along x, "
                                "then to its right (−y)", "m", -0.15, 0.15),
                      held_before="spatula", held_after="spatula"),
        SkillContract("lift", "tip the blade's front up and raise it", "spatula",
                      ThetaSpec((1,), "height", "m", 0.0, 0.2), held_before="spatula", held_after="spatula"),
        SkillContract("place_on_dish", "carry the egg over the dish and tip it off", "spatula",
                      ThetaSpec((1,), "standoff from the dish's nominal centre along y", "m", -0.1, 0.1),
                      held_before="spatula", held_after="spatula"),
        SkillContract("withdraw", "pull the blade back and up, out from under the egg", "spatula",
                      ThetaSpec((1,), "distance pulled back", "m", 0.0, 0.3),
                      held_before="spatula", held_after="spatula"),
        SkillContract("shake_pan", "jerk the pan so the egg slides back to its middle", "pan",
                      held_before="pan", held_after="pan", recovers=("scoop",)),
    )}

    def __init__(self, params: EggSceneParams, gui: bool = False) -> None:
        self.params = params
        self.station = Station(StationSpec(physics=EGG_PHYSICS), gui=gui)
        client = self.station.client_id
        self.pan_spec = replace(PanSpec(), friction=params.pan_friction)
        self.spatula_spec = replace(SpatulaSpec(), friction=params.blade_friction)
        self.station.add_object("pan", add_pan(client, self.pan_spec, tuple(PAN_CENTRE_WORLD)))
        self.station.add_object("dish", add_dish(client, DishSpec(), tuple(DISH_CENTRE_WORLD)))
        egg_position = PAN_CENTRE_WORLD + np.array([*params.egg_offset_m, self.pan_spec.bottom_thickness_m])
        self.station.add_object("egg", add_egg(client, params.egg, tuple(egg_position)))
        self.station.add_object("spatula", add_spatula(client, self.spatula_spec, (0, 0, 0.5), (0, 0, 0, 1)))

        self.spatula_to_tool = np.linalg.inv(transform(
            spatula_grip_local(self.spatula_spec) + np.array([params.grip_offset_m, 0, 0]), TOOL_DOWN))
        put_in_hand(self.station, "right", "spatula", self._blade_pose(self._blade_rest()),
                    self.spatula_to_tool)
        self.pan_to_tool = np.linalg.inv(transform(pan_handle_end_local(self.pan_spec),
                                                   TOOL_DOWN @ pin.rpy.rpyToMatrix(0, 0, -np.pi / 2)))
        put_in_hand(self.station, "left", "pan", transform(PAN_CENTRE_WORLD), self.pan_to_tool)
        self.station.settle()

    # --- geometry ---------------------------------------------------------------------------
    def _pan_surface_z(self) -> float:
        return PAN_CENTRE_WORLD[2] + self.pan_spec.bottom_thickness_m

    def _blade_rest(self) -> np.ndarray:
        """Blade centre above the pan, behind the nominal egg place [m]."""
        return PAN_CENTRE_WORLD + np.array([-0.07, 0.0, 0.08])

    def _blade_pose(self, centre_world: np.ndarray, pitch_rad: float = BLADE_PITCH_RAD) -> np.ndarray:
        """The spatula's pose with its blade's bottom centre at ``centre_world``, front edge +x,
        pitched by ``pitch_rad`` (positive: front edge down)."""
        rotation = pin.rpy.rpyToMatrix(0.0, pitch_rad, 0.0)
        return transform(centre_world, rotation)

    def _blade_on_pan(self, x_world: float, y_world: float) -> np.ndarray:
        """Blade centre with its front edge pressed onto the pan's surface, pitched as for
        scooping; the target lies below the surface and the hand's grasp gives way, so the edge
        stays on the pan despite the arm's millimetres of tracking error."""
        half = self.spatula_spec.blade_length_m / 2
        height = self._pan_surface_z() - BLADE_PRESS_M + np.sin(BLADE_PITCH_RAD) * half
        return np.array([x_world, y_world, height])

    def _spatula_waypoint(self, blade_pose_world: np.ndarray, duration_s: float) -> Waypoint:
        return Waypoint(tool_pose_for(blade_pose_world, self.spatula_to_tool), duration_s)

    # --- skills -------------------------------------------------------------------------------
    def skill(self, name: str, theta=None):
        """The named skill with policy parameter Θ (its meaning is per skill, see each); a Θ of
        several entries gives the skill's arguments in order; None, the skill's defaults."""
        factories: dict[str, Callable[..., Skill]] = {
            "scoop": self.scoop, "lift": self.lift, "place_on_dish": self.place_on_dish, "withdraw": self.withdraw,
            "shake_pan": self.shake_pan}
        arguments = () if theta is None else tuple(float(entry) for entry in np.atleast_1d(theta))
        return factories[name](*arguments)

    def scoop(self, standoff_m: float = 0.0, lateral_m: float = 0.0):
        """Op.5. Push the blade along the pan (+x) under the egg's nominal place, ending with the
        blade's centre ``standoff_m`` short of it (negative: beyond) and ``lateral_m`` to its
        right (−y; negative: to its left). Θ = (standoff_m[, lateral_m]).

        The blade comes down behind the nominal egg, or further back when Θ says the egg lies
        further back, so that it always pushes at least MIN_PUSH_M: coming down on top of an
        egg that lies behind its nominal place would not be a scoop. An aim outside the pan
        (Θ learnt from an egg that left it) is brought back to the pan's bottom: the blade
        comes down on it with its back at the near rim at the furthest and pushes at most to
        the far rim, and its sides stay inside."""
        half = self.spatula_spec.blade_length_m / 2
        radius = self.pan_spec.radius_m
        nominal_egg_x = PAN_CENTRE_WORLD[0]
        end_x = min(nominal_egg_x - standoff_m, PAN_CENTRE_WORLD[0] + radius)
        start_x = min(nominal_egg_x - NOMINAL_EGG_RADIUS_M - 0.01 - half, end_x - MIN_PUSH_M)
        start_x = max(start_x, PAN_CENTRE_WORLD[0] - radius + half)
        end_x = max(end_x, start_x + MIN_PUSH_M)
        lateral_limit = radius - self.spatula_spec.blade_width_m / 2
        y_world = PAN_CENTRE_WORLD[1] - float(np.clip(lateral_m, -lateral_limit, lateral_limit))
        start = self._blade_on_pan(start_x, y_world)
        end = self._blade_on_pan(end_x, y_world)
        period = self.station.control_period_s

        def plan(_: pin.SE3):
            return [self._spatula_waypoint(self._blade_pose(start + [0, 0, 0.03]), 1.0),
                    self._spatula_waypoint(self._blade_pose(start), 0.5),
                    self._spatula_waypoint(self._blade_pose(end), 1.2)]
        return CartesianPath("scoop", self.station.arms["right"], plan, period)

    def lift(self, height_m: float = 0.08):
        """Op.4. Tip the blade's front up, raise it by Θ = height_m and carry it 6 cm towards the
        dish, so the camera sees whether the egg moves with the blade."""
        arm = self.station.arms["right"]

        def plan(tool_now: pin.SE3):
            blade = tool_now.homogeneous @ self.spatula_to_tool
            centre = blade[:3, 3]
            return [self._spatula_waypoint(self._blade_pose(centre + [-0.005, 0, 0.01], -0.1), 0.5),
                    self._spatula_waypoint(self._blade_pose(centre + [-0.01, 0, height_m], -0.1), 1.0),
                    self._spatula_waypoint(self._blade_pose(centre + [-0.01, -0.06, height_m], -0.1), 0.8)]
        return CartesianPath("lift", arm, plan, self.station.control_period_s, settle_s=0.5)

    def place_on_dish(self, standoff_m: float = 0.0):
        """Op.3. Carry the egg over the dish's nominal centre less Θ = standoff_m along y, lower
        it and tip the front down so the egg slides off."""
        arm = self.station.arms["right"]
        over = DISH_CENTRE_WORLD + np.array([0.0, -standoff_m, 0.09])
        low = DISH_CENTRE_WORLD + np.array([0.0, -standoff_m, 0.03])

        def plan(_: pin.SE3):
            return [self._spatula_waypoint(self._blade_pose(over, -0.1), 1.5),
                    self._spatula_waypoint(self._blade_pose(low, 0.0), 0.8),
                    self._spatula_waypoint(self._blade_pose(low + [0.0, 0, -0.012], 0.35), 0.8)]
        return CartesianPath("place_on_dish", arm, plan, self.station.control_period_s, settle_s=0.5)

    def withdraw(self, distance_m: float = 0.12):
        """Op.6. Pull the blade back (−x) by Θ = distance_m and up, out from under the egg."""
        arm = self.station.arms["right"]

        def plan(tool_now: pin.SE3):
            blade = tool_now.homogeneous @ self.spatula_to_tool
            centre = blade[:3, 3]
            return [self._spatula_waypoint(self._blade_pose(centre + [-distance_m, 0, 0.0], 0.1), 0.8),
                    self._spatula_waypoint(self._blade_pose(centre + [-distance_m, 0, 0.06], 0.0), 0.6)]
        return CartesianPath("withdraw", arm, plan, self.station.control_period_s)

    def shake_pan(self, amplitude_m: float = 0.03):
        """Recovery before another scoop: lift the blade clear, then jerk the pan away from the
        robot by ``amplitude_m`` and bring it back slowly, three times: the egg's inertia keeps it
        while the pan jerks, so an egg the blade pushed ahead slides back towards the centre."""
        period = self.station.control_period_s
        left = self.station.arms["left"]
        pan_home = transform(PAN_CENTRE_WORLD)

        def clear(tool_now: pin.SE3):
            blade = tool_now.homogeneous @ self.spatula_to_tool
            return [self._spatula_waypoint(self._blade_pose(blade[:3, 3] + [-0.03, 0, 0.05]), 0.5),
                    self._spatula_waypoint(self._blade_pose(self._blade_rest()), 0.6)]

        def shake(_: pin.SE3):
            out = transform(PAN_CENTRE_WORLD + [amplitude_m, 0, 0.001])
            waypoints = []
            for _ in range(3):
                waypoints += [Waypoint(tool_pose_for(out, self.pan_to_tool), 0.12),
                              Waypoint(tool_pose_for(pan_home, self.pan_to_tool), 0.7)]
            return waypoints
        return SkillSequence("shake_pan", [
            CartesianPath("clear_spatula", self.station.arms["right"], clear, period),
            CartesianPath("shake", left, shake, period, settle_s=0.4)])

    # --- ground truth (evaluation only) -------------------------------------------------------
    def ground_truth(self) -> dict[str, bool]:
        return {"egg_on_spatula": bool(self.egg_on_spatula()), "egg_on_dish": bool(self.egg_on_dish()),
                "egg_dropped": bool(self.egg_dropped())}

    def egg_on_spatula(self) -> bool:
        station = self.station
        egg_z = station.pose("egg")[0][2]
        return station.in_contact("egg", "spatula") and not station.in_contact("egg", "pan") \
            and egg_z > self._pan_surface_z() + 0.02

    def egg_dropped(self) -> bool:
        """The egg left pan, spatula and dish: it lies on the table (the paper's "failed to
        manipulate the egg and slipped it out of the pan")."""
        return self.station.in_contact("egg", "table") or self.station.pose("egg")[0][2] < -0.01

    def egg_on_dish(self) -> bool:
        station = self.station
        position = station.pose("egg")[0]
        inside = np.linalg.norm(position[:2] - DISH_CENTRE_WORLD[:2]) < DishSpec().radius_m
        return bool(station.in_contact("egg", "dish") and not station.in_contact("egg", "spatula") and inside)
