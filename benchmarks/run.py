"""
Resumable benchmark runner: each (env, algorithm, seed) of a named run set (:mod:`benchmarks.suites`)
trains in its own subprocess through the zoo front end (:mod:`benchmarks.zoo_train`), evaluated
deterministically on a fixed schedule in env steps (at step 0, every ``budget // --n-evals`` steps,
at the end) on full-length episodes::

    python -m benchmarks.run --suite pendulum-baselines --seeds 0 1 2 3 4
    python -m benchmarks.run --suite pendulum-pcvf --algos pcac nstep_pcac --timesteps 200000
    python -m benchmarks.run --suite halfcheetah --algos td3 ppo --max-wall 3600

Each run writes its learning curve to ``<results>/<env>/<label>/seed<k>.csv`` (``env_steps, wall_s,
eval_mean, eval_std, eval_episodes, actors_mean, cpu_s``; times are the training process's own,
evaluations excluded) and, once finished, one row to ``<results>/summary.csv`` (``env, algo, seed,
env_steps, wall_s, eval_mean, eval_std, eval_episodes, date, retries``: the final evaluation).

Finished runs (a summary row that reached the budget, or the training-time limit) are skipped. A
run checkpoints itself at evaluations, at most once per ``--checkpoint-interval`` seconds of training
(:mod:`benchmarks.checkpoint`, in ``<logs>/<env>/<label>/seed<k>/checkpoints/``): stopped mid-way, it
resumes from its latest checkpoint the next time (the rest of its zoo logs wiped), or from scratch
when it has none. Results are written only when a run finishes, each file replaced atomically; its
checkpoints are then deleted. Stopping the runner (Ctrl-C, SIGTERM) stops its training processes.

Each training process runs ``--threads`` torch threads (default 1, what the committed runs used, but for 1.2M
of the 3M steps of HalfCheetah ``nstep_pcac`` seed 2; :mod:`benchmarks.threads` measures what more buy).

``--backend ray`` dispatches the runs through Ray (:mod:`benchmarks.ray_backend`): an embedded runtime on
this machine, or the cluster at ``--address``. The summary's ``retries`` column counts the times a run lost
with its Ray worker or node was trained again from its last checkpoint (0 for the local backend and for rows
written before the column existed).
"""

import argparse
import csv
import datetime
import fcntl
import io
import os
import shutil
import signal
import statistics
import subprocess
import sys
import threading
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor, as_completed
from contextlib import contextmanager, nullcontext
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

from benchmarks.checkpoint import CHECKPOINT_INTERVAL_S, latest_checkpoint
from benchmarks.suites import PCVF_KEYS, SUITES, Spec

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results"
LOGS = REPO / "logs" / "benchmarks"
SUMMARY_COLUMNS = ["env", "algo", "seed", "env_steps", "wall_s", "eval_mean", "eval_std", "eval_episodes", "date", "retries"]
MAX_WORKERS = 2


@dataclass(frozen=True)
class Run:
    """
    :param spec: What to train
    :param seed: Seed
    :param budget: Env steps
    :param eval_freq: Evaluation period in env steps
    :param eval_episodes: Deterministic episodes per evaluation
    :param max_wall_s: Training-time limit in seconds (None: none)
    :param extra_params: Hyperparameters added to the spec's (``name:value`` strings)
    :param checkpoint_interval_s: Least training time between two checkpoints, in seconds
    :param threads: Torch threads of the training process (its speed, not what it trains: a run stopped at one
        thread count resumes at another)
    """

    spec: Spec
    seed: int
    budget: int
    eval_freq: int
    eval_episodes: int
    max_wall_s: Optional[float] = None
    extra_params: tuple[str, ...] = ()
    checkpoint_interval_s: float = CHECKPOINT_INTERVAL_S
    threads: int = 1

    @property
    def title(self) -> str:
        """:return: How messages name the run"""
        return f"{self.spec.name} seed {self.seed} on {self.spec.env}"

    def command(self, curve: Path, log_folder: Path) -> list[str]:
        """
        :param curve: Learning-curve CSV the training process writes
        :param log_folder: The zoo's log folder (its ``checkpoints`` subfolder: the run's checkpoints)
        :return: The training command
        """
        command = [sys.executable, "-m", "benchmarks.zoo_train", "--curve", str(curve)]
        command += ["--checkpoints", str(log_folder / "checkpoints"), "--checkpoint-interval", str(self.checkpoint_interval_s)]
        if self.max_wall_s is not None:
            command += ["--max-wall", str(self.max_wall_s)]
        command += [
            "--algo", self.spec.key, "--env", self.spec.env, "-n", str(self.budget), "--seed", str(self.seed),
            "--eval-freq", str(self.eval_freq), "--eval-episodes", str(self.eval_episodes),
            "-f", str(log_folder), "--num-threads", str(self.threads),
        ]  # fmt: skip
        if self.spec.conf is not None:
            command += ["-conf", self.spec.conf]
        params = [f"{name}:{value}" for name, value in self.spec.params.items()] + list(self.extra_params)
        return command + (["-params", *params] if params else [])

    def is_done(self, rows: list[dict[str, str]]) -> bool:
        """
        :param rows: Rows of ``summary.csv``
        :return: Whether a row of this run reached the budget (or the training-time limit)
        """
        for row in rows:
            if (row["env"], row["algo"], int(row["seed"])) == (self.spec.env, self.spec.name, self.seed):
                if int(row["env_steps"]) >= self.budget:
                    return True
                if self.max_wall_s is not None and float(row["wall_s"]) >= 0.99 * self.max_wall_s:
                    return True
        return False


def without_threads(command: str) -> list[str]:
    """
    :param command: A training command, joined by spaces
    :return: Its words without the thread count, what a checkpoint's command must match to resume from it
    """
    words = command.split()
    at = words.index("--num-threads")
    return words[:at] + words[at + 2 :]


def read_csv(path: Path) -> list[dict[str, str]]:
    """
    :param path: A CSV file
    :return: Its rows (none if the file does not exist)
    """
    if not path.exists():
        return []
    with open(path, newline="") as file:
        return list(csv.DictReader(file))


def write_atomically(path: Path, text: str) -> None:
    """
    Replace ``path`` by ``text`` in one step (a stopped writer leaves the old file or the new one).

    :param path: Destination
    :param text: Content
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def append_summary(path: Path, row: dict[str, object]) -> None:
    """
    Add one row to ``summary.csv``, rewriting it atomically, under a lock so that runners started in
    parallel (one per shell) keep each other's rows.

    :param path: The summary file
    :param row: The row (``SUMMARY_COLUMNS``; rows without ``retries`` get 0, as the file's older rows do)
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_name(path.name + ".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=SUMMARY_COLUMNS, restval=0, lineterminator="\n")
        writer.writeheader()
        writer.writerows([*read_csv(path), row])
        write_atomically(path, buffer.getvalue())


def matched_wall(spec: Spec, rows: list[dict[str, str]]) -> Optional[float]:
    """
    :param spec: A ``match_wall`` spec
    :param rows: Rows of ``summary.csv``
    :return: The median training time of the finished ``match_wall`` runs of its suite on its env, so that every
        baseline seed trains as long as the first one did; before there is one, that of the suite's finished PCVF runs
        on its env (a baseline at a fixed budget is neither); or None. Only the suite's own seeds count: a label's
        rows from other seeds (development runs under the same key) ran under other conditions.
    """
    suite = next(specs for specs in SUITES.values() if spec in specs)
    walls: dict[bool, list[float]] = {True: [], False: []}
    for other in suite:
        if other.env == spec.env and (other.match_wall or other.key in PCVF_KEYS):
            seeds = {str(seed) for seed in other.seed_range}
            walls[other.match_wall] += [
                float(row["wall_s"])
                for row in rows
                if row["env"] == spec.env and row["algo"] == other.name and row["seed"] in seeds
            ]
    matched = walls[True] or walls[False]
    return statistics.median(matched) if matched else None


class RunKilled(RuntimeError):
    """A run's training process was killed by a signal (a stopped runner, the OOM killer, a lost machine)."""


class Processes:
    """The training processes running, so that a stopped runner stops them."""

    def __init__(self) -> None:
        self._running: set[subprocess.Popen] = set()
        self._lock = threading.Lock()

    @contextmanager
    def running(self, process: subprocess.Popen) -> Iterator[None]:
        """
        :param process: A training process, tracked while the block runs
        """
        with self._lock:
            self._running.add(process)
        try:
            yield
        finally:
            with self._lock:
                self._running.discard(process)

    def terminate(self) -> None:
        """Send SIGTERM to the tracked processes."""
        with self._lock:
            for process in self._running:
                process.terminate()


@dataclass(frozen=True)
class Layout:
    """
    Where runs write, whichever backend trains them (the same paths on every machine that does).

    :param results: Results folder
    :param logs: Folder of the zoo's logs
    """

    results: Path
    logs: Path

    @property
    def summary(self) -> Path:
        """:return: The summary of the finished runs"""
        return self.results / "summary.csv"

    def curve_path(self, run: Run) -> Path:
        """:return: The committed learning curve of ``run``"""
        return self.results / run.spec.env / run.spec.name / f"seed{run.seed}.csv"

    def log_folder(self, run: Run) -> Path:
        """:return: The zoo's log folder of ``run`` (its training log and curve while it trains)"""
        return self.logs / run.spec.env / run.spec.name / f"seed{run.seed}"

    def train(
        self,
        run: Run,
        retries: int = 0,
        processes: Optional[Processes] = None,
        preexec_fn: Optional[Callable[[], None]] = None,
    ) -> dict[str, object]:
        """
        Train one run in a subprocess, from its latest checkpoint or from scratch, and publish its curve.

        :param run: The run
        :param retries: Times the run was lost before (its summary row's ``retries``)
        :param processes: Where the training process is tracked while it runs (None: nowhere)
        :param preexec_fn: Called in the training process before it starts (None: nothing)
        :return: Its summary row
        """
        log_folder = self.log_folder(run)
        checkpoints = log_folder / "checkpoints"
        curve = log_folder / "curve.csv"
        command = run.command(curve, log_folder)
        # The checkpoints' run: the same training command (budget, schedule, hyperparameters), interpreter and threads aside
        command_file = checkpoints / "command.txt"
        checkpoint = latest_checkpoint(checkpoints)
        resumed = (
            checkpoint is not None
            and curve.exists()
            and command_file.exists()
            and without_threads(command_file.read_text()) == without_threads(" ".join(command[1:]))
        )
        kept = {checkpoints, curve, log_folder / "train.log"} if resumed else set()
        for path in log_folder.glob("*"):
            if path in kept:
                continue
            if path.is_dir():
                shutil.rmtree(path)
            else:
                path.unlink()
        checkpoints.mkdir(parents=True, exist_ok=True)
        command_file.write_text(" ".join(command[1:]))
        if resumed:
            print(f"{run.title}: resuming at {checkpoint.env_steps} env steps", flush=True)
        env = {**os.environ, "OMP_NUM_THREADS": str(run.threads), "MKL_NUM_THREADS": str(run.threads)}
        with open(log_folder / "train.log", "a" if resumed else "w") as log:
            process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, cwd=REPO, env=env, preexec_fn=preexec_fn)
            with processes.running(process) if processes is not None else nullcontext():
                returncode = process.wait()
        if returncode != 0:
            error = RunKilled if returncode < 0 else RuntimeError
            raise error(f"{run.title} exited with {returncode}; see {log.name}")
        final = read_csv(curve)[-1]
        # The zoo saves and exits cleanly on Ctrl-C: such a run is not finished
        if not run.is_done([dict(final, env=run.spec.env, algo=run.spec.name, seed=str(run.seed))]):
            raise RuntimeError(f"{run.title} stopped at {final['env_steps']} env steps")
        write_atomically(self.curve_path(run), curve.read_text())
        shutil.rmtree(checkpoints, ignore_errors=True)
        return dict(
            env=run.spec.env,
            algo=run.spec.name,
            seed=run.seed,
            **{column: final[column] for column in ("env_steps", "wall_s", "eval_mean", "eval_std", "eval_episodes")},
            date=datetime.date.today().isoformat(),
            retries=retries,
        )


class Runner:
    """
    Trains runs in subprocesses of this process, at most ``workers`` at a time, and records their results.

    :param results: Results folder
    :param logs: Folder of the zoo's logs
    :param workers: Parallel training processes (1 or 2)
    """

    def __init__(self, results: Path, logs: Path, workers: int = 1) -> None:
        if not 1 <= workers <= MAX_WORKERS:
            raise ValueError(f"workers must be in [1, {MAX_WORKERS}], got {workers}")
        self.layout = Layout(results, logs)
        self.workers = workers
        self.summary = self.layout.summary
        self._processes = Processes()

    def train(self, run: Run) -> dict[str, object]:
        """
        Train one run (:meth:`Layout.train`), its process stopped with the runner's.

        :param run: The run
        :return: Its summary row
        """
        return self.layout.train(run, processes=self._processes)

    def todo(self, runs: list[Run]) -> list[Run]:
        """
        :param runs: Runs asked for
        :return: Those not finished yet (printing how many are)
        """
        done = read_csv(self.summary)
        todo = [run for run in runs if not run.is_done(done)]
        print(f"{len(runs) - len(todo)} of {len(runs)} runs already finished, {len(todo)} to train", flush=True)
        return todo

    def record(self, row: dict[str, object]) -> None:
        """
        Add a finished run's row to the summary and print it.

        :param row: The row (:meth:`Layout.train`)
        """
        append_summary(self.summary, row)
        print(", ".join(f"{name}={value}" for name, value in row.items()), flush=True)

    def run_all(self, runs: list[Run]) -> int:
        """
        Train the unfinished runs; stopping the runner stops its training processes.

        :param runs: Runs to do (finished ones are skipped)
        :return: Number of failed runs
        """
        todo = self.todo(runs)
        failures = 0
        previous = signal.signal(signal.SIGTERM, raise_interrupt)
        executor = ThreadPoolExecutor(self.workers)
        try:
            futures = {executor.submit(self.train, run): run for run in todo}
            for future in as_completed(futures):
                try:
                    row = future.result()
                except RuntimeError as error:
                    failures += 1
                    print(f"FAILED: {error}", flush=True)
                    continue
                self.record(row)
        finally:
            executor.shutdown(wait=False, cancel_futures=True)
            self._processes.terminate()
            signal.signal(signal.SIGTERM, previous)
        return failures


def raise_interrupt(signum: int, frame: object) -> None:
    """A SIGTERM handler stopping the runner as Ctrl-C does."""
    raise KeyboardInterrupt


def plan(args: argparse.Namespace, summary_rows: list[dict[str, str]]) -> list[Run]:
    """
    :param args: Parsed command line
    :param summary_rows: Rows of ``summary.csv``
    :return: The runs the command line asks for
    """
    specs = SUITES[args.suite]
    if args.algos:
        # A label names one entry; a key that is no entry's label names every entry of that key
        labels = {spec.name for spec in specs}
        specs = [spec for spec in specs if spec.name in args.algos or (spec.key in args.algos and spec.key not in labels)]
    runs = []
    for spec in specs:
        budget = args.timesteps or spec.budget
        eval_freq = args.eval_freq or (
            spec.eval_freq if spec.eval_freq and not args.timesteps else max(budget // args.n_evals, 1)
        )
        max_wall = (
            args.max_wall if args.max_wall is not None else (matched_wall(spec, summary_rows) if spec.match_wall else None)
        )
        if spec.match_wall and max_wall is None:
            print(
                f"skipping {spec.name} on {spec.env}: no finished PCVF run on the suite's seeds "
                f"({spec.seed_range[0]}-{spec.seed_range[-1]}) to match its wall-clock (or pass --max-wall)"
            )
            continue
        seeds = args.seeds if args.seeds is not None else spec.seed_range
        runs += [
            Run(
                spec,
                seed,
                budget,
                eval_freq,
                args.eval_episodes,
                max_wall,
                tuple(args.params),
                args.checkpoint_interval,
                args.threads,
            )
            for seed in seeds
        ]
    return runs


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite", required=True, choices=sorted(SUITES), help="named run set")
    parser.add_argument(
        "--algos", nargs="+", default=None, help="only these labels of the suite (a key that is no label: all its entries)"
    )
    parser.add_argument(
        "--seeds",
        type=int,
        nargs="+",
        default=None,
        help="default: the suite's seeds (0-4 for development runs, 100 on for test runs)",
    )
    parser.add_argument("--timesteps", type=int, default=None, help="budget in env steps (default: the suite's)")
    parser.add_argument("--eval-episodes", type=int, default=10, help="deterministic episodes per evaluation")
    parser.add_argument("--n-evals", type=int, default=20, help="evaluations per run (besides step 0)")
    parser.add_argument("--eval-freq", type=int, default=None, help="evaluation period in env steps (overrides --n-evals)")
    parser.add_argument("--max-wall", type=float, default=None, help="training-time limit in seconds for every run")
    parser.add_argument("--params", nargs="+", default=[], help="extra hyperparameters name:value (the zoo's -params)")
    parser.add_argument(
        "--checkpoint-interval", type=float, default=CHECKPOINT_INTERVAL_S, help="least training seconds between checkpoints"
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        help=f"local: parallel training processes (1 to {MAX_WORKERS}, default 1); ray: the embedded runtime's CPUs (default: the cores)",
    )
    parser.add_argument(
        "--threads", type=int, default=1, help="torch threads of each training process (the wall-clock depends on it)"
    )
    parser.add_argument("--results", type=Path, default=RESULTS, help="results folder")
    parser.add_argument("--logs", type=Path, default=LOGS, help="folder of the zoo's logs (not committed)")
    parser.add_argument("--dry-run", action="store_true", help="print the commands of the unfinished runs")
    parser.add_argument(
        "--backend", choices=["local", "ray"], default="local", help="who trains the runs: this process, or Ray tasks"
    )
    parser.add_argument(
        "--address", default=None, help="ray: the cluster's address, host:port or auto (default: an embedded runtime)"
    )
    parser.add_argument("--cpus-per-run", type=int, default=1, help="ray: CPUs each run's task asks for")
    parser.add_argument(
        "--max-retries", type=int, default=3, help="ray: times a run lost with its worker or node is trained again"
    )
    args = parser.parse_args()
    for name in ("timesteps", "n_evals", "eval_freq", "eval_episodes", "workers", "cpus_per_run"):
        if getattr(args, name) is not None and getattr(args, name) <= 0:
            parser.error(f"--{name.replace('_', '-')} must be > 0")
    if args.checkpoint_interval < 0:
        parser.error(f"--checkpoint-interval must be >= 0, got {args.checkpoint_interval}")
    if args.max_retries < 0:
        parser.error(f"--max-retries must be >= 0, got {args.max_retries}")
    results, logs = args.results.resolve(), args.logs.resolve()
    if args.backend == "local":
        if args.address is not None:
            parser.error("--address is for --backend ray")
        if (args.workers or 1) > MAX_WORKERS:
            parser.error(f"--workers must be in [1, {MAX_WORKERS}], got {args.workers}")
        if not 1 <= args.threads <= (os.cpu_count() or 1):
            parser.error(f"--threads must be in [1, {os.cpu_count()}] (this machine's cores), got {args.threads}")
        runner = Runner(results, logs, args.workers or 1)
    else:
        if args.address is not None and args.workers is not None:
            parser.error("--workers sets the CPUs of an embedded Ray runtime: a cluster at --address has its own")
        cpus = args.workers or os.cpu_count() or 1
        if args.address is None and args.cpus_per_run > cpus:
            parser.error(f"--cpus-per-run must be in [1, {cpus}] (the embedded runtime's CPUs), got {args.cpus_per_run}")
        if not 1 <= args.threads <= args.cpus_per_run:
            parser.error(f"--threads must be in [1, {args.cpus_per_run}] (--cpus-per-run), got {args.threads}")
        try:
            from benchmarks.ray_backend import RayRunner
        except ModuleNotFoundError as error:
            parser.error(f"--backend ray needs Ray ({error}): pip install -e .[cluster]")
        runner = RayRunner(
            results, logs, args.address, cpus if args.address is None else None, args.cpus_per_run, args.max_retries
        )
    summary_rows = read_csv(runner.summary)
    runs = plan(args, summary_rows)
    if args.dry_run:
        for run in runs:
            if not run.is_done(summary_rows):
                log_folder = runner.layout.log_folder(run)
                print(" ".join(run.command(log_folder / "curve.csv", log_folder)))
        return
    sys.exit(1 if runner.run_all(runs) else 0)


if __name__ == "__main__":
    main()
