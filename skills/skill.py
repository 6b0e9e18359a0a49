"""The skill lifecycle: start, then step once per control period until it ends, or cancel.

    skill.start()                 read the arm's state and plan; no motion yet
    feedback = skill.step()       command the next control period; bounded work, never blocks
    ...                           (the world advances one control period between steps)
    skill.cancel()                hold the arm where it is and end

A skill reports failure in its feedback (status FAILED and a reason); it never raises into its
caller for a failure of the task (an unreachable pose, a lost grasp). Programming errors still
raise.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol

import numpy as np


class SkillStatus(enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass(frozen=True)
class SkillFeedback:
    """status; progress in [0, 1]; a message for people; the tool's spatial velocity in world
    axes (v [m/s], ω [rad/s]), which the tracker's motion model uses."""

    status: SkillStatus
    progress: float
    message: str
    tool_velocity_world: np.ndarray


class Skill(Protocol):
    name: str

    def start(self) -> None:
        """Plan from the arm's current state. Called once before the first step."""

    def step(self) -> SkillFeedback:
        """Command one control period."""

    def cancel(self) -> None:
        """Stop where the arm is; later steps report FAILED."""
