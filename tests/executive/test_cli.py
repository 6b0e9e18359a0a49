"""The command line: exit codes, PATH:LINE:COL errors without a traceback, ops, validate."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from trees import shipped_tasks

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


def test_validate_knows_templates_and_subtrees_by_their_format(tmp_path):
    files = sorted(str(p) for p in (ROOT / "trees" / "ops").glob("*.yaml")) + \
        sorted(str(p) for p in (ROOT / "trees" / "subtrees").glob("*.yaml"))
    result = executive("validate", *files)
    assert result.returncode == 0, result.stderr
    assert "ok (operation Op.5 scoop (alg1))" in result.stdout
    assert "ok (subtree place_unless_there: ports object, onto, under, place, plane_z_m;" in result.stdout
    broken = tmp_path / "broken.yaml"
    broken.write_text((ROOT / "trees" / "subtrees" / "place_unless_there.yaml").read_text()
                      .replace("skill: $place", "skill: $plaec"))
    refused = executive("validate", str(broken))
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert "broken.yaml:26:18: no port 'plaec' in this subtree (did you mean 'place'?)" in refused.stderr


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


def test_validate_reports_every_error_of_every_file_it_is_given(tmp_path):
    many = tmp_path / "many.yaml"
    many.write_text("format: contact-executive/task/1\ntask: t\nscene: lid_on_pan\nsuccess: seated\n"
                    "perception: trackd\nsteps:\n"
                    "  - op: coverr\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lid\n"
                    "  - op: cover\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lidd\n")
    unreadable = tmp_path / "nul.yaml"
    unreadable.write_bytes(b"format: contact-executive/task/1\ntask: a\x00b\n")
    result = executive("validate", str(many), "lid_on_pan", str(unreadable))
    assert result.returncode == 2
    places = [line.split(": ", 1)[0] for line in result.stderr.strip().splitlines()]
    assert places == [f"{many}:4:10", f"{many}:5:13", f"{many}:7:9", f"{many}:12:12", f"{unreadable}:2:8",
                      "2 of 3 files have errors"]
    assert "lid_on_pan: ok" in result.stdout and "Traceback" not in result.stderr


def test_validate_stops_at_twenty_errors_a_file_and_says_so(tmp_path):
    step = "  - op: coverr\n    bind: {A: lid, B: pot, C: table}\n    skill: place_lid\n"
    bad = tmp_path / "bad.yaml"
    bad.write_text("format: contact-executive/task/1\ntask: t\nscene: lid_on_pan\nsuccess: lid_seated\n"
                   "steps:\n" + step * 30)
    lines = executive("validate", str(bad)).stderr.strip().splitlines()
    assert len(lines) == 21 and lines[-1].endswith("stopped after 20 errors")


def test_a_shipped_task_runs_by_name_from_any_folder(tmp_path):
    result = executive("validate", "lid_on_pan", cwd=tmp_path)
    assert result.returncode == 0 and "ok (lid_on_pan" in result.stdout
    result = executive("validate", "lid_on_pn", cwd=tmp_path)
    assert result.returncode == 2
    assert "no such file, nor a shipped task (did you mean 'lid_on_pan'?); valid: card_into_envelope" in result.stderr


def test_gui_without_a_display_exits_2_before_anything_runs(tmp_path):
    env = {key: value for key, value in os.environ.items() if key != "DISPLAY"}
    result = subprocess.run([sys.executable, "-m", "executive", "run", "lid_on_pan", "--gui",
                             "--out", str(tmp_path / "run")], cwd=ROOT, capture_output=True, text=True,
                            timeout=60, env=env)
    assert result.returncode == 2 and "no display" in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "run").exists()


def test_a_closed_pipe_ends_quietly_with_141(tmp_path):
    reader = subprocess.Popen([sys.executable, "-m", "executive", "ops"], cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE)
    reader.stdout.close()  # the reader goes away before anything is printed, as `| head -0` would
    _, err = reader.communicate(timeout=60)
    assert reader.returncode == 141 and err == b""


def test_a_runs_log_is_read_viewed_and_exported_where_pybullet_cannot_be_imported(tmp_path, lid_run):
    blocker = tmp_path / "blocked"
    blocker.mkdir()
    for module in ("pybullet", "pinocchio"):
        (blocker / f"{module}.py").write_text(f"raise ImportError('{module} is blocked for this test')\n")
    env = {**os.environ, "PYTHONPATH": str(blocker)}
    log = str(lid_run.log_path)

    def blocked(*args):
        return subprocess.run([sys.executable, "-m", "executive", *args], cwd=tmp_path, capture_output=True,
                              text=True, timeout=120, env=env)
    ran = blocked("run", "lid_on_pan")  # the block bites: running needs the simulator, and says so
    assert ran.returncode == 2 and "the simulator cannot be loaded" in ran.stderr and "Traceback" not in ran.stderr
    inspected = blocked("inspect", log)
    assert inspected.returncode == 0 and "cover_pot" in inspected.stdout, inspected.stderr
    viewed = blocked("view", log, "-o", str(tmp_path / "view.html"))
    assert viewed.returncode == 0 and (tmp_path / "view.html").stat().st_size > 0, viewed.stderr
    exported = blocked("export", log, "--format", "btlog", "-o", str(tmp_path / "tree.btlog"))
    assert exported.returncode == 0 and (tmp_path / "tree.btlog").read_bytes()[:4], exported.stderr


def test_tasks_and_scenes_are_checked_where_pybullet_cannot_be_imported(tmp_path):
    """validate, ops and skills read YAML and the skill library only: no simulator."""
    blocker = tmp_path / "blocked"
    blocker.mkdir()
    (blocker / "pybullet.py").write_text("raise ImportError('pybullet is blocked for this test')\n")
    env = {**os.environ, "PYTHONPATH": str(blocker)}

    def blocked(*args):
        return subprocess.run([sys.executable, "-m", "executive", *args], cwd=tmp_path, capture_output=True,
                              text=True, timeout=120, env=env)
    validated = blocked("validate", *(str(path) for path in shipped_tasks().values()))
    assert validated.returncode == 0 and validated.stdout.count(": ok (") == len(shipped_tasks()), validated.stderr
    assert blocked("ops").stdout.count("Op.") == 8
    skills = blocked("skills", "egg_spatula")
    assert skills.returncode == 0 and "shake_pan" in skills.stdout and "recovery for scoop" in skills.stdout
