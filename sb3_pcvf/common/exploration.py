"""Exploration in parameter space (thesis 3.3)."""

import math
from typing import NamedTuple, Union

import torch as th

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.validation import check_probability

NoiseStd = Union[float, tuple[float, float]]


def check_noise_std(noise_std: NoiseStd) -> None:
    """
    :param noise_std: A standard deviation >= 0, or a range ``(low, high)`` with ``0 < low <= high``
    """
    if isinstance(noise_std, (tuple, list)):
        if len(noise_std) != 2 or not 0 < noise_std[0] <= noise_std[1]:
            raise ValueError(f"noise_std as a range must be (low, high) with 0 < low <= high, got {noise_std!r}")
    elif noise_std < 0:
        raise ValueError(f"noise_std must be >= 0 or a range (low, high), got {noise_std!r}")


def check_exploration_options(noise_std: NoiseStd, epsilon: float, random_policy_prob: float) -> None:
    """
    Raise a ``ValueError`` naming the first invalid exploration option.

    :param noise_std: A standard deviation >= 0, or a range ``(low, high)`` with ``0 < low <= high``
    :param epsilon: Must be in [0, 1]
    :param random_policy_prob: Must be in [0, 1], with ``epsilon + random_policy_prob <= 1``
    """
    check_noise_std(noise_std)
    check_probability("epsilon", epsilon)
    check_probability("random_policy_prob", random_policy_prob)
    if epsilon + random_policy_prob > 1.0:
        raise ValueError(f"epsilon + random_policy_prob must be <= 1, got {epsilon} + {random_policy_prob}")


class ExplorationPolicy(NamedTuple):
    """An exploration policy and where it came from."""

    params: th.Tensor  # (P,): its flat parameters, detached
    fresh: bool  # a freshly initialised network, not made from the actor


class ParameterExplorer:
    """
    Makes an exploration policy from an actor's parameter vector theta:

    - with probability ``random_policy_prob``, a freshly initialised network, drawn like PyTorch's
      ``nn.Linear`` default (every weight and bias uniform in +-1/sqrt(fan_in)), not a near-zero one;
    - else with probability ``epsilon``, theta itself (so the critic sees the actor it improves);
    - else theta + N(0, sigma^2) on every parameter, ``sigma = noise_std``; or, if ``noise_std`` is a
      range ``(low, high)``, sigma drawn log-uniformly from it for each exploration policy, so the
      critic sees policies at every distance from the actor, the actor's own neighbourhood included.

    Draws come from torch's global generator, which SB3's ``set_random_seed`` seeds.

    :param policy: The functional policy, for fresh initialisations
    :param noise_std: Standard deviation of the parameter noise, or its range ``(low, high)``
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    """

    def __init__(self, policy: FunctionalPolicy, noise_std: NoiseStd, epsilon: float, random_policy_prob: float) -> None:
        check_exploration_options(noise_std, epsilon, random_policy_prob)
        self.policy = policy
        self.noise_std = noise_std
        self.epsilon = epsilon
        self.random_policy_prob = random_policy_prob

    def __call__(self, params: th.Tensor) -> ExplorationPolicy:
        """
        :param params: The actor's flat parameters ``(P,)``
        :return: An exploration policy
        """
        draw = th.rand(()).item()
        if draw < self.random_policy_prob:
            return ExplorationPolicy(self.policy.init_params(1, device=params.device)[0], fresh=True)
        if draw < self.random_policy_prob + self.epsilon:
            return ExplorationPolicy(params.detach().clone(), fresh=False)
        return ExplorationPolicy(params.detach() + self._draw_sigma() * th.randn_like(params), fresh=False)

    def _draw_sigma(self) -> float:
        """:return: The noise scale of one exploration policy"""
        if not isinstance(self.noise_std, (tuple, list)):
            return self.noise_std
        log_low, log_high = math.log(self.noise_std[0]), math.log(self.noise_std[1])
        return math.exp(log_low + (log_high - log_low) * th.rand(()).item())
