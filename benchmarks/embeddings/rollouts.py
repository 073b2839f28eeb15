"""Deterministic rollouts of flat-parameter policies (shared by the dataset and zero-shot studies)."""

from typing import Optional

import gymnasium as gym
import numpy as np

from sb3_pcvf.common.functional_policy import FunctionalPolicy


def rollout(
    env: gym.Env,
    policy: FunctionalPolicy,
    params: np.ndarray,
    seed: Optional[int] = None,
    max_steps: Optional[int] = None,
) -> tuple[np.ndarray, np.ndarray, float]:
    """
    One deterministic episode of a policy; actions in [-1, 1] are rescaled to the env's bounds.

    :param env: A gymnasium env with ``Box`` observations and actions
    :param policy: The architecture
    :param params: Flat parameter vector ``(P,)``
    :param seed: Seed of the env reset
    :param max_steps: Cut the episode after this many steps (None: until it ends)
    :return: observations ``(T, obs_dim)``, actions in [-1, 1] ``(T, action_dim)`` and the undiscounted return
    """
    layers = policy.numpy_layers(params.astype(np.float32))
    low, high = env.action_space.low, env.action_space.high
    obs, _ = env.reset(seed=seed)
    observations, actions, total = [], [], 0.0
    while True:
        action = policy.apply_numpy_layers(layers, obs[None].astype(np.float32))[0]
        observations.append(obs)
        actions.append(action)
        obs, reward, terminated, truncated, _ = env.step(low + (action + 1.0) * 0.5 * (high - low))
        total += float(reward)
        if terminated or truncated or (max_steps is not None and len(actions) >= max_steps):
            return np.asarray(observations, np.float32), np.asarray(actions, np.float32), total


def evaluate(env_id: str, policy: FunctionalPolicy, params: np.ndarray, n_episodes: int, seed: int) -> tuple[float, float]:
    """
    :param env_id: Gymnasium env id
    :param policy: The architecture
    :param params: Flat parameter vector ``(P,)``
    :param n_episodes: Number of deterministic episodes (reset seeds ``seed, seed + 1, ...``)
    :param seed: First reset seed
    :return: Mean and standard deviation of the undiscounted return
    """
    env = gym.make(env_id)
    returns = [rollout(env, policy, params, seed=seed + episode)[2] for episode in range(n_episodes)]
    env.close()
    return float(np.mean(returns)), float(np.std(returns))
