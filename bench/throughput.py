"""Throughput: how fast trials run, per task and across workers.

    python bench/throughput.py [--seed 0] [--trials 8] [--scaling-task file_into_folder] [--tasks ...]

For each task, one trial (the seed given, tracked regions, recovery on) in this process:
simulated seconds per wall-clock second (the real-time factor; goal for serve_egg: >= 3 on one
core). Then ``--trials`` trials of the scaling task with 1 worker and with 2 (executive.backends,
as ``executive bench`` runs them): trials per minute and the speed-up (goal: >= 1.8 with 2). A
few trials of very different lengths (serve_egg's retries) measure the longest trial more than
the workers: the default task's trials are alike.
Wall-clock times depend on the machine and on what else runs on it; the last line is JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from executive.backends import run_trials
from executive.bench import TrialJob, run_trial
from trees import shipped_tasks


def real_time_factor(task_path: Path, seed: int, out_dir: Path) -> dict:
    began = time.perf_counter()
    record = run_trial(TrialJob(str(task_path), seed, out_dir=str(out_dir)))
    wall_s = time.perf_counter() - began
    if record["status"] == "crash":
        raise RuntimeError(f"{task_path.stem} seed {seed} crashed: {record['reason']}")
    return {"simulated_s": round(record["time_s"], 2), "wall_s": round(wall_s, 2),
            "real_time_factor": round(record["time_s"] / wall_s, 2), "status": record["status"],
            "attempts": record["attempts"]}


def trials_per_minute(task_path: Path, seeds: list[int], workers: int, out_dir: Path) -> dict:
    jobs = [TrialJob(str(task_path), seed, out_dir=str(out_dir)) for seed in seeds]
    began = time.perf_counter()
    records = list(run_trials("process", run_trial, jobs, workers))
    wall_s = time.perf_counter() - began
    return {"workers": workers, "trials": len(records), "wall_s": round(wall_s, 2),
            "trials_per_minute": round(60.0 * len(records) / wall_s, 2),
            "crashes": sum(r["status"] == "crash" for r in records)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--trials", type=int, default=8, help="trials for the worker comparison")
    parser.add_argument("--scaling-task", default="file_into_folder", help="the task the workers are compared on")
    parser.add_argument("--tasks", nargs="+", default=sorted(shipped_tasks()))
    args = parser.parse_args()
    tasks = shipped_tasks()
    with tempfile.TemporaryDirectory() as scratch:
        per_task = {}
        for name in args.tasks:
            per_task[name] = real_time_factor(tasks[name], args.seed, Path(scratch) / name)
            print(f"{name}: {per_task[name]}", flush=True)
        seeds = list(range(args.seed, args.seed + args.trials))
        scaling = [trials_per_minute(tasks[args.scaling_task], seeds, workers, Path(scratch) / f"w{workers}")
                   for workers in (1, 2)]
        for row in scaling:
            print(f"{args.scaling_task}, {row['workers']} worker(s): {row}", flush=True)
    speedup = round(scaling[1]["trials_per_minute"] / scaling[0]["trials_per_minute"], 2)
    print(json.dumps({"bench": "throughput", "cores": os.cpu_count(), "seed": args.seed, "tasks": per_task,
                      "scaling_task": args.scaling_task, "workers": scaling, "speedup_2_workers": speedup}))


if __name__ == "__main__":
    main()
