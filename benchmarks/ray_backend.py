"""
The Ray backend of :mod:`benchmarks.run` (``--backend ray``): each run is a Ray task of ``--cpus-per-run``
CPUs that trains it as the local backend does (:meth:`benchmarks.run.Layout.train`: the same
``benchmarks.zoo_train`` subprocess, checkpoints, logs and published curve), on an embedded runtime on this
machine (``ray.init(num_cpus=...)``) or on the nodes of a running cluster (``--address host:port`` or
``auto``); the driver appends the summary rows.

Every node must see the checkout and the results and log folders at the driver's paths (one machine, or a
shared filesystem such as NFS), and run the same Python environment. A run lost with its worker or node, or
whose training process is killed by a signal, is submitted again, up to ``--max-retries`` times: it resumes
from its latest checkpoint, and its summary row counts the retries. On Linux a training process is killed
with the worker that started it, so that a lost worker leaves no process writing the run's files.
"""

import ctypes
import functools
import os
import signal
import sys
from pathlib import Path
from typing import Optional

import ray
from ray.exceptions import LocalRayletDiedError, NodeDiedError, OutOfMemoryError, RayError, RayTaskError, WorkerCrashedError

from benchmarks.checkpoint import latest_checkpoint
from benchmarks.run import REPO, Layout, Run, RunKilled, Runner, raise_interrupt

# What a run lost through no fault of its own raises: its worker or node died, or its process was killed
LOST = (WorkerCrashedError, NodeDiedError, LocalRayletDiedError, OutOfMemoryError, RunKilled)
PR_SET_PDEATHSIG = 1


def cause(error: RayError) -> BaseException:
    """
    :param error: What ``ray.get`` raised for a task
    :return: The exception the task raised, or ``error`` if Ray's own
    """
    return error.cause if isinstance(error, RayTaskError) else error


def is_lost(error: RayError) -> bool:
    """
    :param error: What ``ray.get`` raised for a run's task
    :return: Whether the run was lost with its worker, its node or its killed training process
    """
    return isinstance(cause(error), LOST)


def _die_with(parent: int, libc: ctypes.CDLL) -> None:
    """
    In a child process between fork and exec: have it killed when its parent dies.

    :param parent: The parent's process id (a child whose parent has already died exits)
    :param libc: The C library, loaded before the fork
    """
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    if os.getppid() != parent:
        os._exit(1)


@ray.remote(max_retries=0)
def train_task(layout: Layout, run: Run, retries: int) -> dict[str, object]:
    """
    :param layout: Where the run writes (the same paths on every node)
    :param run: The run
    :param retries: Times it was lost before
    :return: Its summary row
    """
    preexec_fn = functools.partial(_die_with, os.getpid(), ctypes.CDLL(None)) if sys.platform == "linux" else None
    return layout.train(run, retries=retries, preexec_fn=preexec_fn)


class RayRunner(Runner):
    """
    Trains runs as Ray tasks and records their results.

    :param results: Results folder
    :param logs: Folder of the zoo's logs
    :param address: Address of a running Ray cluster, ``host:port`` or ``auto`` (None: an embedded runtime)
    :param num_cpus: CPUs of the embedded runtime (None with ``address``)
    :param cpus_per_run: CPUs each run's task asks for
    :param max_retries: Times a lost run is trained again
    """

    def __init__(
        self,
        results: Path,
        logs: Path,
        address: Optional[str],
        num_cpus: Optional[int],
        cpus_per_run: int = 1,
        max_retries: int = 3,
    ) -> None:
        super().__init__(results, logs)
        self.address = address
        self.num_cpus = num_cpus
        self.cpus_per_run = cpus_per_run
        self.max_retries = max_retries

    def run_all(self, runs: list[Run]) -> int:
        """
        Train the unfinished runs, retrying lost ones; stopping the runner cancels its tasks.

        :param runs: Runs to do (finished ones are skipped)
        :return: Number of failed runs
        """
        todo = self.todo(runs)
        if not todo:
            return 0
        # The workers import benchmarks from the checkout, found at the driver's path
        runtime_env = {"env_vars": {"PYTHONPATH": str(REPO)}}
        if self.address is None:
            ray.init(num_cpus=self.num_cpus, include_dashboard=False, runtime_env=runtime_env)
        else:
            ray.init(address=self.address, runtime_env=runtime_env)
        failures = 0
        tasks: dict[ray.ObjectRef, tuple[Run, int]] = {}

        def submit(run: Run, retries: int) -> None:
            tasks[train_task.options(num_cpus=self.cpus_per_run).remote(self.layout, run, retries)] = (run, retries)

        previous = signal.signal(signal.SIGTERM, raise_interrupt)
        try:
            for run in todo:
                submit(run, 0)
            while tasks:
                # With a timeout, so that Ctrl-C and SIGTERM get through
                ready, _ = ray.wait(list(tasks), num_returns=1, timeout=1.0)
                for ref in ready:
                    run, retries = tasks.pop(ref)
                    try:
                        row = ray.get(ref)
                    except RayError as error:
                        reason = f"{type(cause(error)).__name__}: {cause(error)}"
                        if is_lost(error) and retries < self.max_retries:
                            checkpoint = latest_checkpoint(self.layout.log_folder(run) / "checkpoints")
                            start = (
                                f"its checkpoint at {checkpoint.env_steps} env steps"
                                if checkpoint
                                else "scratch (no checkpoint)"
                            )
                            print(
                                f"{run.title} lost ({reason}): retry {retries + 1} of {self.max_retries} from {start}",
                                flush=True,
                            )
                            submit(run, retries + 1)
                        else:
                            failures += 1
                            print(f"FAILED: {run.title} after {retries} retries ({reason})", flush=True)
                        continue
                    self.record(row)
        finally:
            for ref in tasks:
                ray.cancel(ref, force=True)
            ray.shutdown()
            signal.signal(signal.SIGTERM, previous)
        return failures
