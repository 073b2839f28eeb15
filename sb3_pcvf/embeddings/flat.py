"""Flat and linear embeddings (thesis 4.1.1)."""

import torch as th
from torch import nn

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.validation import check_positive
from sb3_pcvf.embeddings.base import PolicyEmbedding


class FlatEmbedding(PolicyEmbedding):
    """
    The parameter vector itself (Parameter-Based Value Functions). Not invariant to permutations of
    hidden neurons; its size is the number of policy parameters.

    :param policy: The functional policy whose parameter vectors are embedded
    """

    @property
    def embedding_size(self) -> int:
        return self.policy.n_params

    def forward(self, params: th.Tensor) -> th.Tensor:
        return params


class LinearEmbedding(PolicyEmbedding):
    """
    A learned linear projection of the parameter vector to ``embedding_dim`` dimensions.

    :param policy: The functional policy whose parameter vectors are embedded
    :param embedding_dim: Size of the embedding
    """

    def __init__(self, policy: FunctionalPolicy, embedding_dim: int = 128) -> None:
        super().__init__(policy)
        check_positive("embedding_dim", embedding_dim, integer=True)
        self.projection = nn.Linear(policy.n_params, embedding_dim)

    @property
    def embedding_size(self) -> int:
        return self.projection.out_features

    def forward(self, params: th.Tensor) -> th.Tensor:
        return self.projection(params)
