"""Network fingerprinting (Harb et al. 2020; thesis 4.1.2)."""

import torch as th
from torch import nn

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.validation import check_choice, check_positive
from sb3_pcvf.embeddings.base import PolicyEmbedding

PROBE_INITS = ("normal", "uniform")


class FingerprintEmbedding(PolicyEmbedding):
    """
    The policy's actions at ``n_probes`` probe states, concatenated. Probe states live in the space of
    the observations the policy sees (normalised ones under ``VecNormalize``) and are learned with
    the critic. Invariant to permutations of hidden neurons.

    :param policy: The functional policy whose parameter vectors are embedded
    :param n_probes: Number of probe states
    :param probe_init: ``"normal"`` (standard normal) or ``"uniform"`` (uniform in [-1, 1])
    :param learn_probes: Whether probe states are learned (else drawn once and frozen)
    """

    def __init__(
        self,
        policy: FunctionalPolicy,
        n_probes: int = 512,
        probe_init: str = "normal",
        learn_probes: bool = True,
    ) -> None:
        super().__init__(policy)
        check_positive("n_probes", n_probes, integer=True)
        check_choice("probe_init", probe_init, PROBE_INITS)
        probes = th.randn(n_probes, policy.obs_dim) if probe_init == "normal" else th.rand(n_probes, policy.obs_dim) * 2 - 1
        if learn_probes:
            self.probes = nn.Parameter(probes)
        else:
            self.register_buffer("probes", probes)

    @property
    def embedding_size(self) -> int:
        return self.probes.shape[0] * self.policy.action_dim

    def forward(self, params: th.Tensor) -> th.Tensor:
        actions = self.policy.forward(params, self.probes)
        return actions.reshape(params.shape[0], -1)


class RandomProbesEmbedding(FingerprintEmbedding):
    """
    Fingerprinting with probe states drawn once and frozen (the thesis's closing suggestion, section 6).

    :param policy: The functional policy whose parameter vectors are embedded
    :param n_probes: Number of probe states
    :param probe_init: ``"normal"`` (standard normal) or ``"uniform"`` (uniform in [-1, 1])
    """

    def __init__(self, policy: FunctionalPolicy, n_probes: int = 512, probe_init: str = "normal") -> None:
        super().__init__(policy, n_probes=n_probes, probe_init=probe_init, learn_probes=False)
