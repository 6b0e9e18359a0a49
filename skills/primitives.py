"""Motion primitives the operations are written with: reach a pose, slide the tool, bend the
wrist, move the joints. Each returns a skill (skills.skill lifecycle) planned when it starts."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from skills.motion import CartesianPath, Waypoint, minimum_jerk
from skills.robot import Arm, tool_velocity_world
from skills.skill import SkillFeedback, SkillStatus


def reach(name: str, arm: Arm, transform_tool_to_world: np.ndarray, duration_s: float,
          control_period_s: float) -> CartesianPath:
    """Move the tool to a pose (4x4, tool to world [m]) in a straight line."""
    return CartesianPath(name, arm, lambda _: [Waypoint(transform_tool_to_world, duration_s)], control_period_s)


def slide(name: str, arm: Arm, offset_world_m: np.ndarray, duration_s: float,
          control_period_s: float) -> CartesianPath:
    """Move the tool by ``offset_world_m`` [m, world axes] from where it is, keeping its attitude."""
    def plan(tool_now: pin.SE3):
        target = tool_now.homogeneous.copy()
        target[:3, 3] += np.asarray(offset_world_m, float)
        return [Waypoint(target, duration_s)]
    return CartesianPath(name, arm, plan, control_period_s)


def bend_wrist(name: str, arm: Arm, axis_world: np.ndarray, angle_deg: float, duration_s: float,
               control_period_s: float) -> CartesianPath:
    """Turn the tool by ``angle_deg`` about a world axis through the tool's origin."""
    axis = np.asarray(axis_world, float) / np.linalg.norm(axis_world)

    def plan(tool_now: pin.SE3):
        turned = tool_now.homogeneous.copy()
        turned[:3, :3] = pin.exp3(axis * np.radians(angle_deg)) @ tool_now.rotation
        return [Waypoint(turned, duration_s)]
    return CartesianPath(name, arm, plan, control_period_s)


class JointMove:
    """Moves the joints to ``q_target_rad`` in joint space, minimum-jerk timed over
    ``duration_s`` [s]; targets outside the joint limits fail at start, naming the joint."""

    def __init__(self, name: str, arm: Arm, q_target_rad: np.ndarray, duration_s: float,
                 control_period_s: float) -> None:
        self.name, self.arm = name, arm
        self._target = np.asarray(q_target_rad, float)
        self._steps = max(1, round(duration_s / control_period_s))
        self._done = 0
        self._start = np.zeros_like(self._target)
        self._ended: SkillFeedback | None = None

    def start(self) -> None:
        self._start, self._done, self._ended = self.arm.joint_positions_rad(), 0, None
        kinematics = self.arm.kinematics
        outside = np.flatnonzero((self._target < kinematics.lower_rad) | (self._target > kinematics.upper_rad))
        if outside.size:
            joint = kinematics.spec.arm_joints[outside[0]]
            self._ended = SkillFeedback(SkillStatus.FAILED, 0.0, f"{self.name}: {joint} target "
                                        f"{self._target[outside[0]]:.3f} rad is outside its limits",
                                        np.zeros(6))

    def step(self) -> SkillFeedback:
        if self._ended is not None:
            return self._ended
        self._done += 1
        fraction = minimum_jerk(self._done / self._steps)
        self.arm.command_joint_positions(self._start + fraction * (self._target - self._start))
        status = SkillStatus.SUCCEEDED if self._done >= self._steps else SkillStatus.RUNNING
        return SkillFeedback(status, self._done / self._steps, f"{self.name}: moving joints",
                             tool_velocity_world(self.arm))

    def cancel(self) -> None:
        if self._ended is None:
            self.arm.command_joint_positions(self.arm.joint_positions_rad())
            self._ended = SkillFeedback(SkillStatus.FAILED, self._done / self._steps,
                                        f"{self.name}: cancelled", np.zeros(6))
