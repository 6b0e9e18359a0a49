"""A Franka Panda from pybullet_data, mounted in the station; implements skills.robot.Arm.

Joints are position-controlled with the URDF's effort limits. A grasp holds only what both
finger pads touch (within PAD_TOUCH_M) when it closes: then a fixed constraint from the grasp
frame to that object at their relative pose (the Ravens grippers' pattern) holds it, its
``max_force`` [N] finite, so a load beyond it slips; the pads stop colliding with the object
they hold (a squeeze is not simulated), every other link of the hand still does. Fingers that
close on nothing hold nothing. Released, the fingers open, and once they have had
RESTORE_AFTER_PERIODS control periods to open the pads collide with the object again.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import pybullet
import pybullet_data

from skills.kinematics import ArmKinematics, ArmSpec

PANDA_URDF = os.path.join(pybullet_data.getDataPath(), "franka_panda", "panda.urdf")
PANDA_ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
PANDA_FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
PANDA_TOOL_FRAME = "panda_grasptarget"
# Elbow up, wrist pointing down in front of the base.
PANDA_REST_POSTURE_RAD = (0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785)
PAD_TOUCH_M = 0.001
FINGERS_OPEN_M = 0.08
RESTORE_AFTER_PERIODS = 30


@dataclass(frozen=True)
class GraspSpec:
    """max_force_n: the strongest pull the grasp holds before the object slips [N]."""

    max_force_n: float = 60.0


class PandaArm:
    """One Panda in a PyBullet client."""

    def __init__(self, client_id: int, name: str, transform_base_to_world: np.ndarray,
                 resolve_body: Callable[[str], int], grasp: GraspSpec = GraspSpec()) -> None:
        self.name = name
        self._client = client_id
        self._resolve_body = resolve_body
        self._grasp_spec = grasp
        position = transform_base_to_world[:3, 3]
        orientation_xyzw = quaternion_xyzw(transform_base_to_world[:3, :3])
        self.body_id = pybullet.loadURDF(PANDA_URDF, position, orientation_xyzw, useFixedBase=True,
                                         flags=pybullet.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT,
                                         physicsClientId=client_id)
        self.kinematics = ArmKinematics(ArmSpec(
            urdf_path=PANDA_URDF, arm_joints=PANDA_ARM_JOINTS, tool_frame=PANDA_TOOL_FRAME,
            transform_base_to_world=transform_base_to_world, rest_posture=PANDA_REST_POSTURE_RAD))
        by_name = {}
        for index in range(pybullet.getNumJoints(self.body_id, physicsClientId=client_id)):
            info = pybullet.getJointInfo(self.body_id, index, physicsClientId=client_id)
            by_name[info[1].decode()] = index
            by_name.setdefault("link:" + info[12].decode(), index)
        self._arm_indices = [by_name[joint] for joint in PANDA_ARM_JOINTS]
        self._finger_indices = [by_name[joint] for joint in PANDA_FINGER_JOINTS]
        self.tool_link_index = by_name["link:" + PANDA_TOOL_FRAME]
        self._efforts = [pybullet.getJointInfo(self.body_id, i, physicsClientId=client_id)[10]
                         for i in self._arm_indices]
        self._constraint: int | None = None
        self._held: str | None = None
        self._held_body: int | None = None
        self._released: tuple[int, int] | None = None  # (body, control periods until its pads collide again)
        self.reset(np.asarray(PANDA_REST_POSTURE_RAD))

    def reset(self, q_rad: np.ndarray, finger_opening_m: float = 0.04) -> None:
        """Teleport the joints (set-up only, before the world runs) and hold them there."""
        for index, angle in zip(self._arm_indices, q_rad):
            pybullet.resetJointState(self.body_id, index, float(angle), physicsClientId=self._client)
        self._set_fingers(finger_opening_m)
        self.command_joint_positions(q_rad)

    def joint_positions_rad(self) -> np.ndarray:
        states = pybullet.getJointStates(self.body_id, self._arm_indices, physicsClientId=self._client)
        return np.array([state[0] for state in states])

    def joint_velocities_rad_s(self) -> np.ndarray:
        states = pybullet.getJointStates(self.body_id, self._arm_indices, physicsClientId=self._client)
        return np.array([state[1] for state in states])

    def command_joint_positions(self, q_rad: np.ndarray) -> None:
        pybullet.setJointMotorControlArray(self.body_id, self._arm_indices, pybullet.POSITION_CONTROL,
                                           targetPositions=[float(a) for a in q_rad],
                                           forces=self._efforts, positionGains=[0.3] * 7,
                                           physicsClientId=self._client)

    def command_fingers(self, opening_m: float) -> None:
        pybullet.setJointMotorControlArray(self.body_id, self._finger_indices,
                                           pybullet.POSITION_CONTROL,
                                           targetPositions=[opening_m / 2] * 2, forces=[40.0, 40.0],
                                           physicsClientId=self._client)

    def finger_opening_m(self) -> float:
        states = pybullet.getJointStates(self.body_id, self._finger_indices, physicsClientId=self._client)
        return float(sum(state[0] for state in states))

    def close_fingers(self) -> None:
        self.command_fingers(0.0)

    def open_fingers(self) -> None:
        self.command_fingers(FINGERS_OPEN_M)

    def width_between_fingers_m(self, object_name: str) -> float | None:
        """How wide the object is between the open fingers, along their closing axis through the
        tool point [m], from two rays cast inwards from just inside the pads; None when either
        ray meets something else first or nothing (the object is not between the fingers), or
        starts inside it (wider than they open: Bullet then reports no hit, or one at the ray's
        start, by the arm's posture)."""
        chord = self._chord_between_fingers(object_name)
        return None if chord is None else chord[0]

    def off_centre_world_m(self, object_name: str) -> np.ndarray | None:
        """How far the middle of the object's chord between the open fingers lies from the tool
        point, along their closing axis (3-vector, world frame [m]): where closing fingers, which
        move together, would push it from; None as for width_between_fingers_m."""
        chord = self._chord_between_fingers(object_name)
        return None if chord is None else chord[1] * chord[2]

    def _chord_between_fingers(self, object_name: str) -> tuple[float, float, np.ndarray] | None:
        """The object's width along the closing axis through the tool point [m], its middle's
        offset from the tool point along it [m], and the axis (world unit vector)."""
        body = self._resolve_body(object_name)
        position, orientation = pybullet.getLinkState(self.body_id, self.tool_link_index, computeForwardKinematics=True,
                                                      physicsClientId=self._client)[4:6]
        closing = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)[:, 1]
        centre = np.array(position)
        reach = FINGERS_OPEN_M / 2 - 0.001
        hits = pybullet.rayTestBatch([centre + reach * closing, centre - reach * closing], [centre, centre],
                                     physicsClientId=self._client)
        if any(hit[0] != body for hit in hits):
            return None
        (_, _, fraction_a, *_), (_, _, fraction_b, *_) = hits
        if min(fraction_a, fraction_b) <= 0.0:  # a ray that starts inside the object
            return None
        # Ray a meets the object at reach (1 - fraction_a) along +closing, ray b as far along -closing.
        width_m = 2 * reach - reach * (fraction_a + fraction_b)
        return float(width_m), float(reach * (fraction_b - fraction_a) / 2), closing

    def close_on(self, object_name: str) -> bool:
        """Set-up only: open the fingers, then set them where the object between them stops
        them, as closing would. False when the object is not between them."""
        self._set_fingers(FINGERS_OPEN_M)
        width = self.width_between_fingers_m(object_name)
        if width is None:
            return False
        self._set_fingers(width)
        return True

    def _set_fingers(self, opening_m: float) -> None:
        for index in self._finger_indices:
            pybullet.resetJointState(self.body_id, index, opening_m / 2, physicsClientId=self._client)
        self.command_fingers(opening_m)

    def pads_touch(self, object_name: str) -> bool:
        """Whether both finger pads are within PAD_TOUCH_M of the object (any of its links)."""
        body = self._resolve_body(object_name)
        pybullet.performCollisionDetection(physicsClientId=self._client)  # colliders where the joints are now
        return all(pybullet.getClosestPoints(self.body_id, body, PAD_TOUCH_M, linkIndexA=finger,
                                             physicsClientId=self._client)
                   for finger in self._finger_indices)

    def grasp(self, object_name: str, max_force_n: float | None = None) -> bool:
        self._let_go()
        if not self.pads_touch(object_name):
            return False
        body = self._resolve_body(object_name)
        tool_position, tool_orientation = pybullet.getLinkState(
            self.body_id, self.tool_link_index, computeForwardKinematics=True,
            physicsClientId=self._client)[4:6]
        body_position, body_orientation = pybullet.getBasePositionAndOrientation(
            body, physicsClientId=self._client)
        inverse_position, inverse_orientation = pybullet.invertTransform(tool_position, tool_orientation)
        # The object's pose in the tool frame, held as it is now.
        in_tool_position, in_tool_orientation = pybullet.multiplyTransforms(
            inverse_position, inverse_orientation, body_position, body_orientation)
        self._constraint = pybullet.createConstraint(
            self.body_id, self.tool_link_index, body, -1, pybullet.JOINT_FIXED, (0, 0, 0),
            parentFramePosition=in_tool_position, childFramePosition=(0, 0, 0),
            parentFrameOrientation=in_tool_orientation, childFrameOrientation=(0, 0, 0, 1),
            physicsClientId=self._client)
        force = max_force_n if max_force_n is not None else self._grasp_spec.max_force_n
        pybullet.changeConstraint(self._constraint, maxForce=force, physicsClientId=self._client)
        self._set_pad_collisions(body, enabled=False)
        if self._released is not None and self._released[0] == body:
            self._released = None
        self.command_fingers(self.finger_opening_m())  # hold them where the object stopped them
        self._held, self._held_body = object_name, body
        return True

    def release(self) -> None:
        body = self._held_body
        self._let_go()
        if body is not None:
            self.open_fingers()
            self._released = (body, RESTORE_AFTER_PERIODS)

    def after_control_period(self) -> None:
        """Once released fingers have had time to open, their pads collide with the object again."""
        if self._released is None:
            return
        body, periods = self._released
        if periods > 1:
            self._released = (body, periods - 1)
            return
        self._set_pad_collisions(body, enabled=True)
        self._released = None

    def _let_go(self) -> None:
        if self._constraint is not None:
            pybullet.removeConstraint(self._constraint, physicsClientId=self._client)
        self._constraint, self._held, self._held_body = None, None, None

    def _set_pad_collisions(self, body: int, enabled: bool) -> None:
        for finger in self._finger_indices:
            for link in range(-1, pybullet.getNumJoints(body, physicsClientId=self._client)):
                pybullet.setCollisionFilterPair(self.body_id, body, finger, link, int(enabled),
                                                physicsClientId=self._client)

    def held_object(self) -> str | None:
        return self._held

    @property
    def grip_force_n(self) -> float:
        return self._grasp_spec.max_force_n


def quaternion_xyzw(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """PyBullet's (x, y, z, w) quaternion of a rotation matrix."""
    quaternion = pin.Quaternion(np.asarray(rotation, float))
    return (quaternion.x, quaternion.y, quaternion.z, quaternion.w)
