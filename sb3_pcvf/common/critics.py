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

    The first layer is kept as two blocks, one for the embedding and one for state and action, so
    that each distinct embedding is projected once however many rows share it (the actor update
    evaluates one embedding on a whole batch of states). Both blocks are initialised like the single
    ``nn.Linear`` over the concatenation.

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
        n_inputs = state_dim + action_dim
        width = hidden_sizes[0] if hidden_sizes else 1
        self.embedding_layer = nn.Linear(embedding.embedding_size, width)
        self.input_layer = nn.Linear(n_inputs, width, bias=False) if n_inputs else None
        bound = 1.0 / (n_inputs + embedding.embedding_size) ** 0.5
        for layer in (self.embedding_layer, self.input_layer):
            if layer is not None:
                for param in layer.parameters():
                    nn.init.uniform_(param, -bound, bound)
        # ReLU after the first layer, then the other layers; no hidden layer: the first layer is the output
        self.head = nn.Sequential(nn.ReLU(), make_mlp(width, hidden_sizes[1:])) if hidden_sizes else nn.Identity()

    def forward(
        self,
        embeddings: th.Tensor,
        obs: Optional[th.Tensor] = None,
        actions: Optional[th.Tensor] = None,
        embedding_index: Optional[th.Tensor] = None,
    ) -> th.Tensor:
        """
        :param embeddings: Policy embeddings ``(U, D)``
        :param obs: States ``(N, state_dim)`` if the critic takes states
        :param actions: Actions in [-1, 1] ``(N, action_dim)`` if the critic takes actions
        :param embedding_index: Row ``i`` uses ``embeddings[embedding_index[i]]``; None: ``U == N``, one each
        :return: Values ``(N,)``
        """
        hidden = self.embedding_layer(embeddings)
        if embedding_index is not None:
            hidden = hidden[embedding_index]
        inputs = [tensor for tensor in (obs, actions) if tensor is not None]
        if self.input_layer is not None:
            hidden = hidden + self.input_layer(th.cat(inputs, dim=1) if len(inputs) > 1 else inputs[0])
        return self.head(hidden).squeeze(-1)
