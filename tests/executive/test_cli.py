"""The command line: exit codes, PATH:LINE:COL errors without a traceback, ops, validate."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def executive(*args, cwd=ROOT, timeout=120):
    return subprocess.run([sys.executable, "-m", "executive", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout)


def test_ops_lists_the_eight_operations():
    result = executive("ops")
    assert result.returncode == 0
    lines = result.stdout.strip().splitlines()
    assert [line.split()[0] for line in lines] == [f"Op.{n}" for n in range(1, 9)]
    assert "pybullet build time" not in result.stdout + result.stderr


def test_validate_accepts_every_shipped_task():
    tasks = sorted(str(p) for p in (ROOT / "trees" / "tasks").glob("*.yaml"))
    result = executive("validate", *tasks)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count(": ok (") == len(tasks)


@pytest.mark.parametrize("command", ["validate", "run"])
def test_malformed_task_exits_2_with_its_place_and_no_traceback(tmp_path, command):
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: contact-executive/task/1\ntask: t\nscene: egg_spatula\n"
                   "success: egg_on_dish\nsteps:\n  - op: scoop\n    bind: {A: spatula, B: egg, C: pan}\n"
                   "    skill: scop\n")
    result = executive(command, str(bad))
    assert result.returncode == 2
    assert result.stderr.strip() == (f"{bad}:8:12: unknown skill 'scop' (did you mean 'scoop'?); valid: "
                                     "lift, place_on_dish, scoop, shake_pan, withdraw")
    assert "Traceback" not in result.stderr and result.stdout == ""


def test_missing_task_file_exits_2(tmp_path):
    result = executive("run", str(tmp_path / "nope.yaml"))
    assert result.returncode == 2 and "nope.yaml:1:1: no such file" in result.stderr


def test_inspect_of_something_that_is_not_a_log_exits_2(tmp_path):
    junk = tmp_path / "junk.jsonl"
    junk.write_text('{"hello": 1}\n')
    result = executive("inspect", str(junk))
    assert result.returncode == 2 and "not a tree status log" in result.stderr
    assert "Traceback" not in result.stderr


def test_inspect_of_a_folder_exits_2(tmp_path):
    result = executive("inspect", str(tmp_path))
    assert result.returncode == 2 and "cannot read the log" in result.stderr
    assert "Traceback" not in result.stderr


def test_unwritable_output_folder_exits_2(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = executive("run", "trees/tasks/lid_on_pan.yaml", "--out", str(blocker / "run"))
    assert result.returncode == 2 and "Traceback" not in result.stderr
