"""A skill and a part kind from a Python package of its own (docs/examples/drop_skill): installed
beside contact-executive, `executive skills` lists the skill, a scene file binds it and uses the
part, and bench workers — spawned processes — find both as the parent does."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "docs" / "examples" / "drop_skill"


def test_a_plugin_skill_and_part_are_listed_bound_by_a_scene_and_run_by_bench_workers(tmp_path):
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--target", str(target), str(EXAMPLE)],
                   check=True, timeout=300)
    env = {**os.environ, "PYTHONPATH": str(target)}

    def executive(*args):
        return subprocess.run([sys.executable, "-m", "executive", *args], cwd=tmp_path, capture_output=True,
                              text=True, timeout=600, env=env)
    listed = executive("skills")
    assert listed.returncode == 0 and "drop_onto: carry the held object over a place" in listed.stdout
    without = subprocess.run([sys.executable, "-m", "executive", "validate", str(EXAMPLE / "drop_soap.yaml")],
                             capture_output=True, text=True, timeout=120)
    assert without.returncode == 2 and "unknown library skill 'drop_onto'" in without.stderr  # not installed here
    assert "unknown part 'cup'" in without.stderr
    benched = executive("bench", str(EXAMPLE / "drop_soap.yaml"), "--trials", "2", "--workers", "2",
                        "--out", str(tmp_path / "bench"))
    assert benched.returncode == 0, benched.stderr[-2000:]
    records = [json.loads(line) for line in (tmp_path / "bench" / "trials.jsonl").read_text().splitlines()]
    assert len(records) == 2 and all(record["status"] in ("success", "failure") for record in records)
    assert all(record["checks"] for record in records), "each trial's drop was checked by the camera"
    assert all(record["ground_truth"]["cup_standing"] for record in records), "the package's cup was built, standing"
