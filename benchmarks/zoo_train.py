"""
One benchmark run: the sb3-pcvf zoo front end (``python -m sb3_pcvf.train``, every rl-zoo3 flag)
whose evaluation is :class:`~benchmarks.evaluation.TimedEvalCallback` instead of the zoo's
``EvalCallback``. ``--eval-freq`` (env steps) and ``--eval-episodes`` set its schedule, the zoo's
evaluation env (full-length episodes, normalisation statistics synced) is used as it is::

    python -m benchmarks.zoo_train --curve curve.csv [--max-wall 600] [--checkpoints ckpt] --algo td3 \
        --env Pendulum-v1 -n 20000 --seed 0 --eval-freq 1000 --eval-episodes 10 -f logs/bench --num-threads 1

With ``--checkpoints``, evaluations write checkpoints there (:mod:`benchmarks.checkpoint`, at most one
per ``--checkpoint-interval`` seconds of training), and a folder that already holds one resumes it: the
zoo loads it as its ``--trained-agent`` (model, replay buffer, normalisation statistics), training goes
on from the checkpoint's step count to ``-n`` (schedules included) and the curve continues.

:mod:`benchmarks.run` starts this script, one subprocess per run.
"""

import argparse
import functools
import sys
from pathlib import Path
from typing import Any, Optional

import rl_zoo3.train as zoo_train
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.vec_env import VecEnv

from benchmarks.checkpoint import CHECKPOINT_INTERVAL_S, Checkpoint, latest_checkpoint
from benchmarks.evaluation import TimedEvalCallback, TrainingTimeLimitReached
from sb3_pcvf.exp_manager import PCVFExperimentManager
from sb3_pcvf.zoo import override, register


class BenchmarkExperimentManager(PCVFExperimentManager):
    """
    The sb3-pcvf experiment manager with the benchmark's evaluation callback. An algorithm that trains on
    past the callback's stop at the training-time limit (ARS) ends with the callback's exception: it is caught
    here, the final evaluation runs and the zoo saves the model as at a normal end.

    :param args: Positional arguments of the zoo's ``ExperimentManager``
    :param curve_path: CSV file of the learning curve
    :param max_wall_s: Training-time limit in seconds (None: none)
    :param checkpoints: Checkpoint folder (None: no checkpoints)
    :param checkpoint_interval_s: Least training time between two checkpoints, in seconds
    :param resume_from: The checkpoint given to the zoo as ``--trained-agent`` (None: a new run)
    :param kwargs: Keyword arguments of the zoo's ``ExperimentManager``
    """

    def __init__(
        self,
        *args: Any,
        curve_path: Path,
        max_wall_s: Optional[float] = None,
        checkpoints: Optional[Path] = None,
        checkpoint_interval_s: float = CHECKPOINT_INTERVAL_S,
        resume_from: Optional[Checkpoint] = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(*args, **kwargs)
        if self.eval_freq <= 0:
            raise ValueError(f"--eval-freq must be > 0 for a benchmark run, got {self.eval_freq}")
        # The zoo's own EvalCallback stays off (eval_freq <= 0); ours uses the schedule in env steps
        self.benchmark_eval_freq, self.eval_freq = self.eval_freq, -1
        self.curve_path = curve_path
        self.max_wall_s = max_wall_s
        self.checkpoints = checkpoints
        self.checkpoint_interval_s = checkpoint_interval_s
        self.resume_from = resume_from
        self.timed_eval: Optional[TimedEvalCallback] = None

    def create_callbacks(self) -> None:
        super().create_callbacks()
        eval_env = self.create_envs(self.n_eval_envs, eval_env=True)
        self.timed_eval = TimedEvalCallback(
            eval_env,
            self.benchmark_eval_freq,
            self.n_eval_episodes,
            self.curve_path,
            self.max_wall_s,
            self.verbose,
            checkpoints=self.checkpoints,
            checkpoint_interval_s=self.checkpoint_interval_s,
            env_id=str(self.env_name),
            resume_from=self.resume_from,
        )
        self.callbacks.append(self.timed_eval)

    def learn(self, model: BaseAlgorithm) -> None:
        try:
            super().learn(model)
        except TrainingTimeLimitReached:
            assert self.timed_eval is not None
            # SB3 ends training with the callbacks' on_training_end, which the exception skipped
            self.timed_eval.on_training_end()

    def _load_pretrained_agent(self, hyperparams: dict[str, Any], env: VecEnv) -> BaseAlgorithm:
        model = super()._load_pretrained_agent(hyperparams, env)
        if self.resume_from is not None:
            # The envs start new episodes: on start states other than the run's first ones
            env.seed(self.seed + self.resume_from.env_steps)
            self.resume_from.restore_random_state()
        return model


def main() -> None:
    """Parse ``--curve``, ``--max-wall`` and the checkpoint flags, hand every other flag to the zoo's train script."""
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--curve", type=Path, required=True, help="learning-curve CSV to write")
    parser.add_argument("--max-wall", type=float, default=None, help="training-time limit in seconds")
    parser.add_argument("--checkpoints", type=Path, default=None, help="checkpoint folder (resumed if it holds one)")
    parser.add_argument(
        "--checkpoint-interval", type=float, default=CHECKPOINT_INTERVAL_S, help="least training seconds between checkpoints"
    )
    args, zoo_args = parser.parse_known_args()
    if args.checkpoint_interval < 0:
        parser.error(f"--checkpoint-interval must be >= 0, got {args.checkpoint_interval}")
    resume_from = latest_checkpoint(args.checkpoints) if args.checkpoints is not None else None
    if resume_from is not None:
        if "-i" in zoo_args or "--trained-agent" in zoo_args:
            parser.error("--checkpoints resumes its latest checkpoint: pass no --trained-agent with it")
        zoo_args += ["--trained-agent", str(resume_from.model_path)]
    sys.argv = [sys.argv[0], *zoo_args]
    register()
    manager = functools.partial(
        BenchmarkExperimentManager,
        curve_path=args.curve,
        max_wall_s=args.max_wall,
        checkpoints=args.checkpoints,
        checkpoint_interval_s=args.checkpoint_interval,
        resume_from=resume_from,
    )
    with override(zoo_train, "ExperimentManager", manager):
        zoo_train.train()


if __name__ == "__main__":
    main()
