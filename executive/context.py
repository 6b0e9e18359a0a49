"""What every behaviour of a run shares: the world, the camera, the clock, and the run's events."""

from __future__ import annotations

from dataclasses import dataclass, field

from executive.eye import Eye
from skills.world import World


@dataclass
class RunContext:
    """world: the built scene (skills.world.World: arms, skills, clock); eye: the executive's camera; recovery: whether
    retries and recovery skills are allowed (False: the paper's open-loop baseline, one attempt
    per operation); events: what happened this tick, for the log (checks, attempts)."""

    world: World
    eye: Eye
    recovery: bool = True
    events: list[dict] = field(default_factory=list)

    def now_s(self) -> float:
        """Simulated time [s]; the only clock behaviours read."""
        return self.world.time_s
