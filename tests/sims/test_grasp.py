"""A grasp holds only what both finger pads touch: fingers closing beside an object hold
nothing and the skill says so; closing on it, they hold it and lift it."""

import numpy as np

from skills.motion import Grasp, Release, run_to_end
from skills.primitives import slide
from skills.skill import SkillStatus


def test_fingers_closing_5_cm_from_the_knob_hold_nothing_and_the_grasp_fails(scene_world):
    with scene_world("lid_off_pan", 0) as (world, evaluation):
        arm, period = world.arms["right"], world.control_period_s
        run_to_end(Release("open", arm), world.step_control, 10)
        for _ in range(40):  # the fingers open
            world.step_control()
        run_to_end(slide("up", arm, np.array([0.0, 0.0, 0.06]), 0.5, period), world.step_control, 200)
        run_to_end(slide("aside", arm, np.array([0.05, 0.0, -0.06]), 0.8, period), world.step_control, 200)
        grasp = run_to_end(Grasp("grip", arm, "lid", control_period_s=period), world.step_control, 100)
        assert grasp.status is SkillStatus.FAILED and "closed on nothing" in grasp.message
        assert arm.held_object() is None
        run_to_end(slide("lift", arm, np.array([0.0, 0.0, 0.1]), 0.6, period), world.step_control, 200)
        assert evaluation.ground_truth()["lid_seated"]  # the lid stayed on the pot


def test_fingers_closing_on_the_knob_hold_the_lid_and_lift_it(scene_world):
    with scene_world("lid_off_pan", 0) as (world, evaluation):
        arm, period = world.arms["right"], world.control_period_s
        run_to_end(Release("open", arm), world.step_control, 10)
        for _ in range(40):
            world.step_control()
        grasp = run_to_end(Grasp("grip", arm, "lid", control_period_s=period), world.step_control, 100)
        assert grasp.status is SkillStatus.SUCCEEDED and arm.held_object() == "lid"
        assert 0.02 < arm.finger_opening_m() < 0.04  # stopped by the 3 cm knob, not closed through it
        run_to_end(slide("lift", arm, np.array([0.0, 0.0, 0.05]), 1.0, period), world.step_control, 300)
        assert not evaluation.ground_truth()["lid_seated"]


def test_a_skill_that_reaches_where_the_robot_wrongly_believes_the_lid_is_fails(scene_world):
    """The robot's belief of where it left the lid 5 cm off: the reach finds no knob."""
    with scene_world("lid_off_pan", 0) as (world, evaluation):
        run_to_end(world.skill("grip_harder"), world.step_control, 10)  # open the hand
        for _ in range(40):
            world.step_control()
        world.knowledge.left_at["lid"] = world.knowledge.left_at["lid"] + np.array([0.05, 0.0, 0.0])
        feedback = run_to_end(world.skill("take_lid_off", (0.0, 0.0)), world.step_control, 2000)
        assert feedback.status is SkillStatus.FAILED and "closed on nothing" in feedback.message
        assert evaluation.ground_truth()["lid_seated"]
