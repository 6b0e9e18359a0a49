"""Where a bench's trials run: local worker processes (``process``, the default) or Ray (``ray``,
a local Ray or a cluster at an address).

A backend maps ``run_trial`` over jobs and yields each record as its trial finishes, in
completion order; the bench sorts them by seed, so what it keeps does not depend on the backend
or on the worker count (each trial's seed is fixed by its index). A trial whose worker dies
(a segfault in native code, the out-of-memory killer) is a ``crash`` record naming how it died;
the other trials go on. Interrupting the caller (KeyboardInterrupt, or executive.runner's
StopSignal) stops every worker before it propagates.

Lifecycle of the process backend: ``workers`` processes, each started with the ``spawn``
method (a fresh interpreter: no simulator state is inherited) and sent one job at a time over
its own pipe; a worker whose process ends while it holds a job is replaced. Every loop waits
on the pipes and the processes' sentinels together, so none can wait forever on a dead worker.
"""

from __future__ import annotations

import signal
from collections.abc import Callable, Iterator, Sequence
from multiprocessing import get_context
from multiprocessing.connection import Connection, wait
from typing import Any

BACKENDS = ("process", "ray")  # the first is the default


class BackendError(Exception):
    """A backend that cannot start (Ray not installed, a cluster address that does not answer)."""


def crash_record(seed: int, reason: str) -> dict:
    """A trial that produced no record of its own: a failure, kept with its reason."""
    return {"seed": seed, "status": "crash", "success": False, "tree_success": False, "reason": reason,
            "where": [], "attempts": {}, "attempt_log": [], "checks": [], "coverage": {}, "tree": []}


def run_trials(backend: str, run: Callable[[Any], dict], jobs: Sequence, workers: int,
               address: str | None = None) -> Iterator[dict]:
    """Each job's record as it finishes. jobs have a ``seed``; run must be importable by name
    (a module-level function) so that spawned processes and Ray workers can find it."""
    if backend == "process":
        return _process_trials(run, jobs, workers)
    if backend == "ray":
        return _ray_trials(run, jobs, workers, address)
    raise BackendError(f"unknown backend {backend!r}; valid: {', '.join(BACKENDS)}")


# --- local processes -------------------------------------------------------------------------

def _serve(run: Callable[[Any], dict], connection: Connection) -> None:
    """A worker's loop: a job in, its record out, until the parent sends None or goes away."""
    while True:
        try:
            job = connection.recv()
        except EOFError:
            return
        if job is None:
            return
        connection.send(run(job))


class _Worker:
    def __init__(self, run: Callable[[Any], dict]) -> None:
        context = get_context("spawn")
        self.connection, child = context.Pipe()
        self.process = context.Process(target=_serve, args=(run, child), daemon=True)
        # Ctrl-C reaches the whole process group and the parent decides what stops: a worker
        # starts with SIGINT blocked (the mask survives exec) and never receives it.
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            self.process.start()
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
        child.close()
        self.job = None

    def give(self, job) -> None:
        """Send the job; a worker that died before it could take it is found by its sentinel,
        and its job recorded as a crash, like one that died running it."""
        self.job = job
        try:
            self.connection.send(job)
        except (BrokenPipeError, ConnectionResetError):
            pass

    def dismiss(self) -> None:
        """Tell an idle worker to end; one already gone needs no telling."""
        try:
            self.connection.send(None)
        except (BrokenPipeError, ConnectionResetError):
            pass

    def stop(self) -> None:
        if self.process.is_alive():
            self.process.terminate()
        self.process.join(timeout=10)
        self.connection.close()


def _process_trials(run: Callable[[Any], dict], jobs: Sequence, workers: int) -> Iterator[dict]:
    pending = list(jobs)[::-1]  # popped from the end: first job first
    pool = [_Worker(run) for _ in range(min(workers, len(pending)))]
    try:
        for worker in pool:
            worker.give(pending.pop())
        while any(worker.job is not None for worker in pool):
            busy = [worker for worker in pool if worker.job is not None]
            ready = wait([w.connection for w in busy] + [w.process.sentinel for w in busy])
            for index, worker in enumerate(pool):
                if worker.job is None or not (worker.connection in ready or worker.process.sentinel in ready):
                    continue
                try:
                    record = worker.connection.recv()
                except (EOFError, OSError):
                    worker.process.join(timeout=10)
                    record = crash_record(worker.job.seed, _died(worker.process.exitcode))
                    worker.stop()
                    worker = pool[index] = _Worker(run)
                worker.job = None
                yield record
                if pending:
                    worker.give(pending.pop())
        for worker in pool:
            worker.dismiss()
    finally:
        # a second Ctrl-C while the workers are stopped would leave some running
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT, signal.SIGTERM})
        try:
            for worker in pool:
                worker.stop()
        finally:
            signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})


def _died(exitcode: int | None) -> str:
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        return f"WorkerDied: the worker process was killed by {name}"
    return f"WorkerDied: the worker process exited with code {exitcode}"


# --- Ray -------------------------------------------------------------------------------------

def _ray_trials(run: Callable[[Any], dict], jobs: Sequence, workers: int,
                address: str | None) -> Iterator[dict]:
    try:
        import ray
    except ImportError:
        raise BackendError("--backend ray needs Ray: pip install 'contact-executive[ray]'") from None
    try:
        if address:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    except (ConnectionError, ValueError, RuntimeError) as error:
        raise BackendError(f"cannot start Ray{f' at {address}' if address else ''}: {error}") from None
    remote = ray.remote(num_cpus=1, max_retries=0)(run)
    seeds = {remote.remote(job): job.seed for job in jobs}
    waiting = list(seeds)
    try:
        while waiting:
            done, waiting = ray.wait(waiting, num_returns=1)
            for ref in done:
                try:
                    yield ray.get(ref)
                except ray.exceptions.RayError as error:  # the worker died; run itself never raises
                    yield crash_record(seeds[ref], f"WorkerDied: {type(error).__name__}: "
                                                   f"{str(error).strip().splitlines()[0]}")
    finally:
        for ref in waiting:
            ray.cancel(ref, force=True)
        ray.shutdown()
