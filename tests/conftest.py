"""Fixtures shared across the test packages."""

from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

import py_trees
import pytest

from executive.loader import load_task, read_scene
from executive.runner import RunOptions, run_task
from executive.worlds import build_world

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def short_lid_task(tmp_path) -> Path:
    """lid_on_pan cut to 600 ticks: long enough to place the lid and check once."""
    text = (ROOT / "trees" / "tasks" / "lid_on_pan.yaml").read_text().replace("max_ticks: 12000", "max_ticks: 600")
    path = tmp_path / "short_lid_on_pan.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="session")
def lid_run(tmp_path_factory):
    """One real run, with its log and check pictures: lid_on_pan, seed 2 (the pot 1 cm off its
    nominal place, so the first aim misses and the second seats it), rendered regions."""
    py_trees.blackboard.Blackboard.clear()
    out = tmp_path_factory.mktemp("lid_run")
    task = replace(load_task(ROOT / "trees" / "tasks" / "lid_on_pan.yaml"), perception="oracle")
    return run_task(task, RunOptions(seed=2, out_dir=out))


@pytest.fixture(scope="session")
def scene_world():
    """scene_world(NAME, SEED, fixed_draws=None): a context giving the shipped scene (or scene
    file) built for the seed, as (world, evaluation); the simulator closed after."""
    @contextmanager
    def built(name, seed, fixed_draws=None):
        world, evaluation, _ = build_world(read_scene(name), seed, fixed_draws)
        try:
            yield world, evaluation
        finally:
            evaluation.close()
    return built
