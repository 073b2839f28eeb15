"""Observation statistics that every stored policy can share: gathered during warm-up, then frozen."""

import numpy as np
import torch as th
from torch import nn

from sb3_pcvf.common.functional_policy import FunctionalPolicy


class ObservationNormalizer(nn.Module):
    """
    Standardises observations, ``z = (x - mean) / std``, with statistics gathered over the warm-up
    episodes and frozen from then on.

    Why frozen: a stored policy is a function of the normalised input it acted on, and its embedding
    (a fingerprint, say) is taken in that input space; statistics that kept moving would silently
    change what every stored policy means. Frozen statistics keep the whole policy bank, the probe
    states and the buffer's states in one fixed space. Policies that acted during the warm-up saw raw
    observations; :meth:`fold_into_policies` rewrites them, exactly, as policies of ``z``.

    Before :meth:`freeze` the normalizer is the identity. Its statistics are buffers of the policy,
    so they are saved and loaded with the model and ``predict`` applies them.

    :param obs_dim: Size of an observation
    :param epsilon: Added to the variance before the square root
    """

    def __init__(self, obs_dim: int, epsilon: float = 1e-8) -> None:
        super().__init__()
        self.epsilon = epsilon
        self.register_buffer("mean", th.zeros(obs_dim))
        self.register_buffer("std", th.ones(obs_dim))
        self.register_buffer("frozen", th.zeros((), dtype=th.bool))
        # Running moments of the warm-up observations, saved with the model like the statistics
        self.register_buffer("running_mean", th.zeros(obs_dim, dtype=th.float64))
        self.register_buffer("running_var", th.zeros(obs_dim, dtype=th.float64))
        self.register_buffer("running_count", th.zeros((), dtype=th.float64))

    @property
    def is_frozen(self) -> bool:
        """Whether the statistics are final."""
        return bool(self.frozen)

    def update(self, obs: np.ndarray) -> None:
        """
        Add observations to the running moments (the parallel update of SB3's ``RunningMeanStd``,
        without its prior count).

        :param obs: Raw observations ``(N, obs_dim)`` seen during warm-up
        """
        if self.is_frozen:
            return
        batch = np.asarray(obs, dtype=np.float64).reshape(-1, self.mean.shape[0])
        count, batch_count = float(self.running_count), len(batch)
        total = count + batch_count
        delta = batch.mean(axis=0) - self.running_mean.numpy()
        moment = self.running_var.numpy() * count + batch.var(axis=0) * batch_count + delta**2 * count * batch_count / total
        self.running_mean += th.as_tensor(delta * batch_count / total)
        self.running_var.copy_(th.as_tensor(moment / total))
        self.running_count.fill_(total)

    def freeze(self) -> None:
        """Fix the statistics gathered so far."""
        self.mean.copy_(self.running_mean.float())
        self.std.copy_(th.sqrt(self.running_var + self.epsilon).float())
        self.frozen.fill_(True)

    def forward(self, obs: th.Tensor) -> th.Tensor:
        """
        :param obs: Raw observations ``(..., obs_dim)``
        :return: Normalised observations (unchanged before :meth:`freeze`)
        """
        return (obs - self.mean) / self.std

    def normalize_numpy(self, obs: np.ndarray) -> np.ndarray:
        """
        :param obs: Raw observations ``(..., obs_dim)``
        :return: Normalised observations, float32 (unchanged before :meth:`freeze`)
        """
        return ((obs - self.mean.numpy()) / self.std.numpy()).astype(np.float32)

    def fold_into_policies(self, functional_policy: FunctionalPolicy, params: np.ndarray) -> np.ndarray:
        """
        Rewrite policies of raw observations as policies of normalised ones, acting identically: with
        ``x = std * z + mean``, the first layer ``W x + b`` becomes ``(W diag(std)) z + (W mean + b)``.

        :param functional_policy: The policy architecture
        :param params: Parameter vectors of policies of raw observations ``(B, P)``
        :return: Their parameter vectors as policies of normalised observations ``(B, P)``
        """
        weight_start, bias_start, bias_end, n_in, n_out = functional_policy.layers[0]
        mean, std = self.mean.numpy().astype(np.float64), self.std.numpy().astype(np.float64)
        folded = params.copy()
        weight = params[:, weight_start:bias_start].reshape(-1, n_out, n_in).astype(np.float64)
        folded[:, weight_start:bias_start] = (weight * std).reshape(len(params), -1)
        folded[:, bias_start:bias_end] = params[:, bias_start:bias_end] + weight @ mean
        return folded
