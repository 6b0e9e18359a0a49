"""executive bench: trials counted from the ground truth, kept as they finish, crashes kept."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from executive.bench import OPTIMISTIC_BOUND_FACTOR, TrialJob, run_trial, summarise, table
from tests.executive.subprocesses import sigint_as_from_a_terminal
from trees import shipped_tasks

ROOT = Path(__file__).resolve().parents[2]


def test_bench_cli_ends_with_the_json_summary_and_keeps_every_trial(tmp_path):
    result = subprocess.run([sys.executable, "-m", "executive", "bench", "trees/tasks/lid_on_pan.yaml",
                             "--trials", "2", "--seed", "2", "--workers", "2", "--perception", "oracle", "--json",
                             "--out", str(tmp_path)],
                            cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout.strip().splitlines()[-1])
    for key in ("trials", "successes", "success_rate", "tree_success_rate", "mean_attempts",
                "estimator_agreement"):
        assert key in summary
    assert summary["trials"] == 2 and summary["successes"] == 2
    trials = [json.loads(line) for line in (tmp_path / "trials.jsonl").read_text().splitlines()]
    assert sorted(t["seed"] for t in trials) == [2, 3]
    # the verdict scored against the ground truth, with the seeds of each kind of mistake
    assert summary["false_success"] == len(summary["false_success_seeds"]) == \
        sum(t["tree_success"] and not t["success"] for t in trials)
    assert "false_failure" in summary and "cannot_tell" in summary
    bench = json.loads((tmp_path / "bench.json").read_text())
    assert bench["summary"]["trials"] == 2 and bench["tree"][0]["id"] == "n0"
    assert all(t["coverage"]["n0"][0] for t in trials)  # the root ran in every trial
    assert all(t["checks"] and all(c["true_relation"] for c in t["checks"]) for t in trials)
    for trial in trials:  # one entry per attempt, Θ as it was tried, the last one ending the step
        log = trial["attempt_log"]
        assert [a["attempt"] for a in log] == list(range(1, len(log) + 1))
        assert len(log) == sum(trial["attempts"].values()) and log[-1]["outcome"] == "goal reached"
        assert all(len(a["theta"]) == 2 for a in log)


def test_a_trial_that_crashes_is_a_failure_with_its_reason(tmp_path):
    record = run_trial(TrialJob(str(tmp_path / "missing.yaml"), 0, out_dir=str(tmp_path)))
    assert record["status"] == "crash" and not record["success"]
    assert "no such file" in record["reason"]
    summary = summarise([record], "t", True)
    assert summary["trials"] == 1 and summary["success_rate"] == 0.0
    assert list(summary["failures"].values()) == [1]


def test_summary_reports_the_delta_error_against_rendered_regions_and_how_often_its_bound_covers_it():
    def check(delta, true_delta, bound_m=0.006, cannot_tell=None):
        return {"relation": "one_way_up", "true_relation": "one_way_up", "delta_m": delta, "true_delta_m": true_delta,
                "delta_bound_m": bound_m, "cannot_tell": cannot_tell}
    could_not_tell = check([0.0, 0.0], [0.2, 0.0], 0.0, "egg's region is lost")  # measured no δ: left out
    record = {"seed": 0, "status": "success", "success": True, "tree_success": True, "reason": "",
              "attempts": {"cover": 3}, "checks": [check([0.003, 0.004], [0.0, 0.0]), check([0.0, 0.0], [0.0, 0.0]),
                                                   check([0.01, 0.0], [0.0, 0.0]), check([], None), could_not_tell]}
    summary = summarise([record], "t", True)
    assert summary["median_delta_error_mm"] == 5.0
    assert summary["p95_delta_error_mm"] == 9.5  # errors 5, 0 and 10 mm
    assert summary["delta_within_bound"] == round(2 / 3, 3)  # the 10 mm error exceeds its 6 mm bound
    # Errors 0, 5/6 and 10/6 of their bounds: at 68 % of them, 1.33 bounds (interpolated).
    assert summary["delta_bound_factor"] == round(np.percentile([0.0, 5 / 6, 10 / 6], 68), 2)


def _measured(errors_mm: list[float], bound_mm: float) -> dict:
    checks = [{"relation": "one_way_up", "true_relation": "one_way_up", "delta_m": [error / 1e3, 0.0],
               "true_delta_m": [0.0, 0.0], "delta_bound_m": bound_mm / 1e3, "cannot_tell": None} for error in errors_mm]
    return {"seed": 0, "status": "success", "success": True, "tree_success": True, "reason": "",
            "attempts": {"cover": 1}, "checks": checks}


def test_the_table_warns_when_the_errors_outgrow_the_bound_that_goals_count():
    fair = summarise([_measured([1.0, 2.0, 2.5, 3.0, 4.0], 3.0)], "t", True)
    optimistic = summarise([_measured([4.0, 6.0, 8.0, 9.0, 12.0], 3.0)], "t", True)
    assert fair["delta_bound_factor"] <= 1.0 < OPTIMISTIC_BOUND_FACTOR < optimistic["delta_bound_factor"]
    assert "optimistic" not in table(fair) and "its bound is optimistic here" in table(optimistic)


def test_killed_bench_keeps_every_trial_it_finished(tmp_path):
    process = subprocess.Popen([sys.executable, "-m", "executive", "bench", "trees/tasks/lid_on_pan.yaml",
                                "--trials", "8", "--workers", "2", "--out", str(tmp_path)], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    trials = tmp_path / "trials.jsonl"
    try:
        for _ in range(1200):  # bounded wait for two finished trials
            if trials.exists() and trials.read_text().count("\n") >= 2:
                break
            time.sleep(0.05)
        os.killpg(process.pid, signal.SIGKILL)  # the bench and its workers, without warning
        process.wait(timeout=30)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    records = [json.loads(line) for line in trials.read_text().splitlines()]
    assert len(records) >= 2 and all("success" in r and "seed" in r for r in records)


def _start_bench(tmp_path: Path, task: Path, trials: int) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "executive", "bench", str(task),
                             "--trials", str(trials), "--workers", "1", "--json", "--out", str(tmp_path / "out")],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, preexec_fn=sigint_as_from_a_terminal)


def _finished_trials(tmp_path: Path) -> int:
    trials = tmp_path / "out" / "trials.jsonl"
    return trials.read_text().count("\n") if trials.exists() else 0


def _wait_for(condition, seconds: float = 120.0) -> None:
    for _ in range(int(seconds / 0.05)):  # bounded
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError("timed out")


def _workers(pid: int) -> list[int]:
    """The bench's worker processes (not multiprocessing's resource tracker)."""
    children = [int(child) for child in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    return [child for child in children if b"spawn_main" in Path(f"/proc/{child}/cmdline").read_bytes()]


def _running(pid: int) -> bool:
    stat = Path(f"/proc/{pid}/stat")
    return stat.exists() and stat.read_text().rsplit(")", 1)[1].split()[0] != "Z"  # a zombie has ended


@pytest.mark.parametrize("sent, to_group, code", [(signal.SIGTERM, False, 143), (signal.SIGINT, True, 130)])
def test_interrupted_bench_summarises_the_trials_it_finished(tmp_path, short_lid_task, sent, to_group, code):
    """SIGTERM to the bench (a scheduler), or SIGINT to its process group (Ctrl-C in a terminal)."""
    process = _start_bench(tmp_path, short_lid_task, trials=6)
    try:
        _wait_for(lambda: _finished_trials(tmp_path) >= 1)
        workers = _workers(process.pid)
        if to_group:
            os.killpg(process.pid, sent)
        else:
            os.kill(process.pid, sent)
        out, err = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == code, err
    assert "Traceback" not in err
    summary = json.loads(out.strip().splitlines()[-1])
    assert summary["interrupted"] == sent and summary["requested"] == 6
    assert 1 <= summary["finished"] == summary["trials"] == _finished_trials(tmp_path) < 6
    assert f"interrupted by {sent.name}: {summary['finished']} of 6 trials finished" in out
    bench = json.loads((tmp_path / "out" / "bench.json").read_text())
    assert bench["summary"]["finished"] == summary["finished"]
    assert workers and not any(_running(worker) for worker in workers)  # no worker left running


def test_bench_exits_1_when_a_worker_dies_and_still_runs_the_other_trials(tmp_path):
    # The whole lid task (seconds a trial), so the kill lands while the worker's trial runs.
    process = _start_bench(tmp_path, shipped_tasks()["lid_on_pan"], trials=2)
    try:
        _wait_for(lambda: bool(_workers(process.pid)))
        os.kill(_workers(process.pid)[0], signal.SIGKILL)  # as the out-of-memory killer would
        out, err = process.communicate(timeout=180)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert process.returncode == 1, err
    summary = json.loads(out.strip().splitlines()[-1])
    assert summary["trials"] == 2 and summary["crashes"] == 1
    records = [json.loads(line) for line in (tmp_path / "out" / "trials.jsonl").read_text().splitlines()]
    assert sorted(r["status"] == "crash" for r in records) == [False, True]
    assert "SIGKILL" in next(r["reason"] for r in records if r["status"] == "crash")
