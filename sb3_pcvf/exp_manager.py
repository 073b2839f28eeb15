"""
rl-zoo3's ``ExperimentManager`` with the defaults of the sb3-pcvf front ends.

- **Hyperparameter files** live in the repository's top-level ``hyperparams/<key>.yml`` and ship as the
  package ``sb3_pcvf.hyperparams`` (``HYPERPARAMS_DIR``: that folder in an editable install or a checkout,
  ``site-packages/sb3_pcvf/hyperparams`` in a wheel install): they are used for
  the sb3-pcvf keys, and for a zoo key when they have an entry for the env (the ``HalfCheetah-v5``
  baselines); other zoo keys and envs use the zoo's own files. A relative ``-conf`` path that does
  not exist from the current folder is looked up in that folder too (``-conf embeddings/flat.yml``).
- **Training-only truncation**: ``max_episode_steps`` in ``env_kwargs`` (yml or ``--env-kwargs``)
  cuts training episodes only; unless ``--eval-env-kwargs`` is given, the evaluation env gets the
  same ``env_kwargs`` with ``max_episode_steps=None``, the registered episode length (thesis 3.1:
  HalfCheetah trains on 300 steps and is evaluated on 1000).
- **Training-only wrappers**: ``train_env_wrapper`` (yml or ``-params``, in the format of the zoo's
  ``env_wrapper``) wraps the training envs only, outside the zoo's ``env_wrapper``; the evaluation env
  is left as it is, so the wrapper must keep the observation and action spaces (a wrapper that ends
  training episodes early, say). Episodes it ends are missing from the training ``Monitor`` logs.
- **Optuna storage**: ``-optimize`` (and ``--trial-id``) without ``--storage`` uses the journal
  file ``<log folder>/<key>/<env>_study.log``, and without ``--study-name`` the study ``<key>_<env>``,
  so workers started with the same command share one study. ``--storage`` takes any Optuna RDB URL
  (``sqlite:///study.db``, ``postgresql://...``) or another journal file (``*.log``); workers that
  start together on a new database wait for each other to create its tables.
- **Folded hyperparameters** ``critic_net_arch``, ``n_probes`` and ``embedding_dim`` (from a trial
  or a yml entry) are merged into ``policy_kwargs`` / ``embedding_kwargs``; ``critic_learning_rate``
  accepts the zoo's schedule strings (``lin_1e-3``).
"""

import os
import time
from importlib.resources import files
from pathlib import Path
from typing import Any, Callable, Optional

import gymnasium as gym
import optuna
import yaml
from rl_zoo3.exp_manager import ExperimentManager
from rl_zoo3.utils import get_wrapper_class
from sqlalchemy.exc import SQLAlchemyError
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecEnv

from sb3_pcvf.hyperparams_opt import FOLDED_KEYS, base_hyperparams, fold_hyperparams
from sb3_pcvf.zoo import PCVF_ALGOS

try:
    # The folder the installed package reads (setup.cfg maps sb3_pcvf.hyperparams to hyperparams/)
    HYPERPARAMS_DIR = Path(str(files("sb3_pcvf.hyperparams")))
except ModuleNotFoundError:
    # A checkout on sys.path, not installed: its top-level folder
    HYPERPARAMS_DIR = Path(__file__).resolve().parent.parent / "hyperparams"
TRAIN_ENV_WRAPPER = "train_env_wrapper"


def resolve_config(algo: str, env_id: str, config: Optional[str]) -> Optional[str]:
    """
    :param algo: Algorithm key
    :param env_id: Environment id
    :param config: The ``-conf`` argument, if given
    :return: The hyperparameter file to read, or None for the zoo's own file
    """
    if config is not None:
        shipped = HYPERPARAMS_DIR / config
        return str(shipped) if not os.path.exists(config) and shipped.is_file() else config
    ours = HYPERPARAMS_DIR / f"{algo}.yml"
    if algo in PCVF_ALGOS or (ours.is_file() and env_id in yaml.safe_load(ours.read_text())):
        return str(ours)
    return None


def evaluation_env_kwargs(env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """
    :param env_kwargs: Keyword arguments of the training env
    :return: Those of the evaluation env: the same, at the registered episode length
    """
    return {**env_kwargs, "max_episode_steps": None} if "max_episode_steps" in env_kwargs else dict(env_kwargs)


def chain_wrappers(
    inner: Optional[Callable[[gym.Env], gym.Env]], outer: Callable[[gym.Env], gym.Env]
) -> Callable[[gym.Env], gym.Env]:
    """
    :param inner: The wrapper applied first (None: none)
    :param outer: The wrapper applied around it
    :return: A wrapper applying both
    """
    return outer if inner is None else lambda env: outer(inner(env))


def prepare_storage(storage: str, attempts: int = 10) -> None:
    """
    Create the tables of an Optuna RDB storage, retrying while other workers, started at the same
    time on a new database, create them too (SQLite then fails with "table already exists").

    :param storage: An Optuna RDB URL
    :param attempts: Number of tries
    """
    for attempt in range(attempts):
        try:
            optuna.storages.RDBStorage(storage)
            return
        except SQLAlchemyError:
            if attempt == attempts - 1:
                raise
            time.sleep(0.2 * (attempt + 1))


class PCVFExperimentManager(ExperimentManager):
    """
    The zoo's experiment manager with the sb3-pcvf defaults (see the module docstring).

    :param args: The zoo's positional arguments (parsed command line, algorithm key, env id, log folder, ...)
    :param kwargs: Its keyword arguments (``config`` is the ``-conf`` argument)
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.train_env_wrapper: Optional[Callable[[gym.Env], gym.Env]] = None
        self.config = resolve_config(self.algo, self.env_name.gym_id, kwargs.get("config")) or self.config
        if self.optimize_hyperparameters or self.trial_id is not None:
            if self.storage is None:
                self.storage = os.path.join(self.log_folder, self.algo, f"{self.env_name}_study.log")
            if self.study_name is None:
                self.study_name = f"{self.algo}_{self.env_name}"

    def _preprocess_hyperparams(
        self, hyperparams: dict[str, Any]
    ) -> tuple[dict[str, Any], Optional[Callable], list[BaseCallback], Optional[Callable]]:
        hyperparams, env_wrapper, callbacks, vec_env_wrapper = super()._preprocess_hyperparams(hyperparams)
        self.train_env_wrapper = get_wrapper_class(hyperparams, TRAIN_ENV_WRAPPER)
        hyperparams.pop(TRAIN_ENV_WRAPPER, None)
        folded = {name: hyperparams.pop(name) for name in FOLDED_KEYS if name in hyperparams}
        hyperparams.update(fold_hyperparams(hyperparams, folded))
        if isinstance(hyperparams.get("critic_learning_rate"), str):
            schedule = self._preprocess_schedules({"learning_rate": hyperparams["critic_learning_rate"]})
            hyperparams["critic_learning_rate"] = schedule["learning_rate"]
        if self._eval_env_kwargs_args is None:
            self.eval_env_kwargs = evaluation_env_kwargs(self.env_kwargs)
        return hyperparams, env_wrapper, callbacks, vec_env_wrapper

    def create_envs(self, n_envs: int, eval_env: bool = False, no_log: bool = False) -> VecEnv:
        if eval_env or self.train_env_wrapper is None:
            return super().create_envs(n_envs, eval_env, no_log)
        env_wrapper = self.env_wrapper
        self.env_wrapper = chain_wrappers(env_wrapper, self.train_env_wrapper)
        try:
            return super().create_envs(n_envs, eval_env, no_log)
        finally:
            self.env_wrapper = env_wrapper

    def hyperparameters_optimization(self) -> None:
        if self.storage is not None and not self.storage.endswith(".log"):
            prepare_storage(self.storage)
        # The sb3-pcvf samplers complete each trial from the yml entry
        with base_hyperparams(self._hyperparams):
            super().hyperparameters_optimization()
