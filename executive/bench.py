"""Many seeded trials of a task: success from the ground truth beside the tree's own verdict,
attempts per success, and how often the camera's S agreed with the segmentation's.

Trials run in worker processes, each with its own simulator, local or on Ray
(executive.backends); trial i always runs seed + i, so the records do not depend on where or
how many at once. Each finished trial is appended to ``trials.jsonl`` in the output folder at
once, so a killed bench loses no finished trial; a trial that crashes (or whose worker dies)
counts as a failure with its reason. An interrupted bench (SIGINT, SIGTERM) stops its workers
and summarises the trials that finished. At the end ``bench.json`` holds the summary and the
tree (for ``executive report``); with ``keep_logs`` every trial also keeps its log and check
pictures in ``seed<N>/``.

The tree's verdict is scored against the ground truth: a *false success* is a trial the tree
called a success that the world says is not (the worst outcome), a *false failure* the reverse.
"""

from __future__ import annotations

import json
import signal
import sys
import traceback
from collections import Counter
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import py_trees
from tqdm import tqdm

from executive.backends import BACKENDS, crash_record, run_trials
from executive.loader import find_task, load_task
from executive.runner import RunOptions, run_task


@dataclass(frozen=True)
class BenchOptions:
    trials: int
    seed: int = 0
    workers: int = 1
    recovery: bool = True
    open_loop: bool = False  # the checks look but do not decide (executive.runner.RunOptions)
    out_dir: Path = Path("runs/bench")
    perception: str | None = None  # overrides the task's: oracle or tracked
    keep_logs: bool = False  # each trial's log and check pictures in out_dir/seed<N>/
    backend: str = BACKENDS[0]  # executive.backends.BACKENDS
    address: str | None = None  # a Ray cluster's address; None starts a local Ray


@dataclass(frozen=True)
class TrialJob:
    """One trial, as sent to a worker. perception: None keeps the task's; fixed_draws: some of the
    scene's draws by name instead of drawing them from the seed; keep_logs: keep its log and
    pictures in out_dir/seed<N>/; open_loop: the checks look but do not decide."""

    task_path: str
    seed: int
    recovery: bool = True
    out_dir: str = "runs/bench"
    perception: str | None = None
    keep_logs: bool = False
    fixed_draws: dict | None = None
    open_loop: bool = False


def run_trial(job: TrialJob) -> dict:
    """One trial, never raising: its outcome, attempts and checks, or the crash's reason."""
    seed = job.seed
    try:
        py_trees.blackboard.Blackboard.clear()
        task = load_task(job.task_path)
        if job.perception:
            task = replace(task, perception=job.perception)
        result = run_task(task, RunOptions(seed=seed, out_dir=Path(job.out_dir) / f"seed{seed}", recovery=job.recovery,
                                           open_loop=job.open_loop,
                                           save_frames=job.keep_logs, log_ticks=job.keep_logs,
                                           fixed_draws=job.fixed_draws))
    except Exception as error:  # a crash is a failed trial with its reason, not a lost one
        record = crash_record(seed, f"{type(error).__name__}: {error}")
        record["where"] = traceback.format_exc(limit=-1).strip().splitlines()[-2:]
        return record
    attempts = Counter(record["step"] for record in result.attempts)
    checks = [{"step": c["step"], "goal": c["goal"], "relation": c["relation"], "delta_m": c["delta_m"],
               "delta_bound_m": c.get("delta_bound_m"), "cannot_tell": c.get("cannot_tell"),
               "true_relation": c["ground_truth"].get("relation"), "true_delta_m": c["ground_truth"].get("delta_m")}
              for c in result.checks if "ground_truth" in c]
    attempt_log = [{"step": a["step"], "attempt": a["attempt"], "theta": a["theta"], "relation": a["relation"],
                    "outcome": a["outcome"]} for a in result.attempts]
    return {"seed": seed, "status": result.status, "success": result.success_ground_truth,
            "tree_success": result.status == "success", "reason": result.reason,
            "attempts": dict(attempts), "attempt_log": attempt_log, "checks": checks, "time_s": result.time_s,
            "ground_truth": result.ground_truth, "coverage": result.coverage, "tree": result.tree,
            "log": str(Path(result.log_path).relative_to(job.out_dir)) if job.keep_logs else None}


def summarise(records: list[dict], task_name: str, recovery: bool) -> dict:
    trials = len(records)
    successes = [r for r in records if r["success"]]
    # Agreement is over the checks that named a relation; those that could not tell are counted apart.
    checks = [c for r in records for c in r["checks"] if c["true_relation"] is not None and not c.get("cannot_tell")]
    by_truth: dict[str, list[bool]] = {}
    for check in checks:
        by_truth.setdefault(check["true_relation"], []).append(check["relation"] == check["true_relation"])
    failures = Counter(r["reason"] if r["status"] == "crash" else r["status"] for r in records if not r["success"])
    false_success = [r["seed"] for r in records if r["tree_success"] and not r["success"]]
    false_failure = [r["seed"] for r in records if r["status"] == "failure" and r["success"]]
    cannot_tell = [r["seed"] for r in records if any(c.get("cannot_tell") for c in r["checks"])]
    return {
        "task": task_name, "recovery": recovery, "trials": trials, "successes": len(successes),
        "success_rate": round(len(successes) / trials, 4) if trials else 0.0,
        "tree_success_rate": round(sum(r["tree_success"] for r in records) / trials, 4) if trials else 0.0,
        "mean_attempts": round(sum(sum(r["attempts"].values()) for r in successes) / len(successes), 3)
        if successes else None,
        "estimator_agreement": round(sum(c["relation"] == c["true_relation"] for c in checks) / len(checks), 4)
        if checks else None,
        "estimator_agreement_by_true_state": {state: {"checks": len(v), "agreement": round(sum(v) / len(v), 4)}
                                              for state, v in sorted(by_truth.items())},
        "checks": len(checks), "failures": dict(failures),
        "false_success": len(false_success), "false_success_seeds": false_success,
        "false_failure": len(false_failure), "false_failure_seeds": false_failure,
        "cannot_tell": sum(bool(c.get("cannot_tell")) for r in records for c in r["checks"]),
        "cannot_tell_seeds": cannot_tell,
        "crashes": sum(r["status"] in ("crash", "error") for r in records),
        **_delta_errors(checks),
    }


# A one-sigma bound covers about 68 % of the errors when it is honest.
ONE_SIGMA_SHARE = 0.68
# Past this many bounds at ONE_SIGMA_SHARE the table warns: the goals trust δ more than it is worth
# (the shipped tasks' bounds stand at 0.4-0.7; a box on a small coaster's at 1.5-1.7).
OPTIMISTIC_BOUND_FACTOR = 1.25


def _delta_errors(checks: list[dict]) -> dict:
    """|δ − δ from rendered regions| over the checks that measured δ [mm]: its median and 95th
    percentile, the share of those checks whose bound covered it, and how many times its bound
    the error reaches at ONE_SIGMA_SHARE of them (about 1 or less when the bound is a fair one
    sigma; None without any). A check that could not tell measured none (its δ is logged as
    zeros)."""
    measured = [c for c in checks if c.get("goal") != "accompany" and c.get("true_delta_m") is not None
                and not c.get("cannot_tell") and len(c["delta_m"]) == len(c["true_delta_m"])]
    errors = np.array([float(np.linalg.norm(np.subtract(c["delta_m"], c["true_delta_m"]))) for c in measured])
    if not len(errors):
        return {"median_delta_error_mm": None, "p95_delta_error_mm": None, "delta_within_bound": None,
                "delta_bound_factor": None}
    bounds = np.array([c.get("delta_bound_m") or 0.0 for c in measured])
    # A bound of nothing (none logged) counts as a tenth of a millimetre: the factor stays finite.
    factors = errors / np.maximum(bounds, 1e-4)
    return {"median_delta_error_mm": round(1e3 * float(np.median(errors)), 2),
            "p95_delta_error_mm": round(1e3 * float(np.percentile(errors, 95)), 2),
            "delta_within_bound": round(float(np.mean(errors <= bounds)), 3),
            "delta_bound_factor": round(float(np.percentile(factors, 100 * ONE_SIGMA_SHARE)), 2)}


def run_bench(task_path: Path, options: BenchOptions) -> dict:
    """Run the trials and summarise them. The summary's ``interrupted`` is the signal's number
    when SIGINT or SIGTERM (raised here as KeyboardInterrupt) stopped the bench early, else None;
    ``finished`` counts the trials summarised."""
    task_path = find_task(task_path)
    task = load_task(task_path)  # bad input fails here, before any worker starts
    perception = options.perception or task.perception
    out_dir = Path(options.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    jobs = [TrialJob(str(task_path.resolve()), options.seed + index, recovery=options.recovery,
                     out_dir=str(out_dir.resolve()), perception=options.perception, keep_logs=options.keep_logs,
                     open_loop=options.open_loop) for index in range(options.trials)]
    records: list[dict] = []
    interrupted = None
    with (out_dir / "trials.jsonl").open("w", encoding="utf-8") as log, \
            tqdm(total=options.trials, unit="trial", file=sys.stderr, dynamic_ncols=True,
                 desc=task.name) as progress:
        try:
            for record in run_trials(options.backend, run_trial, jobs, options.workers, options.address):
                records.append(record)
                log.write(json.dumps(record) + "\n")
                log.flush()
                progress.set_postfix(succeeded=sum(r["success"] for r in records), refresh=False)
                progress.update()
        except KeyboardInterrupt as stop:
            interrupted = int(getattr(stop, "signum", None) or signal.SIGINT)
    records.sort(key=lambda r: r["seed"])
    summary = summarise(records, task.name, options.recovery and not options.open_loop)
    summary.update(open_loop=options.open_loop, perception=perception, backend=options.backend,
                   requested=options.trials, finished=len(records), interrupted=interrupted)
    tree: list[dict] = next((r["tree"] for r in records if r.get("tree")), [])
    (out_dir / "bench.json").write_text(json.dumps({"summary": summary, "tree": tree}, indent=1), encoding="utf-8")
    return summary


def table(summary: dict) -> str:
    rows = [("trials", summary["trials"]), ("success (ground truth)", f"{summary['success_rate']:.1%}"),
            ("tree's own verdict", f"{summary['tree_success_rate']:.1%}"),
            ("mean attempts per success", summary["mean_attempts"]),
            ("estimator agreement", "-" if summary["estimator_agreement"] is None
             else f"{summary['estimator_agreement']:.1%} of {summary['checks']} checks")]
    rows += [(f"  when truly {state}", f"{v['agreement']:.1%} of {v['checks']}")
             for state, v in summary["estimator_agreement_by_true_state"].items()]
    if summary["median_delta_error_mm"] is not None:
        rows.append(("δ against rendered regions",
                     f"median error {summary['median_delta_error_mm']} mm, 95th percentile "
                     f"{summary['p95_delta_error_mm']} mm; within its bound in "
                     f"{100 * summary['delta_within_bound']:.0f} % of the checks"))
        factor = summary["delta_bound_factor"]
        if factor > OPTIMISTIC_BOUND_FACTOR:
            rows.append(("  its bound is optimistic here",
                         f"at {100 * ONE_SIGMA_SHARE:.0f} % of the checks δ is off by {factor:.1f}x it (a fair "
                         f"bound: 1x): keep δ0 well inside what counts as done, or a goal may pass on a miss"))
    rows += [("false successes (tree: done; world: not)", _seeds(summary, "false_success")),
             ("false failures (tree: failed; world: done)", _seeds(summary, "false_failure")),
             ("checks that could not tell", _seeds(summary, "cannot_tell"))]
    rows += [(f"failures: {reason}", count) for reason, count in summary["failures"].items()]
    return "\n".join(f"{name:32s} {value}" for name, value in rows)


def _seeds(summary: dict, key: str) -> str:
    seeds = summary[f"{key}_seeds"]
    return f"{summary[key]}" + (f" (seeds {', '.join(map(str, seeds))})" if seeds else "")
