"""Common interface of policy embeddings."""

import torch as th
from torch import nn

from sb3_pcvf.common.functional_policy import FunctionalPolicy


class PolicyEmbedding(nn.Module):
    """
    Maps a batch of flat policy parameter vectors ``(B, P)`` to embeddings ``(B, embedding_size)``.
    Learnable parts are trained with the critic, whose module owns the embedding.

    :param policy: The functional policy whose parameter vectors are embedded
    """

    def __init__(self, policy: FunctionalPolicy) -> None:
        super().__init__()
        self.policy = policy

    @property
    def embedding_size(self) -> int:
        """Length of one embedding."""
        raise NotImplementedError

    def forward(self, params: th.Tensor) -> th.Tensor:
        """
        :param params: Flat parameter vectors ``(B, P)``
        :return: Embeddings ``(B, embedding_size)``
        """
        raise NotImplementedError
