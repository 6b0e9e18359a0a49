"""Reach, slide, bend the wrist, move the joints: each against the ideal arm."""

import numpy as np
import pinocchio as pin

from skills.motion import run_to_end
from skills.primitives import JointMove, bend_wrist, reach, slide
from skills.skill import SkillStatus
from tests.skills.test_motion import PERIOD_S, IdealArm


def tool(arm):
    return arm.kinematics.transform_tool_to_world(arm.q)


def test_slide_moves_the_tool_and_keeps_its_attitude():
    arm = IdealArm()
    before = tool(arm)
    assert run_to_end(slide("slide", arm, [0.0, -0.06, 0.02], 0.4, PERIOD_S), lambda: None, 500).status \
        is SkillStatus.SUCCEEDED
    after = tool(arm)
    np.testing.assert_allclose(after.translation - before.translation, [0.0, -0.06, 0.02], atol=1e-4)
    assert np.linalg.norm(pin.log3(before.rotation.T @ after.rotation)) < 1e-3


def test_bend_wrist_turns_about_the_axis_without_moving_the_tool_point():
    arm = IdealArm()
    before = tool(arm)
    run_to_end(bend_wrist("bend", arm, [1.0, 0.0, 0.0], -6.0, 0.3, PERIOD_S), lambda: None, 500)
    after = tool(arm)
    np.testing.assert_allclose(after.translation, before.translation, atol=1e-4)
    np.testing.assert_allclose(pin.log3(after.rotation @ before.rotation.T), [np.radians(-6.0), 0, 0], atol=1e-3)


def test_reach_ends_at_the_pose():
    arm = IdealArm()
    target = tool(arm).homogeneous.copy()
    target[:3, 3] += [0.03, 0.03, 0.0]
    run_to_end(reach("reach", arm, target, 0.4, PERIOD_S), lambda: None, 500)
    np.testing.assert_allclose(tool(arm).translation, target[:3, 3], atol=1e-4)


def test_joint_move_reaches_the_target_in_its_duration():
    arm = IdealArm()
    target = arm.q + 0.2
    move = JointMove("joints", arm, target, 0.5, PERIOD_S)
    move.start()
    statuses = [move.step().status for _ in range(50)]
    assert statuses[-1] is SkillStatus.SUCCEEDED and SkillStatus.SUCCEEDED not in statuses[:-1]
    np.testing.assert_allclose(arm.q, target)


def test_joint_move_outside_the_limits_fails_naming_the_joint():
    arm = IdealArm()
    target = arm.q.copy()
    target[3] = 0.5  # panda_joint4 must stay below 0
    move = JointMove("joints", arm, target, 0.5, PERIOD_S)
    move.start()
    feedback = move.step()
    assert feedback.status is SkillStatus.FAILED and "panda_joint4" in feedback.message
