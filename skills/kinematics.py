"""An arm's kinematic model in Pinocchio, built from the same URDF the simulator loads.

Only the arm's joints move in the model: other joints (fingers) are locked at their neutral
value. The model's root is the arm's base link; ``transform_base_to_world`` places it in the
world, so callers speak in world frame and the solver in base frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin


class KinematicsError(Exception):
    """Root of the errors this package raises about models and frames."""


class FrameNotFound(KinematicsError):
    """A frame name that is not in the model; carries the valid names."""

    def __init__(self, name: str, frames: list[str]) -> None:
        self.name, self.frames = name, frames
        super().__init__(f"frame {name!r} is not in the model; frames: {', '.join(frames)}")


class JointNotFound(KinematicsError):
    """A joint name that is not in the model; carries the valid names."""

    def __init__(self, name: str, joints: list[str]) -> None:
        self.name, self.joints = name, joints
        super().__init__(f"joint {name!r} is not in the model; joints: {', '.join(joints)}")


@dataclass(frozen=True)
class ArmSpec:
    """Which part of a URDF is the arm.

    urdf_path:     the robot description (the simulator loads the same file).
    arm_joints:    names of the joints IK may move, base to tip.
    tool_frame:    the frame whose pose IK controls (e.g. a grasp point between the fingers).
    transform_base_to_world: 4x4, where the URDF's root link sits in the world [m].
    rest_posture:  joint angles [rad] the redundant joint is pulled towards.
    """

    urdf_path: str
    arm_joints: tuple[str, ...]
    tool_frame: str
    transform_base_to_world: np.ndarray = field(default_factory=lambda: np.eye(4))
    rest_posture: tuple[float, ...] = ()


class ArmKinematics:
    """Pinocchio model and data of one arm: forward kinematics and Jacobians of the tool frame."""

    def __init__(self, spec: ArmSpec) -> None:
        full = pin.buildModelFromUrdf(spec.urdf_path)
        joint_names = [full.names[i] for i in range(1, full.njoints)]
        for name in spec.arm_joints:
            if name not in joint_names:
                raise JointNotFound(name, joint_names)
        locked = [full.getJointId(name) for name in joint_names if name not in spec.arm_joints]
        self.model = pin.buildReducedModel(full, locked, pin.neutral(full))
        self.data = self.model.createData()
        frame_names = [frame.name for frame in self.model.frames]
        if spec.tool_frame not in frame_names:
            raise FrameNotFound(spec.tool_frame, frame_names)
        self.tool_frame_id = self.model.getFrameId(spec.tool_frame)
        self.spec = spec
        self.transform_base_to_world = pin.SE3(np.asarray(spec.transform_base_to_world, float))
        self.lower_rad = self.model.lowerPositionLimit.copy()
        self.upper_rad = self.model.upperPositionLimit.copy()
        rest = np.asarray(spec.rest_posture, float) if spec.rest_posture else \
            0.5 * (self.lower_rad + self.upper_rad)
        if rest.shape != (self.model.nq,):
            raise KinematicsError(f"rest_posture needs {self.model.nq} angles, got {rest.size}")
        self.rest_posture_rad = rest

    @property
    def dof(self) -> int:
        return self.model.nq

    def transform_tool_to_base(self, q_rad: np.ndarray) -> pin.SE3:
        pin.framesForwardKinematics(self.model, self.data, q_rad)
        return self.data.oMf[self.tool_frame_id].copy()

    def transform_tool_to_world(self, q_rad: np.ndarray) -> pin.SE3:
        return self.transform_base_to_world * self.transform_tool_to_base(q_rad)

    def within_limits(self, q_rad: np.ndarray, tolerance_rad: float = 1e-9) -> bool:
        return bool(np.all(q_rad >= self.lower_rad - tolerance_rad)
                    and np.all(q_rad <= self.upper_rad + tolerance_rad))
