"""Parts behave as their docstrings say: a bending sheet keeps its shape under its own weight
and gives to a push at its leading edge beyond its bending torque."""

import numpy as np
import pybullet

from sims.parts import BendingSheetSpec, add_bending_sheet


def leaf_angle_after_push(push_n: float) -> float:
    """Hold the sheet's strip still, push its leading edge up for 0.5 s; the leaf's angle [rad]."""
    client = pybullet.connect(pybullet.DIRECT)
    try:
        return _leaf_angle_after_push(client, push_n)
    finally:
        pybullet.disconnect(client)


def _leaf_angle_after_push(client: int, push_n: float) -> float:
    pybullet.setGravity(0, 0, -9.81, physicsClientId=client)
    spec = BendingSheetSpec()
    sheet = add_bending_sheet(client, spec, (0, 0, 1))
    pybullet.createConstraint(sheet, -1, -1, -1, pybullet.JOINT_FIXED, (0, 0, 0), (0, 0, 0), (0, 0, 1),
                              physicsClientId=client)
    for _ in range(120):
        tip_world = pybullet.getLinkState(sheet, 0, computeForwardKinematics=True, physicsClientId=client)[4]
        pybullet.applyExternalForce(sheet, 0, (0, 0, push_n), (0, spec.half_extents_m[1], tip_world[2]),
                                    pybullet.WORLD_FRAME, physicsClientId=client)
        pybullet.stepSimulation(physicsClientId=client)
    return pybullet.getJointState(sheet, 0, physicsClientId=client)[0]


def test_bending_sheet_keeps_its_shape_under_its_own_weight_and_a_light_push():
    # 0.5 N at the edge, 0.22 m out: 0.11 N·m, well under the 0.3 N·m it holds.
    assert abs(leaf_angle_after_push(0.0)) < np.radians(0.5)
    assert abs(leaf_angle_after_push(0.5)) < np.radians(0.5)


def test_bending_sheet_gives_to_a_push_beyond_its_bending_torque():
    # 3 N at the edge is 0.66 N·m: the leaf bends up, as far as a sheet bends.
    angle = leaf_angle_after_push(3.0)
    assert np.radians(5.0) < angle <= BendingSheetSpec().max_bend_rad + 0.02
