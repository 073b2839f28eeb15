"""Pair critic and policy of Comparing PCAC (thesis 5.2)."""

from typing import Any, Optional

import torch as th
from torch import nn

from sb3_pcvf.common.critics import make_mlp
from sb3_pcvf.common.policies import PCVFPolicy
from sb3_pcvf.embeddings import PolicyEmbedding


class PairCritic(nn.Module):
    """
    The logit of the probability that the first (state, policy) earns a larger return than the
    second: an MLP ``h`` over ``[s_1, phi_1, s_2, phi_2]`` (``[phi_1, phi_2]`` without states).

    Antisymmetric version: ``logit = h(x_1, x_2) - h(x_2, x_1)``, so that swapping the pair negates
    the logit and ``sigmoid(logit(b, a)) = 1 - sigmoid(logit(a, b))`` holds for every input, not only
    after training; a pair and its mirror image then carry the same information, which makes
    mirroring the training batch unnecessary.

    :param embedding: Policy embedding, shared by both members of a pair
    :param state_dim: Size of each state input (0: compare policies only)
    :param hidden_sizes: Width of each hidden layer of ``h``
    :param antisymmetric: Whether to make the critic antisymmetric
    """

    def __init__(self, embedding: PolicyEmbedding, state_dim: int, hidden_sizes: list[int], antisymmetric: bool) -> None:
        super().__init__()
        self.embedding = embedding
        self.state_dim = state_dim
        self.antisymmetric = antisymmetric
        self.mlp = make_mlp(2 * (state_dim + embedding.embedding_size), hidden_sizes)

    def forward(
        self,
        embeddings_1: th.Tensor,
        embeddings_2: th.Tensor,
        obs_1: Optional[th.Tensor] = None,
        obs_2: Optional[th.Tensor] = None,
    ) -> th.Tensor:
        """
        :param embeddings_1: Embeddings of the first policies ``(N, D)``
        :param embeddings_2: Embeddings of the second policies ``(N, D)``
        :param obs_1: States of the first members ``(N, state_dim)`` if the critic takes states
        :param obs_2: States of the second members ``(N, state_dim)`` if the critic takes states
        :return: Logits ``(N,)`` that the first member earns more
        """
        first = embeddings_1 if obs_1 is None else th.cat([obs_1, embeddings_1], dim=1)
        second = embeddings_2 if obs_2 is None else th.cat([obs_2, embeddings_2], dim=1)
        logits = self.mlp(th.cat([first, second], dim=1)).squeeze(-1)
        if self.antisymmetric:
            # Two calls of the same shape rather than one of twice the rows: a row's result then does not
            # depend on the order of the pair, and swapping the pair negates the logit bit for bit
            logits = logits - self.mlp(th.cat([second, first], dim=1)).squeeze(-1)
        return logits


class ComparingPolicy(PCVFPolicy):
    """
    :class:`~sb3_pcvf.common.policies.PCVFPolicy` whose critic is a :class:`PairCritic`.

    :param args: Positional arguments of :class:`~sb3_pcvf.common.policies.PCVFPolicy`
    :param symmetric: Whether the pair critic is antisymmetric
    :param kwargs: Keyword arguments of :class:`~sb3_pcvf.common.policies.PCVFPolicy`
        (``value_input``: ``"state"`` or ``"start_state"``)
    """

    def __init__(self, *args: Any, symmetric: bool = False, **kwargs: Any) -> None:
        # Read by make_critic, which the parent constructor calls
        self.symmetric = symmetric
        super().__init__(*args, **kwargs)

    def make_critic(self, embedding: PolicyEmbedding) -> nn.Module:
        state_dim = 0 if self.value_input == "start_state" else self.functional_policy.obs_dim
        return PairCritic(embedding, state_dim=state_dim, hidden_sizes=self.net_arch["vf"], antisymmetric=self.symmetric)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(symmetric=self.symmetric)
        return data
