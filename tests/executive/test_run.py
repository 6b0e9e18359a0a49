"""Runs end to end in a scene: the log a run writes, what inspect shows of it, and what a killed
run leaves behind."""

import json
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import py_trees
import pytest

from executive.inspection import render
from executive.loader import load_task
from executive.runner import RunOptions, run_task
from tests.executive.subprocesses import sigint_as_from_a_terminal
from trees import shipped_tasks

ROOT = Path(__file__).resolve().parents[2]


def test_run_corrects_the_lid_from_the_camera_and_seats_it(lid_run):
    assert lid_run.status == "success"
    assert lid_run.success_ground_truth
    attempts = [a for a in lid_run.attempts if a["step"] == "cover_pot"]
    assert len(attempts) >= 2  # the pot is off its nominal place: the first aim misses
    first, last = attempts[0], attempts[-1]
    assert first["outcome"] == "retry" and last["outcome"] == "goal reached"
    assert first["theta_next"] != first["theta"]


def test_log_has_a_header_a_line_per_tick_and_an_outcome(lid_run):
    lines = [json.loads(line) for line in lid_run.log_path.read_text().splitlines()]
    assert lines[0]["type"] == "header" and lines[0]["tree"][0]["id"] == "n0"
    ticks = [line for line in lines if line["type"] == "tick"]
    assert [t["tick"] for t in ticks] == list(range(1, lid_run.ticks + 1))
    assert lines[-1]["type"] == "outcome" and lines[-1]["ground_truth"]["task_success"] is True
    checks = [e for t in ticks for e in t["events"] if e["event"] == "check"]
    assert all("ground_truth" in check for check in checks)
    assert all(Path(check["frame"]).exists() for check in checks)
    assert "ground_truth" not in json.dumps(ticks[0]["blackboard"])


def test_checks_log_the_delta_of_the_rendered_regions_as_ground_truth(lid_run):
    """Rendered regions are what the oracle eye checks on, so there the two δ agree exactly."""
    checks = [c for c in lid_run.checks if c["step"] == "cover_pot"]
    assert checks and all(c["regions"] == "oracle" for c in checks)
    for check in checks:
        assert check["ground_truth"]["delta_m"] == pytest.approx(check["delta_m"], abs=1e-9)
    assert any(abs(v) > 0.005 for c in checks for v in c["ground_truth"]["delta_m"])  # the first miss


def test_inspect_draws_the_tree_and_every_attempt(lid_run):
    text = render(lid_run.log_path)
    assert "cover_pot (Op.1 cover, alg1)" in text and "[✓]" in text
    attempt_rows = [line for line in text.splitlines() if line.startswith("cover_pot ")]
    assert len(attempt_rows) == len([a for a in lid_run.attempts if a["step"] == "cover_pot"])
    assert "outcome: success" in text


def test_inspect_at_an_early_tick_shows_the_tree_running(lid_run):
    assert "[*]" in render(lid_run.log_path, tick=5)


@pytest.mark.parametrize("sent", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
def test_killed_run_leaves_valid_json_lines(tmp_path, sent):
    log = tmp_path / "tree.jsonl"
    process = subprocess.Popen([sys.executable, "-m", "executive", "run", "trees/tasks/serve_egg.yaml",
                                "--out", str(tmp_path)], cwd=ROOT, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, preexec_fn=sigint_as_from_a_terminal)
    try:
        for _ in range(600):  # wait (bounded) until the run is well under way
            if log.exists() and log.read_text().count("\n") > 150:
                break
            time.sleep(0.05)
        process.send_signal(sent)
        process.wait(timeout=60)
    finally:
        process.kill()
    lines = log.read_text().splitlines()
    records = [json.loads(line) for line in lines]  # every line is complete JSON
    assert records[0]["type"] == "header" and len(records) > 150
    if sent != signal.SIGKILL:  # stopped, not killed: 130 / 143, and an outcome line naming the signal
        assert process.returncode == 128 + sent
        outcome = records[-1]
        assert outcome["type"] == "outcome" and outcome["status"] == "interrupted"
        assert outcome["reason"] == f"stopped by {signal.Signals(sent).name}"
        assert outcome["ticks"] == records[-2]["tick"]  # the ticks logged, not one more
    else:
        assert records[-1]["type"] == "tick"
        assert "run was cut off" in render(log)


def test_tracked_regions_carry_the_folder_task_to_the_goal(tmp_path):
    """The default perception, tracked: the file and folder followed by the particle filter
    from frames after t = 0. On seed 0 the first bend leaves the file under the folder, the
    camera says so, Alg. 2 lifts the bend and the file goes in; every check agrees with the
    segmentation."""
    task = load_task(ROOT / "trees" / "tasks" / "file_into_folder.yaml")
    assert task.perception == "tracked"
    py_trees.blackboard.Blackboard.clear()
    result = run_task(task, RunOptions(seed=0, out_dir=tmp_path / "run"))
    header = json.loads(result.log_path.read_text().splitlines()[0])
    assert header["regions"] == "tracked"
    assert result.status == "success" and result.success_ground_truth
    assert [check["relation"] for check in result.checks] == ["one_way_down", "mutual"]
    assert all(check["relation"] == check["ground_truth"]["relation"] for check in result.checks)


def test_an_open_loop_run_carries_on_past_a_miss_and_vouches_for_nothing(tmp_path):
    """The paper's baseline: on seed 0 the first bend leaves the file under the folder; open
    loop, the check sees it, logs it, and the run goes on — to `unverified`, not success."""
    py_trees.blackboard.Blackboard.clear()
    result = run_task(load_task("file_into_folder"), RunOptions(seed=0, out_dir=tmp_path / "run", open_loop=True,
                                                                save_frames=False))
    assert result.status == "unverified" and not result.success_ground_truth
    assert [(c["relation"], c["goal_met"]) for c in result.checks] == [("one_way_down", False)]
    assert [a["outcome"] for a in result.attempts] == ["carried on (open loop)"]
    header = json.loads(result.log_path.read_text().splitlines()[0])
    assert header["open_loop"] is True and header["recovery"] is False


def test_inspect_at_a_tick_lists_only_the_attempts_made_by_then(lid_run):
    first_attempt_ends = next(line["tick"] for line in map(json.loads, lid_run.log_path.read_text().splitlines())
                              if line["type"] == "tick" and any(e["event"] == "attempt" for e in line["events"]))
    def rows(text):
        return [line for line in text.splitlines() if line.startswith("cover_pot ")]
    assert rows(render(lid_run.log_path, tick=first_attempt_ends - 1)) == []
    assert len(rows(render(lid_run.log_path, tick=first_attempt_ends))) == 1
    assert len(rows(render(lid_run.log_path))) == len(lid_run.attempts)


def test_log_keeps_a_missed_checks_failure_and_then_its_reset(lid_run):
    lines = [json.loads(line) for line in lid_run.log_path.read_text().splitlines()]
    check_id = next(n["id"] for n in lines[0]["tree"] if n["type"] == "HierarchyCheck")
    retry = next(line for line in lines if line["type"] == "tick"
                 and any(e["event"] == "attempt" and e["outcome"] == "retry" for e in line["events"]))
    assert [status for node_id, status, _ in retry["nodes"] if node_id == check_id] == ["FAILURE", "INVALID"]
    assert lid_run.coverage[check_id] == [True, True, True]  # ran, succeeded (2nd attempt), failed (1st)


@pytest.mark.parametrize("name", sorted(shipped_tasks()))
def test_every_shipped_task_decides_without_reading_the_simulators_state(tmp_path, name):
    """run_task seals the station over every tick and perception step: a read of a pose, a
    contact, a render of one object alone or the segmentation raises GroundTruthRead there.
    The first 700 ticks of each shipped task take its first attempts and checks."""
    py_trees.blackboard.Blackboard.clear()
    task = replace(load_task(shipped_tasks()[name]), max_ticks=700)
    result = run_task(task, RunOptions(seed=7, out_dir=tmp_path / name, save_frames=False))
    assert result.status in ("tick_limit", "success", "failure")
    assert result.checks, "no check ran: the test would prove nothing"


def test_an_exception_inside_a_run_ends_it_as_an_error_outcome_with_its_message(tmp_path, monkeypatch):
    from sims.world import PyBulletWorld

    def broken(self, name, theta=None):
        raise RuntimeError("the hand's driver stopped answering")
    monkeypatch.setattr(PyBulletWorld, "skill", broken)
    py_trees.blackboard.Blackboard.clear()
    result = run_task(load_task(ROOT / "trees" / "tasks" / "lid_on_pan.yaml"),
                      RunOptions(seed=2, out_dir=tmp_path / "run", save_frames=False))
    assert result.status == "error" and result.reason == "RuntimeError: the hand's driver stopped answering"
    lines = [json.loads(line) for line in result.log_path.read_text().splitlines()]
    assert lines[-1]["type"] == "outcome" and lines[-1]["status"] == "error"
    assert lines[-1]["ticks"] == len([line for line in lines if line["type"] == "tick"])
