"""
Optuna samplers of the sb3-pcvf keys, for rl-zoo3's ``-optimize`` (``HYPERPARAMS_SAMPLER``).

They search what the thesis tuned (appendix A.2): parameter-noise std, ``epsilon``, random-policy
probability, critic and actor learning rates, probe count (or embedding size), critic width and
depth, batch size, critic and actor steps, ``n_steps`` for N-step and ``margin`` for Comparing. Each
algorithm gets the options its constructor accepts. The actor architecture and every option not
searched stay as in the yml entry.

Trial parameters are flat (``critic_width``, ``critic_depth``, ``n_probes``, ...).
:func:`convert_pcvf_params` (the zoo's ``HYPERPARAMS_CONVERTER``) turns them into hyperparameters,
with the "folded" keys ``critic_net_arch``, ``n_probes`` and ``embedding_dim`` that
:func:`fold_hyperparams` merges into the yml entry's ``policy_kwargs`` and ``embedding_kwargs``. The
experiment manager folds them for ``--trial-id`` (and in yml entries); the samplers fold them
themselves into the entry set by :func:`base_hyperparams`, since the zoo passes sampled values
straight to the model.
"""

import functools
import inspect
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Optional

import optuna
from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_pcvf.embeddings import EMBEDDINGS, embedding_options

# Hyperparameters merged into policy_kwargs / embedding_kwargs rather than passed to the model
FOLDED_KEYS = ("critic_net_arch", "n_probes", "embedding_dim")
EMBEDDING_SIZE_OPTIONS = ("n_probes", "embedding_dim")

_base: Optional[dict[str, Any]] = None


@contextmanager
def base_hyperparams(hyperparams: dict[str, Any]) -> Iterator[None]:
    """
    Within this context the samplers complete their trials from ``hyperparams``.

    :param hyperparams: The study's yml entry, preprocessed (``policy_kwargs`` as a dict)
    """
    global _base
    previous, _base = _base, hyperparams
    try:
        yield
    finally:
        _base = previous


def fold_hyperparams(hyperparams: dict[str, Any], folded: dict[str, Any]) -> dict[str, Any]:
    """
    :param hyperparams: Hyperparameters without folded keys (``policy_kwargs`` a dict, with ``net_arch=dict(pi=..., vf=...)``
        when ``critic_net_arch`` is folded)
    :param folded: Values of ``FOLDED_KEYS``
    :return: The updated ``policy_kwargs`` and ``embedding_kwargs`` (only those that change)
    """
    updates: dict[str, Any] = {}
    if "critic_net_arch" in folded:
        policy_kwargs = dict(hyperparams.get("policy_kwargs") or {})
        net_arch = policy_kwargs.get("net_arch")
        if not isinstance(net_arch, dict) or "pi" not in net_arch:
            raise ValueError(
                "critic_net_arch needs the actor architecture: set policy_kwargs with "
                f"net_arch=dict(pi=[...], vf=[...]) in the yml entry, got policy_kwargs={policy_kwargs!r}"
            )
        policy_kwargs["net_arch"] = {**net_arch, "vf": list(folded["critic_net_arch"])}
        updates["policy_kwargs"] = policy_kwargs
    sizes = {name: folded[name] for name in EMBEDDING_SIZE_OPTIONS if name in folded}
    if sizes:
        updates["embedding_kwargs"] = {**(hyperparams.get("embedding_kwargs") or {}), **sizes}
    return updates


def convert_pcvf_params(sampled_params: dict[str, Any]) -> dict[str, Any]:
    """
    :param sampled_params: Trial parameters, as :func:`sample_pcvf_params` names them
    :return: Hyperparameters, with folded keys (see :func:`fold_hyperparams`)
    """
    hyperparams = dict(sampled_params)
    if "batch_size_pow" in hyperparams:
        hyperparams["batch_size"] = 2 ** hyperparams.pop("batch_size_pow")
    if "critic_width" in hyperparams:
        hyperparams["critic_net_arch"] = [hyperparams.pop("critic_width")] * hyperparams.pop("critic_depth")
    return hyperparams


def sample_pcvf_params(
    trial: optuna.Trial,
    n_actions: int,
    n_envs: int,
    additional_args: dict[str, Any],
    options: frozenset[str],
    default_embedding: Optional[str],
) -> dict[str, Any]:
    """
    Sample the options the thesis tuned, among those the algorithm accepts.

    :param trial: The Optuna trial
    :param n_actions: Action dimension (unused, zoo signature)
    :param n_envs: Number of envs (unused, zoo signature)
    :param additional_args: Zoo extras (unused)
    :param options: Constructor options of the algorithm
    :param default_embedding: The algorithm's default embedding, if it has one
    :return: Hyperparameters to pass to the model, on top of the yml entry
    """
    if _base is None:
        raise RuntimeError(
            "The sb3-pcvf samplers complete trials from the yml entry: run the search with "
            "`python -m sb3_pcvf.train -optimize`, or call them inside `base_hyperparams(...)`"
        )
    params: dict[str, Any] = {
        "noise_std": trial.suggest_float("noise_std", 0.01, 0.5, log=True),
        "epsilon": trial.suggest_categorical("epsilon", [0.0, 0.1, 0.2]),
        "random_policy_prob": trial.suggest_categorical("random_policy_prob", [0.0, 0.1, 0.2]),
        "critic_learning_rate": trial.suggest_float("critic_learning_rate", 1e-6, 1e-2, log=True),
        "learning_rate": trial.suggest_float("learning_rate", 1e-6, 1e-2, log=True),
        # From 2**4 = 16 to 2**9 = 512
        "batch_size_pow": trial.suggest_int("batch_size_pow", 4, 9),
        "critic_width": trial.suggest_categorical("critic_width", [256, 512, 1024]),
        "critic_depth": trial.suggest_int("critic_depth", 1, 4),
        "critic_steps": trial.suggest_int("critic_steps", 1, 20),
        "actor_steps": trial.suggest_int("actor_steps", 1, 20),
    }
    embedding = _base.get("embedding", default_embedding)
    if embedding in EMBEDDINGS:
        for name in EMBEDDING_SIZE_OPTIONS:
            if name in embedding_options(embedding):
                # Table 1, 5, 6: 92 to 512 probe states / neuron embedding sizes
                params[name] = trial.suggest_int(name, 16, 1024, log=True)
    if "n_steps" in options:
        # Thesis Figure 13: n = 25 to 150 on 200-step (Pendulum) and 300-step (HalfCheetah) rollouts
        params["n_steps"] = trial.suggest_categorical("n_steps", [10, 25, 50, 100, 150])
    if "margin" in options:
        # A lead in returns (thesis eq. 14): 0 is the thesis's comparison
        params["margin"] = trial.suggest_categorical("margin", [0.0, 1.0, 5.0, 10.0, 50.0])
    hyperparams = convert_pcvf_params(params)
    folded = {name: hyperparams.pop(name) for name in FOLDED_KEYS if name in hyperparams}
    return {**hyperparams, **fold_hyperparams(_base, folded)}


def sampler_for(algo_class: type[BaseAlgorithm]) -> functools.partial:
    """
    :param algo_class: An sb3-pcvf algorithm
    :return: Its sampler, with the zoo's signature ``(trial, n_actions, n_envs, additional_args)``
    """
    parameters = inspect.signature(algo_class.__init__).parameters
    embedding = parameters.get("embedding")
    return functools.partial(
        sample_pcvf_params,
        options=frozenset(parameters),
        default_embedding=None if embedding is None else embedding.default,
    )
