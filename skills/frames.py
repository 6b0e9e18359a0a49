"""Homogeneous transforms and the poses skills plan with. Positions [m], angles [rad] unless
a name says deg; T_a_to_b maps coordinates in frame a to frame b.

A held object's pose follows from the tool's: T_object_to_world = T_tool_to_world · T_object_to_tool.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin


def transform(position: np.ndarray, rotation: np.ndarray = np.eye(3)) -> np.ndarray:
    """4x4 homogeneous transform from a position [m] and a rotation matrix."""
    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    matrix[:3, 3] = position
    return matrix


def rotation_rpy_deg(rpy_deg) -> np.ndarray:
    """Rotation matrix of roll, pitch, yaw about fixed x, y, z [deg]."""
    roll, pitch, yaw = np.radians(np.asarray(rpy_deg, float))
    return pin.rpy.rpyToMatrix(float(roll), float(pitch), float(yaw))


def tool_pose_for(transform_object_to_world: np.ndarray, transform_object_to_tool: np.ndarray) -> np.ndarray:
    """Where the tool must be for the held object to be at the given pose."""
    return transform_object_to_world @ np.linalg.inv(transform_object_to_tool)
