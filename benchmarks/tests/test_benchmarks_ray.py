"""The benchmark runner's Ray backend: a real two-node cluster on this machine, one of its runs lost mid-way."""

import contextlib
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Callable

import psutil
import pytest

# Imported, not skipped: the tests need the cluster extra (pip install -e .[cluster])
from ray.exceptions import NodeDiedError, RayTaskError, TaskCancelledError, WorkerCrashedError

from benchmarks.checkpoint import latest_checkpoint
from benchmarks.ray_backend import is_lost
from benchmarks.run import SUMMARY_COLUMNS, RunKilled, append_summary, read_csv

ROOT = Path(__file__).resolve().parents[2]
RAY = str(Path(sys.executable).with_name("ray"))
# Tiny networks and few gradient steps: the dispatch, not the learning, is under test
TINY = [
    "normalize_obs:False",
    "warmup_episodes:0",
    "policy_kwargs:dict(net_arch=dict(pi=[8],vf=[16]))",
    "embedding_kwargs:dict(n_probes=4)",
    "critic_steps:1",
    "actor_steps:1",
]
# Ray replaces 127.0.0.1 by the machine's outward address; another loopback address keeps the cluster on this machine
HOST = "127.0.0.2"
BUDGET, EVAL_FREQ = 20_000, 2000
# Ray 2.61 on requires token authentication on every cluster: one token for this test's nodes and runner
ENV = {**os.environ, "RAY_USAGE_STATS_ENABLED": "0", "RAY_AUTH_MODE": "token", "RAY_AUTH_TOKEN": secrets.token_hex(32)}


def wait_for(done: Callable[[], bool], timeout: float, what: str) -> None:
    """Poll ``done()`` until it holds; fail after ``timeout`` seconds."""
    deadline = time.time() + timeout
    while not done():
        assert time.time() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind((HOST, 0))
        return probe.getsockname()[1]


def start_node(temp_dir: Path, name: str, *args: str) -> subprocess.Popen:
    """
    Start a Ray node in a session of its own and wait until it is up (``ray start --block`` stops it on SIGTERM).

    :param temp_dir: Folder of the cluster's state: the node's goes to its subfolder ``name``
    :param name: The node's name
    :param args: More ``ray start`` arguments
    :return: The ``ray start`` process
    """
    log = temp_dir / f"{name}.out"
    command = [RAY, "start", f"--node-ip-address={HOST}", "--num-cpus=1", f"--temp-dir={temp_dir / name}", "--block", *args]
    command += ["--object-store-memory=100000000", "--disable-usage-stats"]
    with open(log, "w") as output:
        node = subprocess.Popen(command, stdout=output, stderr=subprocess.STDOUT, env=ENV, start_new_session=True)
    wait_for(lambda: "Ray runtime started" in log.read_text() or node.poll() is not None, 90, f"the {name} node")
    assert node.poll() is None, log.read_text()
    return node


def stop_node(node: subprocess.Popen) -> None:
    """Stop a node started by :func:`start_node`, then whatever is left of its session (its workers)."""
    node.terminate()
    with contextlib.suppress(subprocess.TimeoutExpired):
        node.wait(timeout=30)
    with contextlib.suppress(ProcessLookupError):
        os.killpg(node.pid, signal.SIGKILL)
    node.wait(timeout=30)


@pytest.fixture
def cluster() -> Iterator[str]:
    """:return: The address of a head node and one worker node, one CPU each, on this machine"""
    # Short: Ray's socket paths must fit in 107 characters
    temp_dir = Path(tempfile.mkdtemp(prefix="ray", dir="/tmp"))
    address = f"{HOST}:{free_port()}"
    nodes = []
    try:
        nodes.append(
            start_node(temp_dir, "head", "--head", f"--port={address.rsplit(':', 1)[1]}", "--include-dashboard=false")
        )
        nodes.append(start_node(temp_dir, "worker", f"--address={address}"))
        yield address
    finally:
        for node in reversed(nodes):
            stop_node(node)
        shutil.rmtree(temp_dir, ignore_errors=True)


def training_process(log_folder: Path) -> psutil.Process:
    """:return: The zoo_train process of the run logging to ``log_folder``"""
    for process in psutil.process_iter(["cmdline"]):
        cmdline = process.info["cmdline"] or []
        if "benchmarks.zoo_train" in cmdline and str(log_folder) in cmdline:
            return process
    raise AssertionError(f"no training process logs to {log_folder}")


@pytest.mark.xdist_group("ray_cluster")
def test_run_lost_with_its_worker_is_retried_from_its_checkpoint(tmp_path, cluster):
    command = [
        sys.executable, "-m", "benchmarks.run", "--suite", "pendulum-pcvf", "--algos", "pcac", "--seeds", "0", "1",
        "--timesteps", str(BUDGET), "--eval-freq", str(EVAL_FREQ), "--eval-episodes", "2", "--checkpoint-interval", "0",
        "--results", str(tmp_path / "results"), "--logs", str(tmp_path / "logs"),
        "--backend", "ray", "--address", cluster, "--params", *TINY,
    ]  # fmt: skip
    log_folder = tmp_path / "logs" / "Pendulum-v1" / "pcac" / "seed0"
    with open(tmp_path / "runner.out", "w") as output:
        runner = subprocess.Popen(command, cwd=ROOT, stdout=output, stderr=subprocess.STDOUT, env=ENV, start_new_session=True)
    try:
        wait_for(
            lambda: latest_checkpoint(log_folder / "checkpoints") is not None or runner.poll() is not None, 120, "a checkpoint"
        )
        assert runner.poll() is None, (tmp_path / "runner.out").read_text()
        # The Ray worker running seed 0 dies; its training process goes with it
        trainer = training_process(log_folder)
        worker = trainer.parent()
        assert worker is not None and worker.name().startswith("ray::")
        worker.kill()
        trainer.wait(timeout=30)
        checkpoint = latest_checkpoint(log_folder / "checkpoints")
        assert checkpoint is not None and 0 < checkpoint.env_steps < BUDGET
        runner.wait(timeout=150)
    finally:
        if runner.poll() is None:
            os.killpg(runner.pid, signal.SIGKILL)
            runner.wait(timeout=30)
    out = (tmp_path / "runner.out").read_text()
    assert runner.returncode == 0, out
    assert "pcac seed 0 on Pendulum-v1 lost (WorkerCrashedError: " in out
    assert f"retry 1 of 3 from its checkpoint at {checkpoint.env_steps} env steps" in out

    summary = read_csv(tmp_path / "results" / "summary.csv")
    assert list(summary[0]) == SUMMARY_COLUMNS
    rows = {int(row["seed"]): row for row in summary}
    assert sorted(rows) == [0, 1] and all(int(row["env_steps"]) == BUDGET for row in summary)
    assert int(rows[0]["retries"]) >= 1 and rows[1]["retries"] == "0"
    # Seed 0 continued from its checkpoint: the schedule once over, its training time going on from the checkpoint's
    curve = read_csv(tmp_path / "results" / "Pendulum-v1" / "pcac" / "seed0.csv")
    assert [int(row["env_steps"]) for row in curve] == list(range(0, BUDGET + 1, EVAL_FREQ))
    walls = [float(row["wall_s"]) for row in curve]
    assert walls == sorted(walls)
    assert walls[checkpoint.env_steps // EVAL_FREQ] == pytest.approx(checkpoint.wall_s, abs=0.01)
    assert "Loading pretrained agent" in (log_folder / "train.log").read_text()
    assert not (log_folder / "checkpoints").exists()
    assert [int(row["env_steps"]) for row in read_csv(tmp_path / "results" / "Pendulum-v1" / "pcac" / "seed1.csv")] == list(
        range(0, BUDGET + 1, EVAL_FREQ)
    )


def test_lost_runs_are_told_from_failed_ones():
    def task_error(cause: Exception) -> RayTaskError:
        return RayTaskError("train_task", "Traceback", cause, proctitle="ray::train_task", pid=1, ip=HOST)

    for error in (WorkerCrashedError(), NodeDiedError("node died"), task_error(RunKilled("exited with -9"))):
        assert is_lost(error)
    # What ray.get raises: the task's error, also an instance of its cause's class
    assert is_lost(task_error(RunKilled("exited with -9")).as_instanceof_cause())
    for error in (
        task_error(RuntimeError("exited with 1")),
        task_error(RuntimeError("stopped at 200 env steps")),
        TaskCancelledError(),
    ):
        assert not is_lost(error)


def test_summary_rows_from_before_the_retries_column_get_zero(tmp_path):
    path = tmp_path / "summary.csv"
    old_columns = [column for column in SUMMARY_COLUMNS if column != "retries"]
    path.write_text(",".join(old_columns) + "\nPendulum-v1,td3,0,20000,1.5,-150.0,80.0,10,2026-01-01\n")
    append_summary(path, dict(env="Pendulum-v1", algo="td3", seed=1, env_steps=20000, wall_s=1.5, eval_mean=-150.0,
                              eval_std=80.0, eval_episodes=10, date="2026-01-02", retries=2))  # fmt: skip
    rows = read_csv(path)
    assert list(rows[0]) == SUMMARY_COLUMNS and [row["retries"] for row in rows] == ["0", "2"]
