"""Neuron embedding (thesis 4.1.3)."""

import torch as th
from torch import nn

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.validation import check_choice, check_positive
from sb3_pcvf.embeddings.base import PolicyEmbedding

INPUT_INITS = ("xavier", "normal")


class NeuronEmbedding(PolicyEmbedding):
    """
    Imitates the policy's forward pass on neuron embeddings: each input neuron has a learnable vector
    of size ``embedding_dim``; a layer maps the vectors of its inputs to those of its outputs with the
    policy's own weights, plus the policy's bias times a learnable bias embedding of the layer; after
    each layer a translation network (``Linear(embedding_dim, embedding_dim)`` then ReLU, shared by all
    neurons of that layer) is applied to every vector, the output layer's included, as thesis 4.1.3
    describes it. The output neurons' vectors, concatenated, are the embedding (size
    ``action_dim * embedding_dim``). Invariant to permutations of hidden neurons.

    :param policy: The functional policy whose parameter vectors are embedded
    :param embedding_dim: Size of every neuron's vector
    :param input_init: ``"xavier"`` (Xavier uniform, as a linear layer) or ``"normal"`` (standard normal)
        initialisation of the input neuron vectors
    :param output_translation: Translate the output neurons' vectors too (the thesis). ``False``: no
        translation after the last layer, so that the output vectors stay linear in the last hidden
        ones (how sb3-pcvf 0.1.0 built it; ``load`` rebuilds the models it saved that way)
    """

    def __init__(
        self, policy: FunctionalPolicy, embedding_dim: int = 512, input_init: str = "xavier", output_translation: bool = True
    ) -> None:
        super().__init__(policy)
        check_positive("embedding_dim", embedding_dim, integer=True)
        check_choice("input_init", input_init, INPUT_INITS)
        self.embedding_dim = embedding_dim
        self.output_translation = output_translation
        self.input_embeddings = nn.Parameter(th.empty(policy.obs_dim, embedding_dim))
        if input_init == "xavier":
            nn.init.xavier_uniform_(self.input_embeddings)
        else:
            nn.init.normal_(self.input_embeddings)
        self.bias_embeddings = nn.Parameter(th.randn(policy.n_layers, embedding_dim) / embedding_dim**0.5)
        self.translations = nn.ModuleList(
            nn.Sequential(nn.Linear(embedding_dim, embedding_dim), nn.ReLU())
            for _ in range(policy.n_layers if output_translation else policy.n_layers - 1)
        )

    @property
    def embedding_size(self) -> int:
        return self.policy.action_dim * self.embedding_dim

    def forward(self, params: th.Tensor) -> th.Tensor:
        neurons = self.input_embeddings
        for index in range(self.policy.n_layers):
            weight, bias = self.policy.layer_params(params, index)
            # (B, out, in) @ (in, d) or (B, in, d) -> (B, out, d)
            neurons = weight @ neurons + bias[..., None] * self.bias_embeddings[index]
            if index < len(self.translations):
                neurons = self.translations[index](neurons)
        return neurons.reshape(params.shape[0], -1)
