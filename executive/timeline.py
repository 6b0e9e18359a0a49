"""A run's log as a timeline: what changed at which tick, for replays (inspect, view, export).

A tick line lists only the nodes that tick visited; the others keep what they had. So a node's
history is its list of changes — (tick, status, message) whenever either differs from before —
and its state at tick N is its last change at or before N. Stored this way a 60 000-tick run
costs what its changes cost, not 60 000 copies of the tree.
"""

from __future__ import annotations

from bisect import bisect_right
from dataclasses import dataclass
from pathlib import Path

from executive.log import load

STATUSES = ("INVALID", "RUNNING", "SUCCESS", "FAILURE")


@dataclass(frozen=True)
class Change:
    tick: int
    status: str
    message: str


@dataclass(frozen=True)
class Timeline:
    """header: the log's first line (task, seed, tree); outcome: its last (None for a run that
    was cut off); ticks: the tick numbers logged, in order, with their simulated times [s];
    changes: each node id's history; events: (tick, event) for every check, attempt and group
    restart; blackboard: (tick, values) whenever the blackboard the tree uses changed."""

    header: dict
    outcome: dict | None
    warning: str | None
    ticks: tuple[int, ...]
    times_s: tuple[float, ...]
    changes: dict[str, tuple[Change, ...]]
    events: tuple[tuple[int, dict], ...]
    blackboard: tuple[tuple[int, dict], ...]

    @property
    def nodes(self) -> list[dict]:
        """The tree, depth first from the root: id, name, type, parent, ports."""
        return self.header["tree"]

    @property
    def last_tick(self) -> int:
        return self.ticks[-1] if self.ticks else 0

    def state_at(self, node_id: str, tick: int) -> Change:
        """The node's status and message as of ``tick`` (INVALID before it first ran)."""
        history = self.changes.get(node_id, ())
        index = bisect_right([change.tick for change in history], tick)
        return history[index - 1] if index else Change(0, "INVALID", "")

    def events_until(self, tick: int) -> list[dict]:
        return [event for at, event in self.events if at <= tick]

    def blackboard_at(self, tick: int) -> dict:
        values: dict = {}
        for at, board in self.blackboard:
            if at > tick:
                break
            values = board
        return values


def timeline_from_records(header: dict, ticks: list[dict], outcome: dict | None,
                          warning: str | None = None) -> Timeline:
    histories: dict[str, list[Change]] = {node["id"]: [] for node in header["tree"]}
    events: list[tuple[int, dict]] = []
    boards: list[tuple[int, dict]] = []
    for line in ticks:
        tick = line["tick"]
        for node_id, status, message in line["nodes"]:
            history = histories.setdefault(node_id, [])
            if not history or (history[-1].status, history[-1].message) != (status, message):
                # a node may change twice in a tick: the status it returned, then a reset
                history.append(Change(tick, status, message))
        events.extend((tick, event) for event in line.get("events", ()))
        board = line.get("blackboard", {})
        if not boards or boards[-1][1] != board:
            boards.append((tick, board))
    return Timeline(header=header, outcome=outcome, warning=warning,
                    ticks=tuple(line["tick"] for line in ticks),
                    times_s=tuple(line["time_s"] for line in ticks),
                    changes={node_id: tuple(history) for node_id, history in histories.items()},
                    events=tuple(events), blackboard=tuple(boards))


def load_timeline(path: Path) -> Timeline:
    """Read a tree status log (LogError if it is not one)."""
    header, ticks, outcome, warning = load(path)
    return timeline_from_records(header, ticks, outcome, warning)
