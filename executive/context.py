"""What every behaviour of a run shares: the scene, the camera, the clock, and the run's events."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from executive.eye import Eye


@dataclass
class RunContext:
    """scene: the built scene (skills, station); eye: the executive's camera; recovery: whether
    retries and recovery skills are allowed (False: the paper's open-loop baseline, one attempt
    per operation); events: what happened this tick, for the log (checks, attempts)."""

    scene: Any
    eye: Eye
    recovery: bool = True
    events: list[dict] = field(default_factory=list)

    def now_s(self) -> float:
        """Simulated time [s]; the only clock behaviours read."""
        return self.scene.station.time_s
