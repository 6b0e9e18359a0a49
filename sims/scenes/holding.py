"""Putting an object in a hand at set-up, and planning tool poses for a held object.

A held object's pose follows from the tool's: T_object_to_world = T_tool_to_world · T_object_to_tool.
Skills plan with the T_object_to_tool measured when the grasp closed; if the object slips in
the hand later, the plan is off by the slip, as a real robot's would be.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet

from sims.panda import quaternion_xyzw
from sims.station import Station
from skills.ik import solve_ik

# Tool z (the approach axis of the Panda hand) pointing down, tool x along world x.
TOOL_DOWN = pin.rpy.rpyToMatrix(np.pi, 0.0, 0.0)


def put_in_hand(station: Station, arm_name: str, object_name: str,
                transform_object_to_world: np.ndarray, transform_object_to_tool: np.ndarray) -> None:
    """Set-up only: pose the arm by IK so the object sits at the given pose in its hand, place
    the object there, close the grasp, and stop the hand colliding with what it holds."""
    arm = station.arms[arm_name]
    tool_to_world = transform_object_to_world @ np.linalg.inv(transform_object_to_tool)
    solution = solve_ik(arm.kinematics, pin.SE3(tool_to_world), arm.joint_positions_rad())
    arm.reset(solution.q_rad, finger_opening_m=0.01)
    body = station.body(object_name)
    reached = arm.kinematics.transform_tool_to_world(solution.q_rad).homogeneous
    object_to_world = reached @ transform_object_to_tool
    pybullet.resetBasePositionAndOrientation(body, object_to_world[:3, 3],
                                             quaternion_xyzw(object_to_world[:3, :3]),
                                             physicsClientId=station.client_id)
    for link in range(-1, pybullet.getNumJoints(arm.body_id, physicsClientId=station.client_id)):
        for object_link in range(-1, pybullet.getNumJoints(body, physicsClientId=station.client_id)):
            pybullet.setCollisionFilterPair(arm.body_id, body, link, object_link, 0,
                                            physicsClientId=station.client_id)
    arm.grasp(object_name)


def tool_pose_for(transform_object_to_world: np.ndarray, transform_object_to_tool: np.ndarray) -> np.ndarray:
    """Where the tool must be for the held object to be at the given pose."""
    return transform_object_to_world @ np.linalg.inv(transform_object_to_tool)
