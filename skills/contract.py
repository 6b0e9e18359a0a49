"""What a skill promises and needs, declared beside it and read by the task loader.

A task step names a skill; ``executive validate`` refuses a step the skill cannot serve — a Θ
of the wrong size or out of bounds, the operation's moving role bound to an object the skill
does not move, a recovery for a skill it does not recover, a hand that holds the wrong thing —
before anything runs, at the step's line and column. ``executive skills`` lists the contracts.

In every operation of the paper (Op.1–Op.8) role A is what the skill's hand moves: the lid over
the pot, the spatula under the egg, the file into the folder, the sleeve over the card.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ThetaSpec:
    """The policy parameter Θ a skill takes: ``sizes`` the numbers of entries it accepts (the
    trailing ones optional), what they mean and their unit, and bounds for each entry."""

    sizes: tuple[int, ...]
    meaning: str
    unit: str
    low: float
    high: float

    def describe(self) -> str:
        count = " or ".join(str(size) for size in self.sizes)
        return f"Θ of {count} value(s): {self.meaning} [{self.unit}], each in [{self.low:g}, {self.high:g}]"


@dataclass(frozen=True)
class SkillContract:
    """name: the skill; moves: the scene object its hand moves (bound to role A of the step's
    operation); theta: what Θ it takes (None: it takes none, as a recovery runs with its own
    defaults); held_before / held_after: what the moving hand must hold when the skill starts
    and holds when it ends (None: nothing asked, or it lets go); recovers: the skills it may run
    before, as a step's ``recovery``; hands: the hands it moves (a parallel's items each need
    their own)."""

    name: str
    summary: str
    moves: str
    theta: ThetaSpec | None = None
    held_before: str | None = None
    held_after: str | None = None
    recovers: tuple[str, ...] = ()
    hands: tuple[str, ...] = ()

    def describe(self) -> str:
        parts = [f"moves {self.moves}", self.theta.describe() if self.theta else "takes no Θ"]
        if self.held_before:
            parts.append(f"needs {self.held_before} in hand")
        if self.held_after:
            parts.append(f"ends holding {self.held_after}")
        if self.recovers:
            parts.append(f"recovery for {', '.join(self.recovers)}")
        if self.hands:
            parts.append(f"moves the {' and '.join(self.hands)} hand{'s' if len(self.hands) > 1 else ''}")
        return f"{self.name}: {self.summary} ({'; '.join(parts)})"
