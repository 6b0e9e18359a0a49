"""IK benchmark: Pinocchio damped least squares against pybullet.calculateInverseKinematics.

    python bench/ik.py [--targets 200] [--seed 0]

The same reachable targets for both, per arm (the tool pose of joint angles drawn uniformly
within the limits), both started from the rest posture: position and orientation error of the
reached tool pose (checked by forward kinematics), time per solve, joint-limit violations. The
last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import pinocchio as pin
import pybullet

from sims.station import Station
from skills.ik import IKError, solve_ik


def pinocchio_solve(arm, target: pin.SE3) -> tuple[np.ndarray, float]:
    start = time.perf_counter()
    try:
        q = solve_ik(arm.kinematics, target, arm.kinematics.rest_posture_rad).q_rad
    except IKError as error:
        q = error.best.q_rad
    return q, time.perf_counter() - start


def pybullet_solve(arm, client: int, target: pin.SE3) -> tuple[np.ndarray, float]:
    """PyBullet's null-space IK with the same limits and rest posture, 100 iterations."""
    kinematics = arm.kinematics
    lower, upper = list(kinematics.lower_rad) + [0, 0], list(kinematics.upper_rad) + [0.04, 0.04]
    rest = list(kinematics.rest_posture_rad) + [0.02, 0.02]
    arm.reset(kinematics.rest_posture_rad)
    quaternion = pin.Quaternion(target.rotation)
    start = time.perf_counter()
    solution = pybullet.calculateInverseKinematics(
        arm.body_id, arm.tool_link_index, target.translation.tolist(),
        [quaternion.x, quaternion.y, quaternion.z, quaternion.w], lowerLimits=lower, upperLimits=upper,
        jointRanges=[u - lo for u, lo in zip(upper, lower)], restPoses=rest, maxNumIterations=100,
        residualThreshold=1e-5, physicsClientId=client)
    return np.array(solution[:7]), time.perf_counter() - start


def errors(arm, q: np.ndarray, target: pin.SE3) -> tuple[float, float, bool]:
    reached = arm.kinematics.transform_tool_to_world(q)
    position = float(np.linalg.norm(reached.translation - target.translation))
    orientation = float(np.linalg.norm(pin.log3(reached.rotation.T @ target.rotation)))
    return position, orientation, not arm.kinematics.within_limits(q)


def summarise(rows: list[tuple[float, float, bool, float]]) -> dict:
    position, orientation, violations, seconds = (np.array(column) for column in zip(*rows))
    return {"median_position_error_mm": round(float(np.median(position)) * 1e3, 5),
            "p95_position_error_mm": round(float(np.percentile(position, 95)) * 1e3, 4),
            "median_orientation_error_deg": round(float(np.degrees(np.median(orientation))), 5),
            "misses_over_1mm": int(np.sum(position > 1e-3)),
            "limit_violations": int(np.sum(violations)),
            "median_solve_ms": round(float(np.median(seconds)) * 1e3, 4),
            "p95_solve_ms": round(float(np.percentile(seconds, 95)) * 1e3, 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--targets", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    results = {}
    with Station() as station:
        for name, arm in station.arms.items():
            kinematics = arm.kinematics
            targets = [kinematics.transform_tool_to_world(rng.uniform(kinematics.lower_rad, kinematics.upper_rad))
                       for _ in range(args.targets)]
            ours, theirs = [], []
            for target in targets:
                q, seconds = pinocchio_solve(arm, target)
                ours.append((*errors(arm, q, target), seconds))
                q, seconds = pybullet_solve(arm, station.client_id, target)
                theirs.append((*errors(arm, q, target), seconds))
            results[name] = {"pinocchio_dls": summarise(ours), "pybullet": summarise(theirs)}
            print(f"{name} arm: pinocchio {results[name]['pinocchio_dls']}")
            print(f"{name} arm: pybullet  {results[name]['pybullet']}")
    print(json.dumps({"bench": "ik", "targets_per_arm": args.targets, "arms": results}))


if __name__ == "__main__":
    main()
