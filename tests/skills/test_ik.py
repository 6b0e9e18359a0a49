"""Damped-least-squares IK on the Panda model: accuracy, limits, posture, failure."""

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from sims.panda import PANDA_ARM_JOINTS, PANDA_REST_POSTURE_RAD, PANDA_TOOL_FRAME, PANDA_URDF
from skills.ik import IKError, IKOptions, solve_ik
from skills.kinematics import ArmKinematics, ArmSpec, FrameNotFound, JointNotFound


@pytest.fixture(scope="module")
def arm():
    return ArmKinematics(ArmSpec(PANDA_URDF, PANDA_ARM_JOINTS, PANDA_TOOL_FRAME,
                                 rest_posture=PANDA_REST_POSTURE_RAD))


def reachable_targets(arm, count, seed):
    rng = np.random.default_rng(seed)
    return [arm.transform_tool_to_world(rng.uniform(arm.lower_rad, arm.upper_rad)) for _ in range(count)]


def test_random_reachable_targets_are_met_within_a_hundredth_of_a_millimetre(arm):
    errors = []
    for target in reachable_targets(arm, 25, seed=5):
        solution = solve_ik(arm, target, arm.rest_posture_rad)
        reached = arm.transform_tool_to_world(solution.q_rad)
        errors.append(np.linalg.norm(reached.translation - target.translation))
        assert arm.within_limits(solution.q_rad)
        assert np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)) <= 1e-4
    assert max(errors) <= 1e-5


def test_target_out_of_reach_raises_with_the_residual(arm):
    far = pin.SE3(np.eye(3), np.array([2.0, 0.0, 0.5]))
    with pytest.raises(IKError) as caught:
        solve_ik(arm, far, arm.rest_posture_rad, IKOptions(restarts=1))
    assert caught.value.best.position_error_m > 0.5
    assert "residual" in str(caught.value)


def test_posture_term_keeps_the_redundant_joints_nearer_rest(arm):
    with_posture, without = [], []
    no_pull = dataclasses.replace(IKOptions(), posture_gain=0.0)
    for target in reachable_targets(arm, 10, seed=9):
        start = arm.rest_posture_rad + 0.3
        with_posture.append(np.linalg.norm(solve_ik(arm, target, start).q_rad - arm.rest_posture_rad))
        without.append(np.linalg.norm(solve_ik(arm, target, start, no_pull).q_rad - arm.rest_posture_rad))
    assert np.mean(with_posture) < np.mean(without)


def test_base_placement_moves_the_tool_with_it():
    spec = ArmSpec(PANDA_URDF, PANDA_ARM_JOINTS, PANDA_TOOL_FRAME)
    base = np.eye(4)
    base[:3, 3] = (0.3, -0.2, 0.1)
    placed = ArmKinematics(dataclasses.replace(spec, transform_base_to_world=base))
    origin = ArmKinematics(spec)
    q = np.zeros(7)
    np.testing.assert_allclose(placed.transform_tool_to_world(q).translation,
                               origin.transform_tool_to_world(q).translation + base[:3, 3])


def test_unknown_frame_names_the_valid_ones():
    with pytest.raises(FrameNotFound, match="panda_hand"):
        ArmKinematics(ArmSpec(PANDA_URDF, PANDA_ARM_JOINTS, "gripper_tip"))


def test_unknown_joint_names_the_valid_ones():
    with pytest.raises(JointNotFound, match="panda_joint1"):
        ArmKinematics(ArmSpec(PANDA_URDF, ("elbow",), PANDA_TOOL_FRAME))
