"""What a skill needs from an arm. The simulator implements it (sims.panda); a real robot could.

Skills never step the world: each ``Skill.step`` commands the next control period and returns;
whoever owns the world (the executive's runner, a test) advances it by one control period
between steps.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import pinocchio as pin

from skills.kinematics import ArmKinematics


class Arm(Protocol):
    """One arm with a gripper.

    Joint angles [rad] and velocities [rad/s] are in the order of ``kinematics.spec.arm_joints``.
    """

    name: str
    kinematics: ArmKinematics

    @property
    def grip_force_n(self) -> float:
        """The pull its usual grip holds before the object slips [N]: the robot's own setting."""

    def joint_positions_rad(self) -> np.ndarray:
        """Measured joint angles."""

    def joint_velocities_rad_s(self) -> np.ndarray:
        """Measured joint velocities."""

    def command_joint_positions(self, q_rad: np.ndarray) -> None:
        """Position targets the joint controllers track from now on."""

    def close_fingers(self) -> None:
        """Start closing the fingers (they stop where something stops them)."""

    def open_fingers(self) -> None:
        """Start opening the fingers."""

    def finger_opening_m(self) -> float:
        """Measured distance between the fingers [m]."""

    def grasp(self, object_name: str, max_force_n: float | None = None) -> bool:
        """Hold the named object where it is now relative to the tool, if both finger pads touch
        it; False (holding nothing) when they do not. The grip gives way to a pull beyond
        ``max_force_n`` [N] (None: the arm's usual grip)."""

    def release(self) -> None:
        """Let go of whatever the gripper holds and open the fingers; nothing happens if it holds nothing."""

    def held_object(self) -> str | None:
        """Name of the held object, or None."""


def tool_velocity_world(arm: Arm) -> np.ndarray:
    """The tool frame's spatial velocity in world axes: (v [m/s], ω [rad/s]), J(q) q̇.

    The tracker's motion model (Eq. 1) moves a held object's region by this.
    """
    kinematics = arm.kinematics
    q = arm.joint_positions_rad()
    jacobian = pin.computeFrameJacobian(kinematics.model, kinematics.data, q,
                                        kinematics.tool_frame_id, pin.LOCAL_WORLD_ALIGNED)
    twist_base = jacobian @ arm.joint_velocities_rad_s()
    rotation = kinematics.transform_base_to_world.rotation
    return np.concatenate([rotation @ twist_base[:3], rotation @ twist_base[3:]])
