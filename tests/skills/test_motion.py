"""Cartesian paths, holds and sequences, stepped against an ideal arm that goes where told."""

import numpy as np
import pinocchio as pin
import pytest

from sims.panda import PANDA_ARM_JOINTS, PANDA_REST_POSTURE_RAD, PANDA_TOOL_FRAME, PANDA_URDF
from skills.kinematics import ArmKinematics, ArmSpec
from skills.motion import CartesianPath, Hold, SkillSequence, Waypoint, interpolate_pose, minimum_jerk, run_to_end
from skills.skill import SkillStatus

PERIOD_S = 0.01


class IdealArm:
    """Implements skills.robot.Arm: joints are wherever the last command put them."""

    name = "ideal"

    def __init__(self):
        self.kinematics = ArmKinematics(ArmSpec(PANDA_URDF, PANDA_ARM_JOINTS, PANDA_TOOL_FRAME,
                                                rest_posture=PANDA_REST_POSTURE_RAD))
        self.q = np.array(PANDA_REST_POSTURE_RAD)
        self.commands = 0

    def joint_positions_rad(self):
        return self.q.copy()

    def joint_velocities_rad_s(self):
        return np.zeros(7)

    def command_joint_positions(self, q_rad):
        self.q = np.array(q_rad)
        self.commands += 1

    def grasp(self, object_name, max_force_n=None):
        pass

    def release(self):
        pass

    def held_object(self):
        return None


def shifted(pose: pin.SE3, offset) -> np.ndarray:
    target = pose.homogeneous.copy()
    target[:3, 3] += offset
    return target


def test_minimum_jerk_starts_and_ends_at_rest():
    assert minimum_jerk(0.0) == 0.0 and minimum_jerk(1.0) == 1.0 and minimum_jerk(0.5) == 0.5
    step = 1e-4
    assert minimum_jerk(step) < 1e-10 and 1.0 - minimum_jerk(1.0 - step) < 1e-10


def test_interpolated_pose_is_on_the_straight_line_and_the_rotation_axis():
    start = pin.SE3(np.eye(3), np.zeros(3))
    end = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 1.0), np.array([0.2, 0.0, 0.0]))
    middle = interpolate_pose(start, end, 0.5)
    np.testing.assert_allclose(middle.translation, [0.1, 0.0, 0.0])
    np.testing.assert_allclose(pin.log3(middle.rotation), [0.0, 0.0, 0.5], atol=1e-12)


def test_path_reaches_its_last_waypoint_and_takes_its_duration():
    arm = IdealArm()
    start = arm.kinematics.transform_tool_to_world(arm.q)
    path = CartesianPath("move", arm, lambda pose: [Waypoint(shifted(pose, [0.05, 0.02, -0.03]), 0.5)],
                         PERIOD_S, settle_s=0.1)
    feedback = run_to_end(path, lambda: None, max_steps=1000)
    assert feedback.status is SkillStatus.SUCCEEDED
    reached = arm.kinematics.transform_tool_to_world(arm.q)
    np.testing.assert_allclose(reached.translation, start.translation + [0.05, 0.02, -0.03], atol=1e-4)
    assert arm.commands == pytest.approx(0.5 / PERIOD_S, abs=1)


def test_unreachable_waypoint_ends_failed_instead_of_raising():
    arm = IdealArm()
    path = CartesianPath("too_far", arm, lambda pose: [Waypoint(shifted(pose, [1.5, 0.0, 0.0]), 0.3)],
                         PERIOD_S)
    feedback = run_to_end(path, lambda: None, max_steps=1000)
    assert feedback.status is SkillStatus.FAILED
    assert "out of reach" in feedback.message


def test_cancel_ends_the_path_failed():
    arm = IdealArm()
    path = CartesianPath("move", arm, lambda pose: [Waypoint(shifted(pose, [0.05, 0, 0]), 1.0)], PERIOD_S)
    path.start()
    path.step()
    path.cancel()
    assert path.step().status is SkillStatus.FAILED


def test_sequence_runs_children_in_order_and_reports_running_between_them():
    arm = IdealArm()
    sequence = SkillSequence("two_holds", [Hold("first", arm, 0.02, PERIOD_S), Hold("second", arm, 0.03, PERIOD_S)])
    sequence.start()
    statuses = [sequence.step().status for _ in range(5)]
    assert statuses == [SkillStatus.RUNNING] * 4 + [SkillStatus.SUCCEEDED]


def test_run_to_end_is_bounded():
    arm = IdealArm()
    feedback = run_to_end(Hold("long", arm, 10.0, PERIOD_S), lambda: None, max_steps=20)
    assert feedback.status is SkillStatus.FAILED
    assert "after 20 steps" in feedback.message
