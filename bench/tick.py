"""Tick benchmark: the executive's cost per tick over a bare py_trees tree of the same shape.

    python bench/tick.py [--repeats 200] [--skill-ticks 50]

Both trees are built for trees/tasks/serve_egg.yaml and run to completion, many times: ours with
its policy loops, blackboard, checks and the runner's visitor that collects the visited nodes
for the log, but a stub
world (skills that take --skill-ticks ticks and do nothing, a camera that sees each goal met);
the bare one with py_trees' Sequence and PassThrough and no-op leaves of the same durations.
Ratios are ours over bare, per tick, measured alternately in the same run: the tree (with the
visitor), and with the log line's node list built too. The last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import py_trees
from py_trees.common import Status

from executive.builder import build_tree, preorder, structure
from executive.context import RunContext
from executive.eye import Observation
from executive.loader import load_task
from executive.runner import VisitedNodes
from perception.hierarchy import Relation
from skills.skill import SkillFeedback, SkillStatus

TASK = Path(__file__).resolve().parent.parent / "trees" / "tasks" / "serve_egg.yaml"


class StubSkill:
    """Takes ``ticks`` steps and does nothing; its feedback is made once, so the stub's own cost
    stays out of the executive's."""

    def __init__(self, name: str, ticks: int) -> None:
        self.name, self.ticks, self.done = name, ticks, 0
        self._running = SkillFeedback(SkillStatus.RUNNING, 0.5, name, np.zeros(6))
        self._finished = SkillFeedback(SkillStatus.SUCCEEDED, 1.0, name, np.zeros(6))

    def start(self) -> None:
        self.done = 0

    def step(self) -> SkillFeedback:
        self.done += 1
        return self._finished if self.done >= self.ticks else self._running

    def cancel(self) -> None:
        pass


class StubStation:
    time_s = 0.0


class StubScene:
    def __init__(self, skill_ticks: int) -> None:
        self.station = StubStation()
        self.skill_ticks = skill_ticks

    def skill(self, name: str, theta) -> StubSkill:
        return StubSkill(name, self.skill_ticks)


class StubEye:
    """Sees every goal met: the expected relation, δ inside (aligned) or beyond (apart) δ0."""

    mode = "stub"

    def __init__(self, task) -> None:
        self.steps = {step.id: step for step in task.steps}

    def check_pair(self, region_a, region_b, delta, label) -> Observation:
        step = self.steps[label.split(" ")[0]]  # labels start with the step's id
        apart = step.template.check.goal == "apart"
        relation = step.template.check.expect or Relation.INDEPENDENT
        return Observation(relation, None, np.zeros(len(delta.components)), 1.0 if apart else 0.0, None)

    def centroids_on_plane(self, region_a, region_b, plane_z_m) -> np.ndarray:
        self.calls = getattr(self, "calls", 0) + 1
        return np.array([[0.1 * self.calls, 0, 0], [0.1 * self.calls, 0, 0]])


class NoOp(py_trees.behaviour.Behaviour):
    def __init__(self, name: str, ticks: int) -> None:
        super().__init__(name)
        self.ticks, self.done = ticks, 0

    def initialise(self) -> None:
        self.done = 0

    def update(self) -> Status:
        self.done += 1
        return Status.SUCCESS if self.done >= self.ticks else Status.RUNNING


def bare_copy(node: py_trees.behaviour.Behaviour, skill_ticks: int) -> py_trees.behaviour.Behaviour:
    """The same shape with py_trees' own nodes: skills take skill_ticks ticks, other leaves one."""
    if isinstance(node, py_trees.composites.Sequence):
        return py_trees.composites.Sequence(node.name, memory=True,
                                            children=[bare_copy(c, skill_ticks) for c in node.children])
    if isinstance(node, py_trees.decorators.Decorator):
        return py_trees.decorators.PassThrough(name=node.name, child=bare_copy(node.decorated, skill_ticks))
    is_skill = type(node).__name__ == "SkillAction"
    return NoOp(node.name, skill_ticks if is_skill else 1)


def run_once(tree: py_trees.trees.BehaviourTree, after_tick=lambda: None,
             max_ticks: int = 100_000) -> tuple[int, float]:
    start = time.perf_counter()
    for tick in range(1, max_ticks + 1):
        tree.tick()
        after_tick()
        if tree.root.status in (Status.SUCCESS, Status.FAILURE):
            break
    return tick, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=200)
    parser.add_argument("--skill-ticks", type=int, default=50)
    args = parser.parse_args()
    task = load_task(TASK)
    ours_root = build_tree(task, RunContext(scene=StubScene(args.skill_ticks), eye=StubEye(task)))
    ours = py_trees.trees.BehaviourTree(ours_root)
    visited = VisitedNodes(structure(ours_root)[1], preorder(ours_root))
    ours.visitors.append(visited)
    bare = py_trees.trees.BehaviourTree(bare_copy(ours_root, args.skill_ticks))
    assert len(preorder(bare.root)) == len(preorder(ours_root))
    seconds = {"tree": 0.0, "tree_and_log_scan": 0.0, "bare": 0.0}
    ticks = dict.fromkeys(seconds, 0)
    runs = {"tree": (ours, lambda: None), "tree_and_log_scan": (ours, visited.lines),
            "bare": (bare, lambda: None)}
    for _ in range(args.repeats):
        for name, (tree, after_tick) in runs.items():
            tree.root.stop(Status.INVALID)
            count, elapsed = run_once(tree, after_tick)
            ticks[name] += count
            seconds[name] += elapsed
    per_tick_us = {name: 1e6 * seconds[name] / ticks[name] for name in seconds}
    for name, value in per_tick_us.items():
        print(f"{name}: {value:.1f} us/tick over {ticks[name]} ticks")
    print(json.dumps({"bench": "tick", "task": TASK.name,
                      "us_per_tick": {k: round(v, 2) for k, v in per_tick_us.items()},
                      "ratio_tree": round(per_tick_us["tree"] / per_tick_us["bare"], 3),
                      "ratio_with_log_scan": round(per_tick_us["tree_and_log_scan"] / per_tick_us["bare"], 3),
                      "ticks_per_run": ticks["tree"] // args.repeats}))


if __name__ == "__main__":
    main()
