"""The built wheel carries what a run needs (templates, tasks, the viewer's page), and runs a
shipped task from a folder that is not the clone."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheels")
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(ROOT)],
                           capture_output=True, text=True, timeout=600)
    if built.returncode != 0 and "Could not find a version" in built.stderr + built.stdout:
        pytest.skip(f"cannot fetch the build backend (setuptools): {built.stderr.strip()[-200:]}")
    assert built.returncode == 0, built.stderr
    (path,) = out.glob("contact_executive-*.whl")
    return path


def test_the_wheel_holds_the_templates_the_tasks_and_the_viewer(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    assert sorted(n for n in names if n.startswith("trees/ops/")) == \
        sorted(str(p.relative_to(ROOT)) for p in (ROOT / "trees" / "ops").rglob("*.yaml"))
    for folder in ("tasks", "subtrees", "scenes"):
        assert {f"trees/{folder}/{p.name}" for p in (ROOT / "trees" / folder).glob("*.yaml")} <= set(names)
    assert "executive/web/view.html" in names and "trees/schemas/task.schema.json" in names
    assert {f"{package}/py.typed" for package in ("executive", "perception", "skills", "sims", "trees")} <= set(names)


def test_the_installed_wheel_runs_a_shipped_task_from_another_folder(wheel, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    installed = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "-q",
                                "--no-deps", str(wheel)], capture_output=True, text=True, timeout=300)
    assert installed.returncode == 0, installed.stderr
    # The dependencies come from this environment's folders (site-packages, and pin's cmeel prefix):
    # a line in a .pth adds a folder and runs none of its .pth files, so this environment's
    # editable finder for the project stays out and only the wheel's copy can be imported.
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    folders = [entry for entry in sys.path if entry.startswith(sys.prefix) and Path(entry).is_dir()]
    Path(site, "dependencies.pth").write_text("\n".join(folders) + "\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}

    def executive(*args):
        return subprocess.run([str(venv / "bin" / "executive"), *args], cwd=elsewhere, capture_output=True,
                              text=True, timeout=300, env=env)

    where = subprocess.run([str(python), "-c", "import executive, trees; print(executive.__file__, trees.DIRECTORY)"],
                           cwd=elsewhere, capture_output=True, text=True, env=env, check=True).stdout
    assert str(ROOT) not in where and site in where  # the wheel's copy, not the clone's
    ops = executive("ops")
    assert ops.returncode == 0 and len(ops.stdout.strip().splitlines()) == 8, ops.stderr
    run = executive("run", "lid_on_pan", "--seed", "2", "--perception", "oracle", "--out", "run")
    assert run.returncode == 0, run.stderr
    assert "lid_on_pan: tree success" in run.stdout and (elsewhere / "run" / "tree.jsonl").exists()
