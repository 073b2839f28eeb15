"""
The benchmark's evaluation callback: a fixed schedule in env steps, training time measured inside
the training process with the evaluations left out, one curve row per evaluation.
"""

import csv
import time
from pathlib import Path
from typing import Callable, Optional

import gymnasium as gym
import numpy as np
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecEnv, VecNormalize, sync_envs_normalization

from benchmarks.checkpoint import CHECKPOINT_INTERVAL_S, Checkpoint, save_checkpoint

CURVE_COLUMNS = ["env_steps", "wall_s", "eval_mean", "eval_std", "eval_episodes", "actors_mean", "cpu_s"]


class TrainingTimeLimitReached(Exception):
    """
    Raised by :class:`TimedEvalCallback` when it is called again after it asked training to stop at the
    training-time limit: an algorithm whose loop ignores a callback's ``False`` (sb3-contrib's ARS) stops there.
    """


class TimedEvalCallback(BaseCallback):
    """
    Evaluate deterministically at env step 0, then each time ``num_timesteps`` reaches the next
    multiple of ``eval_freq`` (whatever the algorithm's step granularity: ARS, PPO with several envs
    and the episodic PCVF algorithms all cross the same marks), and once more at the end of training.

    Each evaluation appends a row to ``curve_path`` (columns ``CURVE_COLUMNS``): ``wall_s`` and
    ``cpu_s`` are the wall-clock and CPU seconds of this process since training started, with the
    evaluations' own time left out. For a model with several actors (``n_actors > 1``) every actor is
    evaluated on the same number of episodes: ``eval_mean``/``eval_std`` are those of the actor the model
    deploys (``predict``'s, chosen by the model on its exploration episodes, never on these), ``actors_mean``
    the mean over actors (thesis 5.3, Figures 15 and 16); otherwise ``actors_mean`` equals ``eval_mean``.
    (Curves written before 2026-12-22 took the best actor on the evaluation episodes themselves, as the thesis
    does, which favours the luckiest draw.)

    With ``checkpoints``, an evaluation that comes ``checkpoint_interval_s`` or more of training time
    after the last checkpoint also writes one (:mod:`benchmarks.checkpoint`; its time is left out like
    the evaluations'). Started with ``resume_from`` (the model loaded from that checkpoint, ``learn``
    called with the whole budget as rl-zoo3 does), the callback sets the model's step count back to the
    checkpoint's, so that training and the schedules go on from there, and continues its curve and
    training time instead of starting a new curve.

    :param eval_env: Evaluation env, at the registered episode length
    :param eval_freq: Evaluation period in env steps
    :param n_eval_episodes: Deterministic episodes per evaluation (per actor)
    :param curve_path: CSV file the rows go to (overwritten when training starts)
    :param max_wall_s: Stop training once the training time reaches this many seconds (None: no limit): the
        callback returns ``False``, and raises :class:`TrainingTimeLimitReached` if it is called again after that
    :param verbose: Print each row when > 0
    :param checkpoints: Checkpoint folder of the run (None: no checkpoints)
    :param checkpoint_interval_s: Least training time between two checkpoints, in seconds
    :param env_id: Env id of the run (where the checkpoint puts the normalisation statistics)
    :param resume_from: The checkpoint the model was loaded from (None: a new run)
    """

    def __init__(
        self,
        eval_env: VecEnv,
        eval_freq: int,
        n_eval_episodes: int,
        curve_path: Path,
        max_wall_s: Optional[float] = None,
        verbose: int = 0,
        checkpoints: Optional[Path] = None,
        checkpoint_interval_s: float = CHECKPOINT_INTERVAL_S,
        env_id: str = "",
        resume_from: Optional[Checkpoint] = None,
    ) -> None:
        super().__init__(verbose)
        if eval_freq <= 0 or n_eval_episodes <= 0:
            raise ValueError(f"eval_freq and n_eval_episodes must be > 0, got {eval_freq} and {n_eval_episodes}")
        if checkpoint_interval_s < 0:
            raise ValueError(f"checkpoint_interval_s must be >= 0, got {checkpoint_interval_s}")
        self.eval_env = eval_env
        self.eval_freq = eval_freq
        self.n_eval_episodes = n_eval_episodes
        self.curve_path = Path(curve_path)
        self.max_wall_s = max_wall_s
        self.checkpoints = checkpoints
        self.checkpoint_interval_s = checkpoint_interval_s
        self.env_id = env_id
        self.resume_from = resume_from
        self._last_checkpoint_wall = 0.0
        self._start_wall = 0.0
        self._start_cpu = 0.0
        self._eval_wall = 0.0
        self._eval_cpu = 0.0
        self._next_eval = 0
        self._last_eval_step = -1
        self._stop_requested = False

    def training_time(self) -> tuple[float, float]:
        """
        :return: Wall-clock and CPU seconds since training started, evaluations excluded
        """
        return (
            time.perf_counter() - self._start_wall - self._eval_wall,
            time.process_time() - self._start_cpu - self._eval_cpu,
        )

    def _on_training_start(self) -> None:
        if self.resume_from is not None:
            self._resume(self.resume_from)
            return
        self.curve_path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.curve_path, "w", newline="") as file:
            csv.writer(file).writerow(CURVE_COLUMNS)
        self._start_wall, self._start_cpu = time.perf_counter(), time.process_time()
        self._evaluate()

    def _resume(self, checkpoint: Checkpoint) -> None:
        """
        Continue the step count, the curve and the training time of ``checkpoint``: rows written after it
        (by the stopped process) are dropped, and the next evaluation is the schedule's next one.

        :param checkpoint: The checkpoint the model was loaded from
        """
        # ``learn`` (reset_num_timesteps=True) has just reset the count; its loop runs to the whole budget
        self.model.num_timesteps = self.model._num_timesteps_at_start = checkpoint.env_steps
        self.num_timesteps = checkpoint.env_steps
        with open(self.curve_path, newline="") as file:
            rows = list(csv.reader(file))
        kept = [rows[0], *(row for row in rows[1:] if int(row[0]) <= checkpoint.env_steps)]
        with open(self.curve_path, "w", newline="") as file:
            csv.writer(file).writerows(kept)
        self._start_wall = time.perf_counter() - checkpoint.wall_s
        self._start_cpu = time.process_time() - checkpoint.cpu_s
        self._last_checkpoint_wall = checkpoint.wall_s
        self._last_eval_step = self.num_timesteps
        self._next_eval = (self.num_timesteps // self.eval_freq + 1) * self.eval_freq

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next_eval:
            self._evaluate()
        if self.max_wall_s is None or self.training_time()[0] < self.max_wall_s:
            return True
        if self._stop_requested:
            raise TrainingTimeLimitReached(f"training time reached --max-wall {self.max_wall_s} s")
        self._stop_requested = True
        return False

    def _on_training_end(self) -> None:
        if self.num_timesteps != self._last_eval_step:
            self._evaluate()

    def _evaluate(self) -> None:
        wall_s, cpu_s = self.training_time()
        start_wall, start_cpu = time.perf_counter(), time.process_time()
        sync_envs_normalization(self.training_env, self.eval_env)
        if getattr(self.model, "n_actors", 1) > 1:
            results = self.model.evaluate_actors(self.eval_env, self.n_eval_episodes, select_best=False)  # type: ignore[attr-defined]
            eval_mean, eval_std = results[int(self.model.policy.active_actor)]
            actors_mean = float(np.mean([mean for mean, _ in results]))
        else:
            eval_mean, eval_std = evaluate_policy(
                self.model, self.eval_env, n_eval_episodes=self.n_eval_episodes, deterministic=True
            )  # type: ignore[misc]
            actors_mean = float(eval_mean)
        row = [
            self.num_timesteps,
            round(wall_s, 2),
            round(float(eval_mean), 2),
            round(float(eval_std), 2),
            self.n_eval_episodes,
            round(actors_mean, 2),
            round(cpu_s, 2),
        ]
        with open(self.curve_path, "a", newline="") as file:
            csv.writer(file).writerow(row)
        if self.verbose > 0:
            print(dict(zip(CURVE_COLUMNS, row)), flush=True)
        due = wall_s - self._last_checkpoint_wall >= self.checkpoint_interval_s
        if self.checkpoints is not None and self.num_timesteps > 0 and due:
            save_checkpoint(self.checkpoints, self.model, self.env_id, wall_s, cpu_s)
            self._last_checkpoint_wall = wall_s
        self._last_eval_step = self.num_timesteps
        self._next_eval = (self.num_timesteps // self.eval_freq + 1) * self.eval_freq
        self._eval_wall += time.perf_counter() - start_wall
        self._eval_cpu += time.process_time() - start_cpu


def saved_eval_env(
    model_path: Path, env_id: str, seed: int, wrapper_class: Optional[Callable[[gym.Env], gym.Env]] = None
) -> VecEnv:
    """
    :param model_path: A model saved by the zoo (``<folder>/<env_id>.zip``)
    :param env_id: Its environment, built at the registered episode length
    :param seed: Seed of the evaluation env
    :param wrapper_class: Gymnasium wrapper around the env, inside the normalisation (None: none)
    :return: A one-env evaluation env, under the ``VecNormalize`` statistics the zoo saved with the model
        (``<folder>/<env_id>/vecnormalize.pkl``: frozen, rewards not normalised) if it saved any
    """
    env = make_vec_env(env_id, seed=seed, wrapper_class=wrapper_class)
    stats = model_path.parent / env_id / "vecnormalize.pkl"
    if not stats.exists():
        return env
    normalization = VecNormalize.load(str(stats), env)
    normalization.training = False
    normalization.norm_reward = False
    return normalization
