"""executive.backends: the same records whatever runs the trials; a dead worker is a crash record."""

import os
import signal
from dataclasses import dataclass
from pathlib import Path

import pytest

from executive.backends import BackendError, run_trials
from executive.bench import TrialJob, run_trial


@dataclass(frozen=True)
class SeedJob:
    seed: int


def square_unless_seed_one(job: SeedJob) -> dict:
    """A trial whose worker process dies on seed 1, as one killed by a segfault would."""
    if job.seed == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return {"seed": job.seed, "value": job.seed ** 2}


def _records(backend: str, workers: int, task: Path, out_dir: Path) -> list[dict]:
    jobs = [TrialJob(str(task), seed, out_dir=str(out_dir)) for seed in (3, 4)]
    return sorted(run_trials(backend, run_trial, jobs, workers), key=lambda r: r["seed"])


def _ray_or_skip():
    try:
        import ray  # noqa: F401
    except ImportError:
        pytest.skip("Ray is not installed (pip install 'contact-executive[ray]')")


def test_records_for_a_seed_are_identical_with_one_worker_two_workers_and_ray(tmp_path, short_lid_task):
    _ray_or_skip()
    task = short_lid_task
    one = _records("process", 1, task, tmp_path / "one")
    two = _records("process", 2, task, tmp_path / "two")
    on_ray = _records("ray", 2, task, tmp_path / "ray")
    assert [r["seed"] for r in one] == [3, 4]
    assert all(r["status"] != "crash" for r in one), [r["reason"] for r in one]
    assert any(r["checks"] for r in one)  # they got as far as looking
    assert one == two == on_ray


@pytest.mark.parametrize("backend", ["process", "ray"])
def test_a_worker_that_dies_is_a_crash_record_and_the_other_trials_go_on(backend):
    if backend == "ray":
        _ray_or_skip()
    records = sorted(run_trials(backend, square_unless_seed_one, [SeedJob(s) for s in range(4)], 2),
                     key=lambda r: r["seed"])
    assert [r["seed"] for r in records] == [0, 1, 2, 3]
    assert [r.get("value") for r in records] == [0, None, 4, 9]
    assert records[1]["status"] == "crash" and not records[1]["success"]
    assert records[1]["reason"].startswith("WorkerDied")
    if backend == "process":
        assert "SIGKILL" in records[1]["reason"]


def test_an_unknown_backend_names_the_valid_ones():
    with pytest.raises(BackendError, match="valid: process, ray"):
        run_trials("threads", square_unless_seed_one, [SeedJob(0)], 1)
