"""A lid and a pot on the table: Op.1 (lid onto the pot) and Op.2 (lid off the pot).

The right hand holds the lid by its knob. The pot stands near its nominal place, off by up to
3 cm per seed: the skills aim at the nominal place, and the camera's δ corrects the aim.

Op.1 fails physically when the lid's rim ring lands on the pot's wall instead of inside it:
the lid then sits tilted on the wall, seen over the pot but off centre. Op.2 lifts the lid and
sets it down beside the pot; a heavy lid lifted briskly pulls out of a grip that gives at its
force limit and drops back, so the retry squeezes harder first (the recovery ``regrasp``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin
import pybullet

from sims.panda import GraspSpec
from sims.parts import LidSpec, PanSpec, add_lid, add_pan
from sims.scenes.holding import TOOL_DOWN, put_in_hand, tool_pose_for
from sims.station import PhysicsSpec, Station, StationSpec, transform
from skills.contract import SkillContract, ThetaSpec
from skills.motion import CartesianPath, Grasp, Hold, Release, SkillSequence, Waypoint
from skills.primitives import slide
from skills.skill import Skill

POT_NOMINAL_WORLD = np.array([0.30, 0.0, 0.0])
POT_RADIUS_M = 0.09
POT_HEIGHT_M = 0.08
LID_RADIUS_M = LidSpec().radius_m
ASIDE_OFFSET_WORLD = np.array([0.0, -0.24, 0.0])  # where Op.2 sets the lid down, from the pot
LID_PHYSICS = PhysicsSpec(time_step_s=1.0 / 240.0, control_period_s=1.0 / 120.0, solver_iterations=50)


@dataclass(frozen=True)
class LidSceneParams:
    """pot_offset_m: the pot's place relative to nominal (x, y) [m]; lid_mass_kg; grip_force_n:
    the force at which the lid pulls out of the hand [N]; lid_on_pot: whether the scene starts
    with the lid seated on the pot (Op.2) or held above the table (Op.1)."""

    pot_offset_m: tuple[float, float]
    lid_mass_kg: float
    grip_force_n: float
    lid_on_pot: bool


def sample_params(rng: np.random.Generator, lid_on_pot: bool = False) -> LidSceneParams:
    distance, angle = rng.uniform(0.0, 0.03), rng.uniform(-np.pi, np.pi)
    return LidSceneParams(pot_offset_m=(distance * np.cos(angle), distance * np.sin(angle)),
                          lid_mass_kg=rng.uniform(0.3, 1.0), grip_force_n=rng.uniform(9.0, 16.0),
                          lid_on_pot=lid_on_pot)


POT = PanSpec(radius_m=POT_RADIUS_M, bottom_thickness_m=0.006, rim_height_m=POT_HEIGHT_M, rim_lean_rad=0.0,
              handle_length_m=0.0, mass_kg=1.5, friction=0.8, rgba=(0.75, 0.2, 0.15, 1.0), segments=14)
KNOB_IN_LID = transform(np.array([0.0, 0.0, 0.03]), TOOL_DOWN)


class LidPanScene:
    """Objects: lid (right hand), pot. Skills: see ``skill_names``; Θ is the aim's standoff
    from the pot's nominal place, (x, y) [m]: the lid is aimed at nominal − Θ."""

    name = "lid_pan"
    skill_names = ("place_lid", "take_lid_off", "grip_harder")
    # Both take hold of the lid where the robot last left it when the hand is empty, and let go.
    contracts = {contract.name: contract for contract in (
        SkillContract("place_lid", "carry the lid over the aim and lower it onto the pot", "lid",
                      ThetaSpec((2,), "the aim's standoff from the pot's nominal place along x and y", "m",
                                -0.1, 0.1)),
        SkillContract("take_lid_off", "lift the lid and set it down beside the pot", "lid",
                      ThetaSpec((2,), "standoff from the aside place along x and y", "m", -0.1, 0.1)),
        SkillContract("grip_harder", "open the hand: the next grip on the knob where the lid was taken "
                      "squeezes twice as hard", "lid", recovers=("take_lid_off",)),
    )}

    def __init__(self, params: LidSceneParams, gui: bool = False) -> None:
        self.params = params
        self.station = Station(StationSpec(physics=LID_PHYSICS,
                                           grasp_right=GraspSpec(max_force_n=params.grip_force_n)),
                               gui=gui)
        client = self.station.client_id
        self.pot_world = POT_NOMINAL_WORLD + np.array([*params.pot_offset_m, 0.0])
        self.station.add_object("pot", add_pan(client, POT, tuple(self.pot_world)))
        self.station.add_object("lid", add_lid(client, replace(LidSpec(), mass_kg=params.lid_mass_kg), (0, 0, 1.0)))
        self.lid_to_tool = np.linalg.inv(KNOB_IN_LID)
        if params.lid_on_pot:
            lid_pose = transform(self.pot_world + [0, 0, POT_HEIGHT_M])
        else:
            lid_pose = transform(POT_NOMINAL_WORLD + [-0.05, -0.2, POT_HEIGHT_M + 0.1])
        put_in_hand(self.station, "right", "lid", lid_pose, self.lid_to_tool)
        self._lid_start = lid_pose[:3, 3].copy()
        self._lid_last_known = self._lid_start.copy()
        self._grip_force_n = params.grip_force_n
        self.station.settle()

    def _lid_waypoint(self, lid_position: np.ndarray, duration_s: float) -> Waypoint:
        return Waypoint(tool_pose_for(transform(lid_position), self.lid_to_tool), duration_s)

    def skill(self, name: str, theta=None):
        """The named skill with policy parameter Θ; None, the skill's defaults."""
        factories: dict[str, Callable[..., Skill]] = {
            "place_lid": self.place_lid, "take_lid_off": self.take_lid_off, "grip_harder": self.grip_harder}
        return factories[name]() if theta is None else factories[name](np.asarray(theta, float))

    def _take_hold(self, period: float) -> list:
        """If the hand is empty, reach for the knob where the robot last left the lid and grip.
        The robot knows only where it put the lid, not where the lid went after."""
        arm = self.station.arms["right"]
        if arm.held_object() == "lid":
            return []
        knob = transform(self._lid_last_known + [0, 0, 0.03], TOOL_DOWN)
        above = knob.copy()
        above[2, 3] += 0.06
        return [CartesianPath("reach_knob", arm, lambda _: [Waypoint(above, 0.8), Waypoint(knob, 0.5)], period),
                Grasp("grip_knob", arm, "lid", max_force_n=self._grip_force_n)]

    def _let_go(self, period: float) -> list:
        arm = self.station.arms["right"]
        return [Release("release_lid", arm), slide("retreat", arm, np.array([0.0, 0.0, 0.08]), 0.5, period)]

    def place_lid(self, standoff_m=np.zeros(2)):
        """Op.1: (re)take the lid, carry it over the aim point (nominal − Θ), lower it onto the
        pot, let go and withdraw the hand."""
        arm, period = self.station.arms["right"], self.station.control_period_s
        aim = POT_NOMINAL_WORLD + np.array([*(-np.asarray(standoff_m, float)), 0.0])
        rest = aim + [0, 0, POT_HEIGHT_M - 0.002]

        def plan(tool_now: pin.SE3):
            lid_now = (tool_now.homogeneous @ self.lid_to_tool)[:3, 3]
            clear_z = max(lid_now[2], POT_HEIGHT_M) + 0.06
            self._lid_last_known = rest.copy()
            return [self._lid_waypoint(np.array([*lid_now[:2], clear_z]), 0.6),
                    self._lid_waypoint(aim + [0, 0, POT_HEIGHT_M + 0.05], 1.0),
                    self._lid_waypoint(rest, 0.8)]
        return SkillSequence("place_lid", self._take_hold(period) + [
            CartesianPath("lower_lid", arm, plan, period), Hold("settle_lid", arm, 0.3, period)]
            + self._let_go(period))

    def take_lid_off(self, standoff_m=np.zeros(2)):
        """Op.2: (re)take the lid, lift it briskly and set it down beside the pot, at the aside
        place − Θ; let go and withdraw the hand."""
        arm, period = self.station.arms["right"], self.station.control_period_s
        aside = POT_NOMINAL_WORLD + ASIDE_OFFSET_WORLD + np.array([*(-np.asarray(standoff_m, float)), 0])

        def plan(tool_now: pin.SE3):
            lid_now = (tool_now.homogeneous @ self.lid_to_tool)[:3, 3]
            self._lid_last_known = aside + [0, 0, 0.012]
            return [self._lid_waypoint(lid_now + [0, 0, 0.08], 0.35),
                    self._lid_waypoint(aside + [0, 0, 0.09], 1.0),
                    self._lid_waypoint(aside + [0, 0, 0.012], 0.6)]
        return SkillSequence("take_lid_off", self._take_hold(period) + [
            CartesianPath("lift_lid_aside", arm, plan, period)] + self._let_go(period))

    def grip_harder(self):
        """Recovery for Op.2: open the hand; the next grip on the knob squeezes twice as hard.
        Where the lid dropped back is where the robot took it from."""
        arm = self.station.arms["right"]
        self._grip_force_n = 2.0 * self.params.grip_force_n
        self._lid_last_known = self._lid_start.copy()
        return Release("open_hand", arm)

    # --- ground truth (evaluation only) -------------------------------------------------------
    def ground_truth(self) -> dict[str, bool]:
        return {"lid_seated": bool(self.lid_seated()), "lid_off": bool(self.lid_off())}

    def lid_seated(self) -> bool:
        position, orientation = self.station.pose("lid")
        tilt = np.arccos(np.clip(np.array(pybullet.getMatrixFromQuaternion(orientation))[8], -1, 1))
        centred = np.linalg.norm(position[:2] - self.pot_world[:2]) < 0.006
        return bool(centred and tilt < np.radians(3.0) and self.station.in_contact("lid", "pot"))

    def lid_off(self) -> bool:
        position = self.station.pose("lid")[0]
        return bool(not self.station.in_contact("lid", "pot")
                    and np.linalg.norm(position[:2] - self.pot_world[:2]) > POT_RADIUS_M + LID_RADIUS_M)
