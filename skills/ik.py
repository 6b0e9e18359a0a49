"""Inverse kinematics by damped least squares on the tool frame's Jacobian (Pinocchio).

Each iteration, with the tool's pose T(q) and the target T*, both in the base frame:

    e  = log6(T(q)⁻¹ T*)                       pose error in the tool frame, (v [m], ω [rad])
    J  = −Jlog6(T*⁻¹ T(q)) · J_tool(q)         Jacobian of e, J_tool in the LOCAL frame
    Δq = −Jᵀ (J Jᵀ + λ² I)⁻¹ e  +  (I − J⁺J) k (q_rest − q)
    q  ← clip(q + α Δq, q_min, q_max)

with λ² = λ₀² + w·|e|² (damping grows with the error, so far targets take safe steps). The
second term pulls the redundant joint towards a rest posture without moving the tool, its gain
fading as |e| drops below ``posture_fade_error`` so it never stalls the last, precise steps.
Joints at a limit that the step pushes outwards are taken out of that step's solve, and
clipping keeps every iterate inside the limits. A solve that misses the tolerance from
the start posture is retried from seeded random postures, a bounded number of times, and fails
with IKError carrying the best residual.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from skills.kinematics import ArmKinematics, KinematicsError


@dataclass(frozen=True)
class IKOptions:
    """position_tolerance_m, orientation_tolerance_rad: when the solve is done.
    max_iterations: per start posture; restarts: further random start postures.
    damping: λ₀ in Δq's formula (regularises near singularities); step: α.
    error_damping: w, the growth of λ² with the squared error.
    posture_gain: k, the pull of the redundant joint towards the rest posture [1/iteration];
    posture_fade_error: below this error norm the pull fades linearly to zero.
    max_step_rad: largest change of one joint in one iteration.
    """

    position_tolerance_m: float = 1e-5
    orientation_tolerance_rad: float = 1e-4
    max_iterations: int = 100
    restarts: int = 6
    damping: float = 1e-3
    error_damping: float = 0.1
    step: float = 1.0
    posture_gain: float = 0.2
    posture_fade_error: float = 0.05
    max_step_rad: float = 1.0


@dataclass(frozen=True)
class IKSolution:
    """Joint angles [rad] and how far the tool ends from the target."""

    q_rad: np.ndarray
    position_error_m: float
    orientation_error_rad: float
    iterations: int


class IKError(KinematicsError):
    """The target was not reached within tolerance; carries the best attempt's residual."""

    def __init__(self, best: IKSolution, target_tool_to_world: pin.SE3) -> None:
        self.best = best
        self.target_tool_to_world = target_tool_to_world
        super().__init__(
            f"IK missed target at {np.round(target_tool_to_world.translation, 4).tolist()} m: "
            f"residual {best.position_error_m * 1e3:.2f} mm, "
            f"{np.degrees(best.orientation_error_rad):.2f} deg after {best.iterations} iterations")


def solve_ik(arm: ArmKinematics, target_tool_to_world: pin.SE3, q_start_rad: np.ndarray,
             options: IKOptions = IKOptions(),
             rng: np.random.Generator | None = None) -> IKSolution:
    """Joint angles within limits that put the tool frame at the target pose (world frame).

    Starts from ``q_start_rad`` (clipped into the limits); on a miss, restarts from postures
    drawn from ``rng`` (a fixed seed if None, so the result is deterministic). Raises IKError.
    """
    target = arm.transform_base_to_world.actInv(target_tool_to_world)
    rng = rng if rng is not None else np.random.default_rng(0)
    starts = [np.clip(np.asarray(q_start_rad, float), arm.lower_rad, arm.upper_rad)]
    best: IKSolution | None = None
    for attempt in range(options.restarts + 1):
        if attempt > 0:
            starts.append(rng.uniform(arm.lower_rad, arm.upper_rad))
        solution = _descend(arm, target, starts[-1], options)
        if best is None or _cost(solution) < _cost(best):
            best = solution
        if _converged(solution, options):
            return solution
    assert best is not None, "at least one start is always tried"
    raise IKError(best, target_tool_to_world)


def _descend(arm: ArmKinematics, target: pin.SE3, q: np.ndarray, options: IKOptions) -> IKSolution:
    model, data, frame = arm.model, arm.data, arm.tool_frame_id
    position_tolerance_sq = options.position_tolerance_m ** 2
    orientation_tolerance_sq = options.orientation_tolerance_rad ** 2
    for iteration in range(1, options.max_iterations + 1):
        pin.framesForwardKinematics(model, data, q)
        current_to_target = data.oMf[frame].actInv(target)
        error = pin.log6(current_to_target).vector
        position_sq, orientation_sq = error[:3] @ error[:3], error[3:] @ error[3:]
        if position_sq <= position_tolerance_sq and orientation_sq <= orientation_tolerance_sq:
            return IKSolution(q, float(np.sqrt(position_sq)), float(np.sqrt(orientation_sq)),
                              iteration)
        jacobian = -pin.Jlog6(current_to_target.inverse()) @ \
            pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL)
        error_sq = position_sq + orientation_sq
        damping_sq = options.damping ** 2 + options.error_damping * error_sq
        # The posture pull fades with the error: it picks the family of solutions on the way,
        # and never fights the last, precise iterations.
        posture_gain = options.posture_gain * min(1.0, np.sqrt(error_sq) / options.posture_fade_error)
        delta = _damped_step(jacobian, error, arm.rest_posture_rad - q, damping_sq, posture_gain)
        # Joints at a limit that the step pushes further out are taken out of the solve, so the
        # others make up for them instead of the step being clipped away.
        blocked = ((q <= arm.lower_rad) & (delta < 0)) | ((q >= arm.upper_rad) & (delta > 0))
        if blocked.any():
            jacobian[:, blocked] = 0.0
            delta = _damped_step(jacobian, error, arm.rest_posture_rad - q, damping_sq, posture_gain)
            delta[blocked] = 0.0
        largest = np.max(np.abs(delta))
        if largest > options.max_step_rad:
            delta *= options.max_step_rad / largest
        q = np.clip(q + options.step * delta, arm.lower_rad, arm.upper_rad)
    pin.framesForwardKinematics(model, data, q)
    error = pin.log6(data.oMf[frame].actInv(target)).vector
    return IKSolution(q, float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:])),
                      options.max_iterations)


_IDENTITY_6 = np.eye(6)


def _damped_step(jacobian: np.ndarray, error: np.ndarray, towards_rest: np.ndarray,
                 damping_sq: float, posture_gain: float) -> np.ndarray:
    """Δq = −J⁺e + (I − J⁺J) k (q_rest − q), J⁺ = Jᵀ(JJᵀ + λ²I)⁻¹, in one linear solve.

    damping_sq: λ² [unitless]; posture_gain: k.
    """
    gram = jacobian @ jacobian.T + damping_sq * _IDENTITY_6
    right_hand = np.empty((6, 2))
    right_hand[:, 0] = error
    right_hand[:, 1] = jacobian @ towards_rest
    solved = np.linalg.solve(gram, right_hand)
    posture = posture_gain * (towards_rest - jacobian.T @ solved[:, 1])
    return -jacobian.T @ solved[:, 0] + posture


def _converged(solution: IKSolution, options: IKOptions) -> bool:
    return solution.position_error_m <= options.position_tolerance_m and \
        solution.orientation_error_rad <= options.orientation_tolerance_rad


def _cost(solution: IKSolution) -> float:
    """Residual as one number: 1 mm weighs as much as 1 deg (≈ 17 mrad)."""
    return solution.position_error_m / 1e-3 + solution.orientation_error_rad / np.radians(1.0)
