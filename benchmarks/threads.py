"""
Training speed of one benchmark run by torch thread count: the run of ``--suite`` and ``--algo`` (seed 0)
trained for ``--timesteps`` env steps through the runner (:mod:`benchmarks.run`, the zoo front end and the
run's hyperparameters) at each thread count of ``--threads`` in turn, each time in fresh results and logs
folders, ``--repeats`` times. Reports, per thread count, the median training seconds per 100k env steps
(evaluations excluded, as the runner records them) and the median over repeats of each repeat's speed-up
over one thread, measured back to back. Run it with nothing else on the machine::

    python -m benchmarks.threads --suite halfcheetah --algo nstep_pcac --timesteps 30000 --repeats 3

Writes ``benchmarks/results/threads.json`` and prints it.
"""

import argparse
import datetime
import json
import os
import platform
import tempfile
from pathlib import Path

import numpy as np

from benchmarks.run import Run, Runner
from benchmarks.suites import SUITES, Spec

RESULTS = Path(__file__).parent / "results" / "threads.json"


def training_seconds(spec: Spec, timesteps: int, threads: int) -> float:
    """
    :param spec: What to train
    :param timesteps: Env steps
    :param threads: Torch threads of the training process
    :return: Its training seconds, evaluations (one episode at step 0 and at the end) excluded
    """
    with tempfile.TemporaryDirectory() as folder:
        runner = Runner(Path(folder) / "results", Path(folder) / "logs")
        row = runner.train(Run(spec, seed=0, budget=timesteps, eval_freq=timesteps, eval_episodes=1, threads=threads))
    return float(row["wall_s"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite", default="halfcheetah", choices=sorted(SUITES), help="named run set")
    parser.add_argument("--algo", default="nstep_pcac", help="label of one of its entries")
    parser.add_argument("--timesteps", type=int, default=30_000, help="env steps of each measurement")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts, 1 first")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()
    if args.threads[0] != 1 or not all(1 <= threads <= (os.cpu_count() or 1) for threads in args.threads):
        parser.error(f"--threads must start with 1 and stay within this machine's {os.cpu_count()} cores, got {args.threads}")
    if args.timesteps <= 0 or args.repeats <= 0:
        parser.error("--timesteps and --repeats must be > 0")
    spec = next((spec for spec in SUITES[args.suite] if spec.name == args.algo), None)
    if spec is None:
        labels = sorted(spec.name for spec in SUITES[args.suite])
        parser.error(f"--algo must be a label of the suite {args.suite!r}: one of {labels}, got {args.algo!r}")

    seconds: dict[int, list[float]] = {threads: [] for threads in args.threads}
    for repeat in range(args.repeats):
        for threads in args.threads:
            seconds[threads].append(training_seconds(spec, args.timesteps, threads))
        print(
            f"repeat {repeat}: " + ", ".join(f"{threads} threads {values[-1]:.1f} s" for threads, values in seconds.items()),
            flush=True,
        )

    per_100k = {threads: float(np.median(values)) * 1e5 / args.timesteps for threads, values in seconds.items()}
    speedup = {threads: float(np.median(np.array(seconds[1]) / np.array(values))) for threads, values in seconds.items()}
    results = {
        "command": f"python -m benchmarks.threads --suite {args.suite} --algo {args.algo} --timesteps {args.timesteps} "
        f"--threads {' '.join(map(str, args.threads))} --repeats {args.repeats}",
        "date": datetime.date.today().isoformat(),
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor(), "python": platform.python_version()},
        "env": spec.env,
        "algo": spec.name,
        "seed": 0,
        "training_s_per_100k_steps": per_100k,
        "speedup_over_one_thread": speedup,
        "raw_training_s": seconds,
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps({key: value for key, value in results.items() if key != "raw_training_s"}, indent=2))


if __name__ == "__main__":
    main()
