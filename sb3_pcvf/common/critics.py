"""
Policy-conditioned critics: MLPs over [state,] [action,] policy embedding.

Both critics share one interface (:class:`PolicyCritic`): they own the policy embedding, and their
``forward`` takes the embeddings of the distinct policies of a batch, ``(U, D)``, with each row
naming its policy by an index into them, so that a policy shared by many rows is embedded once.
"""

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


def select_rows(embeddings: th.Tensor, embedding_index: Optional[th.Tensor]) -> th.Tensor:
    """
    :param embeddings: Embeddings of distinct policies ``(U, ...)``
    :param embedding_index: Row ``i`` uses ``embeddings[embedding_index[i]]``; None: one row each
    :return: One entry per row ``(N, ...)``
    """
    return embeddings if embedding_index is None else embeddings[embedding_index]


class PolicyCritic(nn.Module):
    """
    Base of the policy-conditioned critics: it owns the policy embedding (whose learnable parts train
    with the critic loss) and knows which inputs it takes besides the embedding.

    :param embedding: Policy embedding
    :param state_dim: Size of the state input (0: none)
    :param action_dim: Size of the action input (0: none)
    """

    def __init__(self, embedding: PolicyEmbedding, state_dim: int, action_dim: int) -> None:
        super().__init__()
        self.embedding = embedding
        self.state_dim = state_dim
        self.action_dim = action_dim

    def embed(self, params: th.Tensor) -> th.Tensor:
        """
        :param params: Flat parameter vectors of distinct policies ``(U, P)``
        :return: Their embeddings ``(U, D)``, the first argument of ``forward``
        """
        return self.embedding(params)


class PolicyConditionedCritic(PolicyCritic):
    """
    ``V(s, phi(pi))``, ``Q(s, a, phi(pi))`` or ``V(phi(pi))``: an MLP over the concatenation of the
    state (if ``state_dim > 0``), the action (if ``action_dim > 0``) and the policy embedding.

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
        super().__init__(embedding, state_dim, action_dim)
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
        hidden = select_rows(self.embedding_layer(embeddings), embedding_index)
        inputs = [tensor for tensor in (obs, actions) if tensor is not None]
        if self.input_layer is not None:
            hidden = hidden + self.input_layer(th.cat(inputs, dim=1) if len(inputs) > 1 else inputs[0])
        return self.head(hidden).squeeze(-1)


class PairCritic(PolicyCritic):
    """
    The logit of the probability that the first (state, policy) earns a larger return than the
    second (Comparing PCAC, thesis 5.2): an MLP ``h`` over ``[s_1, phi_1, s_2, phi_2]``
    (``[phi_1, phi_2]`` without states).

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
        super().__init__(embedding, state_dim, action_dim=0)
        self.antisymmetric = antisymmetric
        self.mlp = make_mlp(2 * (state_dim + embedding.embedding_size), hidden_sizes)

    def forward(
        self,
        embeddings: th.Tensor,
        obs_1: Optional[th.Tensor] = None,
        obs_2: Optional[th.Tensor] = None,
        embedding_index_1: Optional[th.Tensor] = None,
        embedding_index_2: Optional[th.Tensor] = None,
    ) -> th.Tensor:
        """
        :param embeddings: Policy embeddings ``(U, D)``
        :param obs_1: States of the first members ``(N, state_dim)`` if the critic takes states
        :param obs_2: States of the second members ``(N, state_dim)`` if the critic takes states
        :param embedding_index_1: Row ``i``'s first member is the policy ``embeddings[embedding_index_1[i]]``;
            None: ``U == N``, one each
        :param embedding_index_2: The same for the second members
        :return: Logits ``(N,)`` that the first member earns more
        """
        first = select_rows(embeddings, embedding_index_1)
        second = select_rows(embeddings, embedding_index_2)
        if obs_1 is not None:
            first = th.cat([obs_1, first], dim=1)
        if obs_2 is not None:
            second = th.cat([obs_2, second], dim=1)
        logits = self.mlp(th.cat([first, second], dim=1)).squeeze(-1)
        if self.antisymmetric:
            # Two calls of the same shape rather than one of twice the rows: a row's result then does not
            # depend on the order of the pair, and swapping the pair negates the logit bit for bit
            logits = logits - self.mlp(th.cat([second, first], dim=1)).squeeze(-1)
        return logits
