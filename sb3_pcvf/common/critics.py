"""Policy-conditioned critics: MLPs over [state,] [action,] policy embedding."""

from typing import Optional

import torch as th
from torch import nn

from sb3_pcvf.embeddings import PolicyEmbedding


def make_mlp(input_dim: int, hidden_sizes: list[int], output_dim: int = 1) -> nn.Sequential:
    """
    :param input_dim: Input size
    :param hidden_sizes: Width of each hidden layer (ReLU after each)
    :param output_dim: Output size
    :return: The MLP
    """
    layers: list[nn.Module] = []
    for width in hidden_sizes:
        layers += [nn.Linear(input_dim, width), nn.ReLU()]
        input_dim = width
    layers.append(nn.Linear(input_dim, output_dim))
    return nn.Sequential(*layers)


class PolicyConditionedCritic(nn.Module):
    """
    ``V(s, phi(pi))``, ``Q(s, a, phi(pi))`` or ``V(phi(pi))``: an MLP over the concatenation of the
    state (if ``state_dim > 0``), the action (if ``action_dim > 0``) and the policy embedding. The
    embedding module is part of the critic, so its learnable parts train with the critic loss.

    :param embedding: Policy embedding
    :param state_dim: Size of the state input (0: none)
    :param action_dim: Size of the action input (0: none)
    :param hidden_sizes: Width of each hidden layer
    """

    def __init__(self, embedding: PolicyEmbedding, state_dim: int, action_dim: int, hidden_sizes: list[int]) -> None:
        super().__init__()
        self.embedding = embedding
        self.state_dim = state_dim
        self.action_dim = action_dim
        self.mlp = make_mlp(state_dim + action_dim + embedding.embedding_size, hidden_sizes)

    def forward(
        self,
        embeddings: th.Tensor,
        obs: Optional[th.Tensor] = None,
        actions: Optional[th.Tensor] = None,
    ) -> th.Tensor:
        """
        :param embeddings: Policy embeddings ``(N, D)``
        :param obs: States ``(N, state_dim)`` if the critic takes states
        :param actions: Actions in [-1, 1] ``(N, action_dim)`` if the critic takes actions
        :return: Values ``(N,)``
        """
        inputs = [tensor for tensor in (obs, actions) if tensor is not None]
        return self.mlp(th.cat([*inputs, embeddings], dim=1)).squeeze(-1)
