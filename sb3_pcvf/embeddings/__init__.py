"""Policy embeddings: maps from flat policy parameter vectors to critic inputs."""

import inspect
from typing import Any, Optional

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.validation import check_choice
from sb3_pcvf.embeddings.base import PolicyEmbedding
from sb3_pcvf.embeddings.fingerprint import FingerprintEmbedding, RandomProbesEmbedding
from sb3_pcvf.embeddings.flat import FlatEmbedding, LinearEmbedding
from sb3_pcvf.embeddings.neuron import NeuronEmbedding

EMBEDDINGS: dict[str, type[PolicyEmbedding]] = {
    "flat": FlatEmbedding,
    "linear": LinearEmbedding,
    "fingerprint": FingerprintEmbedding,
    "random_probes": RandomProbesEmbedding,
    "neuron": NeuronEmbedding,
}


def embedding_options(name: str) -> list[str]:
    """
    :param name: Embedding name
    :return: Names of the options ``embedding_kwargs`` accepts for it
    """
    return [param for param in inspect.signature(EMBEDDINGS[name].__init__).parameters if param not in ("self", "policy")]


def check_embedding(name: str, embedding_kwargs: Optional[dict[str, Any]]) -> None:
    """
    Raise a ``ValueError`` for an unknown embedding or option.

    :param name: Embedding name
    :param embedding_kwargs: Its options
    """
    check_choice("embedding", name, sorted(EMBEDDINGS))
    unknown = set(embedding_kwargs or {}) - set(embedding_options(name))
    if unknown:
        raise ValueError(
            f"embedding_kwargs has unknown options {sorted(unknown)} for embedding {name!r}; "
            f"accepted: {embedding_options(name)}"
        )


def make_embedding(name: str, policy: FunctionalPolicy, embedding_kwargs: Optional[dict[str, Any]] = None) -> PolicyEmbedding:
    """
    :param name: One of ``EMBEDDINGS``
    :param policy: The functional policy whose parameter vectors are embedded
    :param embedding_kwargs: Options of that embedding
    :return: The embedding module
    """
    check_embedding(name, embedding_kwargs)
    return EMBEDDINGS[name](policy, **(embedding_kwargs or {}))


__all__ = [
    "EMBEDDINGS",
    "FingerprintEmbedding",
    "FlatEmbedding",
    "LinearEmbedding",
    "NeuronEmbedding",
    "PolicyEmbedding",
    "RandomProbesEmbedding",
    "check_embedding",
    "make_embedding",
]
