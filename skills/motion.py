"""Motions as skills: Cartesian paths through tool waypoints, holds, grasps and releases, and
sequences of them. Every skill here follows skills.skill's lifecycle.

A Cartesian path is planned at start() from the tool's pose then, so relative motions (bend
the wrist by an angle, slide 10 cm) are written as functions of that pose. Between waypoints the
tool moves on a straight line and turns about a fixed axis, both with minimum-jerk timing
s(τ) = 10τ³ − 15τ⁴ + 6τ⁵; every control period solves IK warm-started from the last command.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from skills.ik import IKError, IKOptions, solve_ik
from skills.robot import Arm, tool_velocity_world
from skills.skill import SkillFeedback, SkillStatus

# Along a path the previous command is a few millimetres away: a few iterations, no restarts.
TRACKING_IK = IKOptions(position_tolerance_m=5e-5, orientation_tolerance_rad=5e-4,
                        max_iterations=40, restarts=0)


@dataclass(frozen=True)
class Waypoint:
    """A tool pose to reach (4x4, tool to world [m]) and the time to get there [s]."""

    transform_tool_to_world: np.ndarray
    duration_s: float

    def __post_init__(self) -> None:
        if self.duration_s <= 0.0:
            raise ValueError(f"Waypoint.duration_s must be positive, got {self.duration_s}")


Plan = Callable[[pin.SE3], Sequence[Waypoint]]


def minimum_jerk(tau: float) -> float:
    """Position fraction at time fraction τ ∈ [0, 1], zero velocity and acceleration at both ends."""
    tau = min(max(tau, 0.0), 1.0)
    return tau ** 3 * (10.0 - 15.0 * tau + 6.0 * tau ** 2)


def interpolate_pose(start: pin.SE3, end: pin.SE3, fraction: float) -> pin.SE3:
    """Straight line in position, rotation about one fixed axis, at ``fraction`` of the way."""
    rotation = start.rotation @ pin.exp3(fraction * pin.log3(start.rotation.T @ end.rotation))
    return pin.SE3(rotation, (1.0 - fraction) * start.translation + fraction * end.translation)


def _feedback(status: SkillStatus, progress: float, message: str, arm: Arm | None) -> SkillFeedback:
    velocity = tool_velocity_world(arm) if arm is not None else np.zeros(6)
    return SkillFeedback(status, progress, message, velocity)


class CartesianPath:
    """Moves one arm's tool through the waypoints ``plan`` gives, then lets it settle.

    control_period_s: time per step [s]; settle_s: extra time at the end for the joints to
    catch up [s]. Ends SUCCEEDED with how far the tool ended from the last waypoint (contact may
    stop it short: whether the motion achieved anything is for the camera to say), or FAILED if
    a pose on the way has no IK solution.
    """

    def __init__(self, name: str, arm: Arm, plan: Plan, control_period_s: float,
                 settle_s: float = 0.25, ik_options: IKOptions = TRACKING_IK) -> None:
        self.name = name
        self.arm = arm
        self._plan = plan
        self._period_s = control_period_s
        self._settle_s = settle_s
        self._ik_options = ik_options
        self._segments: list[tuple[pin.SE3, pin.SE3, float]] = []
        self._elapsed_s = 0.0
        self._ended: SkillFeedback | None = None
        self._q_command = np.zeros(0)

    @property
    def duration_s(self) -> float:
        return sum(duration for _, _, duration in self._segments) + self._settle_s

    def start(self) -> None:
        self._q_command = self.arm.joint_positions_rad()
        pose = self.arm.kinematics.transform_tool_to_world(self._q_command)
        self._segments = []
        for waypoint in self._plan(pose):
            target = pin.SE3(np.asarray(waypoint.transform_tool_to_world, float))
            self._segments.append((pose, target, waypoint.duration_s))
            pose = target
        self._elapsed_s, self._ended = 0.0, None

    def step(self) -> SkillFeedback:
        if self._ended is not None:
            return self._ended
        self._elapsed_s += self._period_s
        moving_s = self.duration_s - self._settle_s
        if self._elapsed_s <= moving_s + self._period_s / 2:
            target = self._pose_at(self._elapsed_s)
            try:
                solution = solve_ik(self.arm.kinematics, target, self._q_command, self._ik_options)
            except IKError as error:
                return self._end(SkillStatus.FAILED, f"{self.name}: pose out of reach: {error}")
            self._q_command = solution.q_rad
            self.arm.command_joint_positions(self._q_command)
            return _feedback(SkillStatus.RUNNING, min(self._elapsed_s / self.duration_s, 1.0),
                             f"{self.name}: moving", self.arm)
        if self._elapsed_s < self.duration_s:
            return _feedback(SkillStatus.RUNNING, min(self._elapsed_s / self.duration_s, 1.0),
                             f"{self.name}: settling", self.arm)
        final = self._segments[-1][1] if self._segments else self._pose_at(0.0)
        reached = self.arm.kinematics.transform_tool_to_world(self.arm.joint_positions_rad())
        miss_mm = 1e3 * np.linalg.norm(reached.translation - final.translation)
        return self._end(SkillStatus.SUCCEEDED, f"{self.name}: done, tool {miss_mm:.1f} mm from target")

    def cancel(self) -> None:
        if self._ended is None:
            self.arm.command_joint_positions(self.arm.joint_positions_rad())
            self._end(SkillStatus.FAILED, f"{self.name}: cancelled")

    def _pose_at(self, time_s: float) -> pin.SE3:
        for start, end, duration in self._segments:
            if time_s <= duration:
                return interpolate_pose(start, end, minimum_jerk(time_s / duration))
            time_s -= duration
        return self._segments[-1][1] if self._segments else \
            self.arm.kinematics.transform_tool_to_world(self._q_command)

    def _end(self, status: SkillStatus, message: str) -> SkillFeedback:
        self._ended = _feedback(status, 1.0, message, self.arm)
        return self._ended


class Hold:
    """Keeps the arm where it was commanded for ``duration_s`` [s] (let things settle)."""

    def __init__(self, name: str, arm: Arm, duration_s: float, control_period_s: float) -> None:
        self.name, self.arm = name, arm
        self._steps = max(1, round(duration_s / control_period_s))
        self._done = 0
        self._cancelled = False

    def start(self) -> None:
        self._done, self._cancelled = 0, False

    def step(self) -> SkillFeedback:
        if self._cancelled:
            return _feedback(SkillStatus.FAILED, 1.0, f"{self.name}: cancelled", self.arm)
        self._done += 1
        status = SkillStatus.SUCCEEDED if self._done >= self._steps else SkillStatus.RUNNING
        return _feedback(status, self._done / self._steps, f"{self.name}: holding", self.arm)

    def cancel(self) -> None:
        self._cancelled = True


class Grasp:
    """Closes the fingers for ``close_s`` [s], then holds the named object if both pads touch it
    (Arm.grasp; ``max_force_n`` as there). FAILED, the fingers opened again, when they closed on
    nothing: the object is not where the robot thought."""

    def __init__(self, name: str, arm: Arm, object_name: str, max_force_n: float | None = None,
                 control_period_s: float = 1.0 / 120.0, close_s: float = 0.3) -> None:
        self.name, self.arm, self.object_name = name, arm, object_name
        self.max_force_n = max_force_n
        self._steps = max(1, round(close_s / control_period_s))
        self._done = 0
        self._ended: SkillFeedback | None = None

    def start(self) -> None:
        self._done, self._ended = 0, None
        self.arm.close_fingers()

    def step(self) -> SkillFeedback:
        if self._ended is not None:
            return self._ended
        self._done += 1
        if self._done < self._steps:
            return _feedback(SkillStatus.RUNNING, self._done / self._steps, f"{self.name}: closing the fingers",
                             self.arm)
        if self.arm.grasp(self.object_name, self.max_force_n):
            self._ended = _feedback(SkillStatus.SUCCEEDED, 1.0, f"{self.name}: holding {self.object_name}", self.arm)
        else:
            self.arm.open_fingers()
            self._ended = _feedback(SkillStatus.FAILED, 1.0,
                                    f"{self.name}: the fingers closed on nothing ({self.object_name} is not "
                                    f"between them)", self.arm)
        return self._ended

    def cancel(self) -> None:
        if self._ended is None:
            self.arm.open_fingers()
            self._ended = _feedback(SkillStatus.FAILED, 1.0, f"{self.name}: cancelled", self.arm)


class Release:
    """Opens the grasp, at once."""

    def __init__(self, name: str, arm: Arm) -> None:
        self.name, self.arm = name, arm

    def start(self) -> None:
        pass

    def step(self) -> SkillFeedback:
        held = self.arm.held_object()
        self.arm.release()
        return _feedback(SkillStatus.SUCCEEDED, 1.0, f"{self.name}: released {held}", self.arm)

    def cancel(self) -> None:
        pass


class SkillSequence:
    """Runs skills one after another; fails with the first that fails."""

    def __init__(self, name: str, skills: Sequence) -> None:
        if not skills:
            raise ValueError(f"SkillSequence {name!r} needs at least one skill")
        self.name = name
        self.skills = list(skills)
        self._index = 0
        self._started = False

    def start(self) -> None:
        self._index, self._started = 0, False

    def step(self) -> SkillFeedback:
        current = self.skills[self._index]
        if not self._started:
            current.start()
            self._started = True
        feedback = current.step()
        if feedback.status is SkillStatus.SUCCEEDED and self._index + 1 < len(self.skills):
            self._index += 1
            self._started = False
            feedback = SkillFeedback(SkillStatus.RUNNING, feedback.progress, feedback.message,
                                     feedback.tool_velocity_world)
        progress = (self._index + feedback.progress) / len(self.skills)
        return SkillFeedback(feedback.status, progress, feedback.message, feedback.tool_velocity_world)

    def cancel(self) -> None:
        self.skills[self._index].cancel()


def run_to_end(skill, step_world: Callable[[], None], max_steps: int) -> SkillFeedback:
    """Start the skill and alternate skill steps and world steps until it ends (bounded).

    For tests and benches; the executive ticks skills itself. After ``max_steps`` the skill is
    cancelled and its FAILED feedback returned.
    """
    skill.start()
    feedback = None
    for _ in range(max_steps):
        feedback = skill.step()
        if feedback.status is not SkillStatus.RUNNING:
            return feedback
        step_world()
    skill.cancel()
    final = skill.step()
    return SkillFeedback(SkillStatus.FAILED, final.progress,
                         f"{skill.name}: still running after {max_steps} steps",
                         final.tool_velocity_world)
