"""Moving a held object, as the robot believes it holds it (``Knowledge.transforms_object_to_tool``:
the grip as declared): a waypoint that puts the object at a pose, and where it is now."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from skills.frames import tool_pose_for
from skills.motion import Waypoint


def held_waypoint(world, object_name: str, transform_object_to_world: np.ndarray, duration_s: float) -> Waypoint:
    """The tool pose that puts the held object at the pose (4x4, object to world), reached in ``duration_s``."""
    return Waypoint(tool_pose_for(transform_object_to_world, world.knowledge.transforms_object_to_tool[object_name]),
                    duration_s)


def held_position(world, object_name: str, tool_now: pin.SE3) -> np.ndarray:
    """The held object's origin now [m, world], from the tool's pose."""
    return (tool_now.homogeneous @ world.knowledge.transforms_object_to_tool[object_name])[:3, 3]
