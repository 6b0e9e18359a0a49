"""The station: Pinocchio agrees with PyBullet, grasps hold, faults are named, lifetime."""

import numpy as np
import pinocchio as pin
import pybullet
import pytest

from sims.parts import add_box
from sims.station import Station, UnknownObject
from skills.ik import solve_ik


@pytest.fixture
def station():
    with Station() as built:
        yield built


def test_pinocchio_tool_pose_matches_pybullet_for_random_postures(station):
    arm = station.arms["left"]
    rng = np.random.default_rng(2)
    for _ in range(5):
        q = rng.uniform(arm.kinematics.lower_rad, arm.kinematics.upper_rad)
        arm.reset(q)
        position, orientation = pybullet.getLinkState(arm.body_id, arm.tool_link_index,
                                                      computeForwardKinematics=True,
                                                      physicsClientId=station.client_id)[4:6]
        expected = arm.kinematics.transform_tool_to_world(q)
        np.testing.assert_allclose(position, expected.translation, atol=1e-6)
        rotation = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
        assert np.linalg.norm(pin.log3(expected.rotation.T @ rotation)) < 1e-6


def test_a_grasp_of_an_object_3_cm_below_the_fingers_holds_nothing(station):
    arm = station.arms["right"]
    tool = arm.kinematics.transform_tool_to_world(arm.joint_positions_rad())
    box = add_box(station.client_id, (0.02, 0.02, 0.02), 0.1, tuple(tool.translation - [0, 0, 0.05]))
    station.add_object("box", box)
    assert not arm.grasp("box") and arm.held_object() is None


@pytest.mark.parametrize("half_extents_m, closes", [((0.03, 0.06, 0.012), False), ((0.06, 0.03, 0.012), True)])
def test_fingers_close_on_a_book_only_if_it_is_narrower_than_they_open(station, half_extents_m, closes):
    """A book 12 cm along the fingers' closing axis (world -y, the tool pointing down) is wider
    than they open, 8 cm, wherever the hand stands over it; turned, 6 cm, it is between them. At
    these postures Bullet reported the rays that start inside the wide book as hits at their
    start, and the fingers "closed" on it 7.8 cm apart, inside it."""
    arm = station.arms["right"]
    book = add_box(station.client_id, half_extents_m, 0.3, (0.3, 0.0, 0.016))
    station.add_object("book", book)
    for x_m, y_m in [(0.28, -0.015), (0.29, 0.003), (0.30, -0.005), (0.32, 0.005)]:
        target = np.eye(4)
        target[:3, :3] = np.diag([1.0, -1.0, -1.0])
        target[:3, 3] = (x_m, y_m, 0.016)
        solution = solve_ik(arm.kinematics, pin.SE3(target), arm.joint_positions_rad())
        arm.reset(solution.q_rad, finger_opening_m=0.01)
        reached = arm.kinematics.transform_tool_to_world(solution.q_rad).translation
        pybullet.resetBasePositionAndOrientation(book, reached, (0, 0, 0, 1), physicsClientId=station.client_id)
        assert arm.close_on("book") is closes


def test_grasped_object_follows_the_hand(station):
    arm = station.arms["right"]
    tool = arm.kinematics.transform_tool_to_world(arm.joint_positions_rad())
    # Between the fingers (4 cm apart), a hair wider than their gap: both pads touch it.
    box = add_box(station.client_id, (0.0205, 0.0205, 0.0205), 0.1, tuple(tool.translation))
    station.add_object("box", box)
    assert arm.grasp("box")
    q_target = arm.joint_positions_rad() + np.array([0.3, 0, 0, 0, 0, 0, 0])
    arm.command_joint_positions(q_target)
    before = station.pose("box")[0] - tool.translation
    for _ in range(200):
        station.step_control()
    tool_after = arm.kinematics.transform_tool_to_world(arm.joint_positions_rad())
    after = station.pose("box")[0] - tool_after.translation
    assert np.linalg.norm(tool_after.translation - tool.translation) > 0.05
    np.testing.assert_allclose(np.linalg.norm(after), np.linalg.norm(before), atol=0.003)
    assert arm.held_object() == "box"
    arm.release()
    assert arm.held_object() is None


def test_object_below_the_table_is_a_named_fault(station):
    station.add_object("cube", add_box(station.client_id, (0.02, 0.02, 0.02), 0.1, (0.3, 0.0, 0.05)))
    assert station.faults() == []
    pybullet.resetBasePositionAndOrientation(station.body("cube"), (0.3, 0.0, -0.4), (0, 0, 0, 1),
                                             physicsClientId=station.client_id)
    (fault,) = station.faults()
    assert fault.object_name == "cube" and "fell off the table" in fault.reason


def test_object_far_away_is_a_named_fault(station):
    station.add_object("cube", add_box(station.client_id, (0.02, 0.02, 0.02), 0.1, (3.0, 0.0, 0.05)))
    (fault,) = station.faults()
    assert fault.object_name == "cube" and "left the station" in fault.reason


def test_unknown_object_lists_the_scene_objects(station):
    station.add_object("cube", add_box(station.client_id, (0.02, 0.02, 0.02), 0.1, (0.3, 0.0, 0.05)))
    with pytest.raises(UnknownObject, match="objects: cube"):
        station.body("egg")


def test_time_advances_by_control_periods_and_close_is_idempotent():
    station = Station()
    for _ in range(3):
        station.step_control()
    assert station.time_s == pytest.approx(3 * station.control_period_s)
    station.close()
    station.close()
    assert station.client_id == -1


def test_sealed_the_station_refuses_every_read_of_its_state_and_frames_carry_no_segmentation(station):
    from sims.station import GroundTruthRead
    box = add_box(station.client_id, (0.02, 0.02, 0.02), 0.1, (0.3, 0.0, 0.05), rgba=(0.9, 0.1, 0.1, 1.0))
    station.add_object("box", box)
    assert station.render().body_id is not None
    with station.sealed():
        for read in (lambda: station.pose("box"), lambda: station.velocity("box"),
                     lambda: station.transform_object_to_world("box"), lambda: station.template("box"),
                     lambda: station.in_contact("box", "table"), lambda: station.true_relation("box", "table"),
                     station.faults):
            with pytest.raises(GroundTruthRead, match="inside a tick"):
                read()
        frame = station.render()
        assert frame.rgb.shape[2] == 3 and frame.body_id is None and frame.link_index is None
        assert station.oracle_template("box").mask.any()  # the labelled ablation stays readable
    assert np.isfinite(station.pose("box")[0]).all()  # open again after
