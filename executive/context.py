"""What every behaviour of a run shares: the world, the camera, the clock, and the run's events."""

from __future__ import annotations

from dataclasses import dataclass, field

from executive.eye import Eye
from skills.world import World


@dataclass
class RunContext:
    """world: the built scene (skills.world.World: arms, skills, clock); eye: the executive's camera; recovery: whether
    retries and recovery skills are allowed (False: one attempt per operation, each checked);
    open_loop: the checks look and log what they see but do not decide — every operation runs
    once, as in the paper's baseline without the visual function (implies no recovery); events:
    what happened this tick, for the log (checks, attempts)."""

    world: World
    eye: Eye
    recovery: bool = True
    open_loop: bool = False
    events: list[dict] = field(default_factory=list)

    def now_s(self) -> float:
        """Simulated time [s]; the only clock behaviours read."""
        return self.world.time_s
