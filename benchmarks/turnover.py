"""
HalfCheetah's torso pitch and its turning over: what :mod:`benchmarks.final_policies` records of each
evaluation episode, and a training-only wrapper (the ``train_env_wrapper`` of the sb3-pcvf experiment
manager) that ends a training episode once the cheetah has turned over.
"""

from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np

# A cheetah whose torso is pitched past a right angle from level has turned over
TURNOVER_PITCH = np.pi / 2


def torso_pitch(env: gym.Env) -> float:
    """
    :param env: A HalfCheetah env (or a wrapper of one)
    :return: The absolute pitch of its torso from level, in radians (the root's rotation, ``qpos[2]``)
    """
    return abs(float(env.unwrapped.data.qpos[2]))  # type: ignore[attr-defined]


def check_halfcheetah(env: gym.Env) -> None:
    """
    :param env: An env
    :raises ValueError: If it is no HalfCheetah env, whose torso pitch the wrappers here read
    """
    if type(env.unwrapped).__name__ != "HalfCheetahEnv":
        raise ValueError(f"the torso pitch is that of a HalfCheetah env, got {type(env.unwrapped).__name__}")


class EndOnTurnover(gym.Wrapper):
    """
    End an episode (``terminated``, no bootstrapping past it) once the torso pitch passes
    :data:`TURNOVER_PITCH`, with an optional penalty on that last step's reward. HalfCheetah itself never
    ends an episode, so a turned-over cheetah goes on earning what it can on its back; for training only:
    the evaluation runs the registered episodes.

    :param env: A HalfCheetah env
    :param penalty: Subtracted from the reward of the step on which the cheetah turns over (0: the episode
        only ends, and a turnover costs what the rest of the episode would have earned)
    """

    def __init__(self, env: gym.Env, penalty: float = 0.0) -> None:
        check_halfcheetah(env)
        if not np.isfinite(penalty) or penalty < 0:
            raise ValueError(f"penalty must be a finite number >= 0 (what turning over costs), got {penalty}")
        super().__init__(env)
        self.penalty = float(penalty)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        if torso_pitch(self.env) > TURNOVER_PITCH:
            return observation, float(reward) - self.penalty, True, truncated, info
        return observation, reward, terminated, truncated, info
