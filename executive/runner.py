"""Run a task: build its scene from the seed, build the tree, tick until it ends, log every tick.

One tick is one control period: the tree ticks (a running skill commands that period), then the
world advances by it. The run ends when the tree succeeds or fails, at the tick limit, when the
scene goes bad (an object off the table, NaN), or on Ctrl-C; the simulator is closed in every
case, and the log's last line says how it ended, with the ground truth labelled as such.
"""

from __future__ import annotations

import importlib.metadata
import platform
import signal
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import py_trees
from py_trees.common import Status

from executive.behaviours import AccompanyCheck
from executive.board import logged_values
from executive.builder import build_tree, preorder, structure
from executive.context import RunContext
from executive.eye import PERCEPTION_PERIOD_S, Eye
from executive.log import LOG_FORMAT, TreeLog
from executive.policy import accompanied
from executive.specs import ConditionSpec, StepSpec, TaskSpec
from executive.tracking import RegionTracking
from executive.worlds import DEFAULT_WORLD, build_world
from perception.hierarchy import ObjectView
from skills.world import Evaluation, World

FAULT_CHECK_EVERY_TICKS = 60


class StopSignal(KeyboardInterrupt):
    """A signal asking the run to stop (SIGTERM; SIGINT arrives as KeyboardInterrupt itself):
    the run ends as ``interrupted``, its log closed with an outcome line naming the signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


@dataclass(frozen=True)
class RunOptions:
    """seed: picks the scene's parameters; out_dir: where the log and frames go; gui: open the
    PyBullet window; recovery: False gives one attempt per operation, each checked; open_loop:
    the checks look but do not decide, every operation runs once (the paper's baseline);
    save_frames: write a picture of every check; log_ticks: write a line per tick (the outcome
    line is always written); fixed_draws: some of the scene's draws by name, instead of drawn
    from the seed (one folder, many trials); world: the world backend (executive.worlds)."""

    seed: int = 0
    out_dir: Path = Path("runs/run")
    gui: bool = False
    recovery: bool = True
    open_loop: bool = False
    save_frames: bool = True
    log_ticks: bool = True
    fixed_draws: dict | None = None
    world: str = DEFAULT_WORLD


@dataclass(frozen=True)
class RunResult:
    """status: success, failure, tick_limit, fault, interrupted or error (an exception inside the
    run, its message the reason), or unverified (an open-loop run that ran every operation: its
    checks looked but did not decide, so the tree vouches for nothing). success_ground_truth: the
    task's own ground-truth predicate at the end. checks: every check (with the true relation,
    labelled ground truth); attempts: every policy-loop attempt. tree: the nodes as the log's
    header lists them; coverage: each node id's [ran, succeeded, failed] over the run."""

    status: str
    ticks: int
    time_s: float
    ground_truth: dict[str, bool]
    success_ground_truth: bool
    log_path: Path
    frames_dir: Path | None
    checks: list[dict] = field(default_factory=list)
    attempts: list[dict] = field(default_factory=list)
    reason: str = ""
    signum: int | None = None  # the signal that interrupted the run
    tree: list[dict] = field(default_factory=list)
    coverage: dict[str, list[bool]] = field(default_factory=dict)


def versions() -> dict[str, str]:
    found = {"python": platform.python_version()}
    for package in ("contact-executive", "py_trees", "pybullet", "pin", "numpy", "opencv-python-headless"):
        try:
            found[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            found[package] = "not installed"
    return found


def run_task(task: TaskSpec, options: RunOptions) -> RunResult:
    scene = task.scene_spec
    assert scene is not None, "tasks come from the loader, which reads their scene"
    out_dir = Path(options.out_dir)
    frames_dir = out_dir / "frames" if options.save_frames else None
    log = TreeLog(out_dir / "tree.jsonl")  # first: a folder that cannot be written fails before the simulator starts
    try:
        world, evaluation, draws = build_world(scene, options.seed, options.fixed_draws, options.gui, options.world)
    except BaseException:
        log.close()
        log.path.unlink()  # nothing ran: an empty file would pass for a run's log
        raise
    checks, attempts = [], []
    nodes: list[dict] = []
    visited: VisitedNodes | None = None
    status, reason, tick, signum = "interrupted", "", 0, None
    completed = 0  # ticks whose tree tick is done and logged
    try:
        context = RunContext(world=world, eye=_eye(task, world, frames_dir, options.seed),
                             recovery=options.recovery and not options.open_loop, open_loop=options.open_loop)
        perception_ticks = max(1, round(PERCEPTION_PERIOD_S / world.control_period_s))
        root = build_tree(task, context)
        nodes, ids = structure(root)
        log.write({"type": "header", "format": LOG_FORMAT, "task": task.name, "task_file": task.source.path,
                   "scene": task.scene, "scene_file": str(scene.path), "world": options.world,
                   "seed": options.seed, "recovery": context.recovery, "open_loop": options.open_loop,
                   "perception": task.perception, "regions": context.eye.mode,
                   "control_period_s": world.control_period_s, "versions": versions(),
                   "draws": {name: np.asarray(value).tolist() for name, value in draws.items()},
                   "steps": [{"id": s.id, "op": s.template.number, "name": s.template.name,
                              "algorithm": s.template.algorithm, "bindings": s.bindings,
                              "skill": s.skill, "recovery": s.recovery, "params": s.params}
                             for s in task.steps],
                   "conditions": [{"id": c.id, "op": c.template.number, "name": c.template.name,
                                   "bindings": c.bindings, "params": c.params} for c in task.conditions],
                   "tree": nodes})
        tree = py_trees.trees.BehaviourTree(root)
        visited = VisitedNodes(ids, preorder(root))
        tree.visitors.append(visited)
        status, reason = "tick_limit", f"no outcome after {task.max_ticks} ticks"
        checked: list[StepSpec | ConditionSpec] = [*task.steps, *task.conditions]
        steps_by_id = {step.id: step for step in checked}
        true_looks: dict[str, np.ndarray] = {}  # step → where the rendered regions were at its look
        for tick in range(1, task.max_ticks + 1):
            context.events.clear()
            with evaluation.sealed():  # the tree decides from the camera and the encoders only
                tree.tick()
            frames = []
            for event in context.events:
                if event["event"] == "check":
                    if event.get("frame"):
                        frames.append(event["frame"])
                    event["ground_truth"] = _check_truth(event, steps_by_id[event["step"]], evaluation,
                                                         context.eye, true_looks)
                    checks.append(event)
                elif event["event"] == "look":
                    step = steps_by_id[event["step"]]
                    true_looks[step.id] = context.eye.mask_centroids_on_plane(
                        tuple(view.mask for view in _rendered(evaluation, event["pair"])), step.delta.plane_z_m)
                elif event["event"] == "attempt":
                    attempts.append(event)
            if options.log_ticks:
                log.write({"type": "tick", "tick": tick, "time_s": world.time_s,
                           "nodes": visited.lines(), "blackboard": logged_values([step.id for step in task.steps]),
                           "events": context.events, "frames": frames})
            completed = tick
            if root.status in (Status.SUCCESS, Status.FAILURE):
                status = ("failure" if root.status is Status.FAILURE
                          else "unverified" if options.open_loop else "success")
                reason = _last_message(root)
                break
            world.step_control()
            if context.eye.tracking is not None and tick % perception_ticks == 0:
                with evaluation.sealed():
                    context.eye.perceive()
            if tick % FAULT_CHECK_EVERY_TICKS == 0 and (faults := evaluation.faults()):
                status = "fault"
                reason = "; ".join(faults)
                root.stop(Status.INVALID)
                break
    except KeyboardInterrupt as stop:
        signum = getattr(stop, "signum", signal.SIGINT)
        status, reason = "interrupted", f"stopped by {signal.Signals(signum).name}"
        tick = completed  # a tick the signal cut short before its log line does not count
    except Exception as error:  # a task that validated ends with its outcome, never a traceback
        status, reason = "error", f"{type(error).__name__}: {error}"
        tick = completed
    finally:
        try:
            truth = evaluation.ground_truth()
        except Exception as error:  # the world died (its error is the outcome): say so, with no truth
            truth, reason = {}, f"{reason} (no ground truth: {type(error).__name__}: {error})"
        time_s = world.time_s
        evaluation.close()
        success_truth = bool(truth.get(task.success_truth, False))
        log.write({"type": "outcome", "status": status, "reason": reason, "ticks": tick, "time_s": time_s,
                   "ground_truth": {**truth, "task_success": success_truth,
                                    "success_predicate": task.success_truth}})
        log.close()
    return RunResult(status=status, ticks=tick, time_s=time_s, ground_truth=truth,
                     success_ground_truth=success_truth, log_path=log.path, frames_dir=frames_dir,
                     checks=checks, attempts=attempts, reason=reason, signum=signum, tree=nodes,
                     coverage=visited.coverage if visited is not None else {})


def _rendered(evaluation: Evaluation, pair: list[str]) -> tuple[ObjectView, ObjectView]:
    """The pair's regions rendered alone now (ground truth: evaluation only)."""
    region_a, region_b = pair
    return evaluation.region_now(region_a), evaluation.region_now(region_b)


def _check_truth(event: dict, step, evaluation: Evaluation, eye: Eye, true_looks: dict[str, np.ndarray]) -> dict:
    """What the check should have seen, from the simulator (evaluation only, after the tick):
    the relation and δ of the regions rendered alone, or for an accompany check whether the
    rendered B moved with A since the step's look."""
    if event["goal"] == "accompany":
        before = true_looks.get(step.id)
        if before is None:
            return {"relation": None}
        after = eye.mask_centroids_on_plane(tuple(view.mask for view in _rendered(evaluation, event["pair"])),
                                            step.delta.plane_z_m)
        went_with, _, _, lag = accompanied(before, after, step.params["delta0_m"], AccompanyCheck.min_motion_m)
        return {"relation": "accompanied" if went_with else "left_behind",
                "delta_m": np.nan_to_num(lag, nan=0.0, posinf=0.0, neginf=0.0).tolist()}
    views = _rendered(evaluation, event["pair"])  # rendered once, for the true relation and the true δ
    region_a, region_b = event["pair"]
    relation = evaluation.true_relation(region_a, region_b, views=views)
    truth = {"relation": None if relation is None else relation.value}
    true_delta = eye.delta_m(*views, step.delta)
    if true_delta is not None:
        truth["delta_m"] = true_delta.tolist()
    return truth


def _eye(task: TaskSpec, world: World, frames_dir: Path | None, seed: int) -> Eye:
    """The run's camera: regions tracked from frames, or rendered alone (oracle)."""
    if task.perception == "oracle":
        return Eye(world, frames_dir)
    checked = {(step.bindings[step.template.check.pair[0]], step.bindings[step.template.check.pair[1]]):
               step.template.check.kind for step in task.steps}
    names = sorted({region for pair in checked for region in pair})  # only what checks look at
    pairs = tuple(sorted(pair for pair, kind in checked.items() if kind == "hierarchy"))
    assert task.scene_spec is not None
    tracking = RegionTracking(world, names, task.scene_spec.deformable, np.random.default_rng([seed, 1]))
    return Eye(world, frames_dir, tracking, pairs)


class VisitedNodes(py_trees.visitors.VisitorBase):
    """Collects a tick's log line: each node the tick visited, with the status it returned and
    its message; then each node whose status changed after its visit or without one (a policy
    loop resetting its attempt, a group restarting its steps: INVALID), so the log holds a check's
    FAILURE and the reset that followed it. Over the run, ``coverage``: whether each node ran,
    succeeded and failed."""

    def __init__(self, ids: dict, behaviours: list[py_trees.behaviour.Behaviour]) -> None:
        super().__init__(full=False)
        self._ids, self._behaviours = ids, behaviours
        self._entries: list[list[str]] = []
        self._logged = {node_id: Status.INVALID.value for node_id in ids.values()}
        self.coverage: dict[str, list[bool]] = {node_id: [False, False, False] for node_id in ids.values()}

    def initialise(self) -> None:
        self._entries = []

    def run(self, behaviour: py_trees.behaviour.Behaviour) -> None:
        node_id = self._ids[behaviour.id]
        self._entries.append([node_id, behaviour.status.value, behaviour.feedback_message])
        ran_succeeded_failed = self.coverage[node_id]
        ran_succeeded_failed[0] = True
        ran_succeeded_failed[1] |= behaviour.status is Status.SUCCESS
        ran_succeeded_failed[2] |= behaviour.status is Status.FAILURE

    def lines(self) -> list[list[str]]:
        """This tick's entries, visits first, then changes made after them (call after each tick)."""
        for node_id, status, _ in self._entries:
            self._logged[node_id] = status
        for behaviour in self._behaviours:
            node_id = self._ids[behaviour.id]
            if behaviour.status.value != self._logged[node_id]:
                self._entries.append([node_id, behaviour.status.value, behaviour.feedback_message])
                self._logged[node_id] = behaviour.status.value
        return self._entries


def _last_message(root: py_trees.behaviour.Behaviour) -> str:
    for behaviour in reversed(preorder(root)):
        if behaviour.status is not Status.INVALID and behaviour.feedback_message:
            return f"{behaviour.name}: {behaviour.feedback_message}"
    return ""
