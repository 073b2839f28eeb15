"""Monte Carlo return computations."""

import numpy as np


def discounted_returns_to_go(rewards: np.ndarray, gamma: float) -> np.ndarray:
    """
    ``G_t = sum_{k >= t} gamma^(k - t) r_k`` for every step of a rollout.

    :param rewards: Rewards ``(T,)``
    :param gamma: Discount factor
    :return: Returns-to-go ``(T,)``, float32
    """
    returns = np.empty(len(rewards), dtype=np.float64)
    running = 0.0
    for step in range(len(rewards) - 1, -1, -1):
        running = float(rewards[step]) + gamma * running
        returns[step] = running
    return returns.astype(np.float32)
