"""
One benchmark run: the sb3-pcvf zoo front end (``python -m sb3_pcvf.train``, every rl-zoo3 flag)
whose evaluation is :class:`~benchmarks.evaluation.TimedEvalCallback` instead of the zoo's
``EvalCallback``. ``--eval-freq`` (env steps) and ``--eval-episodes`` set its schedule, the zoo's
evaluation env (full-length episodes, normalisation statistics synced) is used as it is::

    python -m benchmarks.zoo_train --curve curve.csv [--max-wall 600] --algo td3 --env Pendulum-v1 \
        -n 20000 --seed 0 --eval-freq 1000 --eval-episodes 10 -f logs/bench --num-threads 1

:mod:`benchmarks.run` starts this script, one subprocess per run.
"""

import argparse
import functools
import sys
from pathlib import Path
from typing import Any, Optional

import rl_zoo3.train as zoo_train

from benchmarks.evaluation import TimedEvalCallback
from sb3_pcvf.exp_manager import PCVFExperimentManager
from sb3_pcvf.zoo import override, register


class BenchmarkExperimentManager(PCVFExperimentManager):
    """
    The sb3-pcvf experiment manager with the benchmark's evaluation callback.

    :param args: Positional arguments of the zoo's ``ExperimentManager``
    :param curve_path: CSV file of the learning curve
    :param max_wall_s: Training-time limit in seconds (None: none)
    :param kwargs: Keyword arguments of the zoo's ``ExperimentManager``
    """

    def __init__(self, *args: Any, curve_path: Path, max_wall_s: Optional[float] = None, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        if self.eval_freq <= 0:
            raise ValueError(f"--eval-freq must be > 0 for a benchmark run, got {self.eval_freq}")
        # The zoo's own EvalCallback stays off (eval_freq <= 0); ours uses the schedule in env steps
        self.benchmark_eval_freq, self.eval_freq = self.eval_freq, -1
        self.curve_path = curve_path
        self.max_wall_s = max_wall_s

    def create_callbacks(self) -> None:
        super().create_callbacks()
        eval_env = self.create_envs(self.n_eval_envs, eval_env=True)
        self.callbacks.append(
            TimedEvalCallback(
                eval_env, self.benchmark_eval_freq, self.n_eval_episodes, self.curve_path, self.max_wall_s, self.verbose
            )
        )


def main() -> None:
    """Parse ``--curve`` and ``--max-wall``, hand every other flag to the zoo's train script."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--curve", type=Path, required=True, help="learning-curve CSV to write")
    parser.add_argument("--max-wall", type=float, default=None, help="training-time limit in seconds")
    args, zoo_args = parser.parse_known_args()
    sys.argv = [sys.argv[0], *zoo_args]
    register()
    manager = functools.partial(BenchmarkExperimentManager, curve_path=args.curve, max_wall_s=args.max_wall)
    with override(zoo_train, "ExperimentManager", manager):
        zoo_train.train()


if __name__ == "__main__":
    main()
