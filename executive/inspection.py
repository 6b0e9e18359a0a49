"""A tree status log as text (``executive inspect``): the tree at a tick as py_trees draws it,
and the attempts and checks as of that tick — a replay, so later ones are not shown.

The tree is rebuilt from the log's header with stand-in py_trees nodes of the same kinds and
names, given the statuses of that tick, so py_trees.display draws it exactly as it drew the live
tree.
"""

from __future__ import annotations

from pathlib import Path

import py_trees
from py_trees.common import Status

from executive.log import LogError
from executive.timeline import load_timeline

# Logged composites as py_trees draws them: sequence {-}, fallback {o}, parallel /_/.
_COMPOSITES = {
    "Sequence": lambda name, kids: py_trees.composites.Sequence(name, memory=True, children=kids),
    "Selector": lambda name, kids: py_trees.composites.Selector(name, memory=True, children=kids),
    "Parallel": lambda name, kids: py_trees.composites.Parallel(
        name, policy=py_trees.common.ParallelPolicy.SuccessOnAll(), children=kids),
}
_DECORATORS = {"PolicyLoop", "GroupRetry"}


class _Leaf(py_trees.behaviour.Behaviour):
    """A logged leaf: it only shows the status it is given."""

    def update(self) -> Status:
        return self.status


def stand_in_tree(nodes: list[dict], statuses: dict[str, tuple[str, str]]) -> py_trees.behaviour.Behaviour:
    """py_trees nodes with the logged names, kinds and statuses (leaves, sequences, decorators)."""
    children: dict[str | None, list[dict]] = {}
    for node in nodes:
        children.setdefault(node["parent"], []).append(node)

    def build(node: dict) -> py_trees.behaviour.Behaviour:
        kids = [build(child) for child in children.get(node["id"], [])]
        made: py_trees.behaviour.Behaviour
        if node["type"] in _COMPOSITES:
            made = _COMPOSITES[node["type"]](node["name"], kids)
        elif node["type"] in _DECORATORS:
            made = py_trees.decorators.PassThrough(name=node["name"], child=kids[0])
        else:
            made = _Leaf(node["name"])
        status, message = statuses.get(node["id"], ("INVALID", ""))
        made.status = Status(status)
        made.feedback_message = message
        return made

    (root,) = children[None]
    return build(root)


def attempts_table(ticks: list[dict]) -> list[str]:
    """One row per attempt, with the check it ended on; an attempt whose skill failed before its
    check has none (a step redone by a group counts its attempts from 1 again)."""
    pending_check, rows = {}, []
    for line in ticks:
        for event in line["events"]:
            if event["event"] == "check":
                pending_check[event["step"]] = event
            elif event["event"] == "attempt":
                check = pending_check.pop(event["step"], {})
                truth = (check.get("ground_truth") or {}).get("relation", "-")
                delta = check.get("delta_m")
                bound = check.get("delta_bound_m")
                delta_text = f"{_fmt(delta)}±{bound * 1e3:.0f}mm" if delta and bound else _fmt(delta) if delta else "-"
                rows.append(
                    f"{event['step']:14s} {event['attempt']:>3d}  Θ={_fmt(event['theta']):18s} "
                    f"ε={_fmt(event['epsilon']):6s} S={(event['relation'] or '-'):13s} "
                    f"δ={delta_text:22s} truth={str(truth):13s} "
                    f"{event['outcome']}" + (f" → Θ={_fmt(event['theta_next'])}" if 'theta_next' in event else "")
                    + (f"  (cannot tell: {event['cannot_tell']})" if event.get("cannot_tell") else "")
                    + (f"  frame {check['frame']}" if check.get("frame") else ""))
    return rows


def _fmt(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(f"{v:.4g}" for v in value) + "]"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def render(path: Path, tick: int | None = None) -> str:
    timeline = load_timeline(path)
    header, outcome, last = timeline.header, timeline.outcome, timeline.last_tick
    tick = last if tick is None else tick
    if timeline.ticks and not 1 <= tick <= last:
        raise LogError(f"{path}: tick {tick} is not in the log (ticks 1 to {last})")
    lines = [f"task {header['task']} ({header['task_file']}), scene {header['scene']}, seed {header['seed']}, "
             f"recovery {'on' if header['recovery'] else 'off'}"
             f"{', open loop (checks not acted on)' if header.get('open_loop') else ''}, regions: {header['regions']}"]
    if timeline.warning:
        lines.append(f"warning: {timeline.warning}")
    statuses = {node["id"]: (state.status, state.message) for node in timeline.nodes
                for state in (timeline.state_at(node["id"], tick),)}
    time_s = timeline.times_s[timeline.ticks.index(tick)] if tick in timeline.ticks else 0.0
    lines.append(f"\ntree at tick {tick} of {last} ({time_s:.2f} s simulated):")
    root = stand_in_tree(timeline.nodes, statuses)
    lines.append(py_trees.display.unicode_tree(root, show_status=True))
    lines.append(f"attempts as of tick {tick} (S and δ from the camera; truth: the segmentation's relation, "
                 f"ground truth):")
    lines.extend(attempts_table([{"events": timeline.events_until(tick)}]) or ["  none yet"])
    if outcome is None:
        lines.append("\noutcome: none (the run was cut off)")
    elif tick < last:
        lines.append(f"\noutcome (after tick {last}, not yet at tick {tick}): {outcome['status']}")
    else:
        lines.append(f"\noutcome: {outcome['status']} ({outcome['reason']}) after {outcome['ticks']} ticks; "
                     f"ground truth: {outcome['ground_truth']}")
    return "\n".join(lines)
