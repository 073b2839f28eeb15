import pytest
import torch as th

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.embeddings import EMBEDDINGS, make_embedding

POLICY = FunctionalPolicy(obs_dim=3, action_dim=2, hidden_sizes=[6, 5])
KWARGS = {
    "flat": {},
    "linear": {"embedding_dim": 7},
    "fingerprint": {"n_probes": 4},
    "random_probes": {"n_probes": 4},
    # 16 units per translation network: with 5, about 1% of random initialisations leave one layer's units
    # all dead, and the embedding then has no gradient
    "neuron": {"embedding_dim": 16},
}
SIZES = {"flat": POLICY.n_params, "linear": 7, "fingerprint": 8, "random_probes": 8, "neuron": 32}


def permute_hidden_neurons(params: th.Tensor, generator: th.Generator) -> th.Tensor:
    """The same network with the neurons of every hidden layer reordered."""
    pieces = []
    previous = None
    for index in range(POLICY.n_layers):
        weight, bias = POLICY.layer_params(params, index)
        if previous is not None:
            weight = weight[:, previous]
        if index < POLICY.n_layers - 1:
            order = th.randperm(weight.shape[0], generator=generator)
            weight, bias, previous = weight[order], bias[order], order
        pieces += [weight.reshape(-1), bias]
    return th.cat(pieces)


def test_every_embedding_is_tested():
    assert set(KWARGS) == set(EMBEDDINGS)


@pytest.mark.parametrize("name", sorted(EMBEDDINGS))
def test_embedding_shape_and_gradients(name):
    th.manual_seed(0)
    embedding = make_embedding(name, POLICY, KWARGS[name])
    params = POLICY.init_params(4).requires_grad_(True)
    embeddings = embedding(params)
    assert embeddings.shape == (4, embedding.embedding_size) == (4, SIZES[name])
    embeddings.square().sum().backward()
    assert params.grad is not None and th.all(params.grad.abs().sum(dim=1) > 0)
    learnable = [param for param in embedding.parameters()]
    assert all(param.grad is not None for param in learnable)
    if name == "random_probes":
        assert learnable == [] and not embedding.probes.requires_grad


@pytest.mark.parametrize("name", ["fingerprint", "random_probes", "neuron"])
def test_behavioural_embeddings_are_invariant_to_neuron_permutations(name):
    embedding = make_embedding(name, POLICY, KWARGS[name])
    params = POLICY.init_params(1)[0]
    permuted = permute_hidden_neurons(params, th.Generator().manual_seed(0))
    assert not th.allclose(params, permuted)
    obs = th.randn(10, 3)
    th.testing.assert_close(POLICY.forward(permuted, obs), POLICY.forward(params, obs))
    th.testing.assert_close(embedding(permuted[None]), embedding(params[None]), rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("name", ["flat", "linear"])
def test_parameter_embeddings_are_not_permutation_invariant(name):
    embedding = make_embedding(name, POLICY, KWARGS[name])
    params = POLICY.init_params(1)[0]
    permuted = permute_hidden_neurons(params, th.Generator().manual_seed(0))
    assert not th.allclose(embedding(permuted[None]), embedding(params[None]))


def test_fingerprint_is_the_policy_response_at_its_probes():
    embedding = make_embedding("fingerprint", POLICY, {"n_probes": 4})
    params = POLICY.init_params(2)
    expected = th.stack([POLICY.forward(params[index], embedding.probes).reshape(-1) for index in range(2)])
    th.testing.assert_close(embedding(params), expected)


@pytest.mark.parametrize(
    "name, kwargs, match",
    [
        ("fingerprint", {"n_probes": 0}, "n_probes"),
        ("fingerprint", {"probe_init": "zeros"}, "probe_init"),
        ("neuron", {"embedding_dim": -1}, "embedding_dim"),
        ("neuron", {"input_init": "zeros"}, "input_init"),
        ("linear", {"embedding_dim": 0}, "embedding_dim"),
        ("flat", {"n_probes": 3}, "unknown options"),
        ("graph", {}, "embedding must be one of"),
    ],
)
def test_bad_embedding_options(name, kwargs, match):
    with pytest.raises(ValueError, match=match):
        make_embedding(name, POLICY, kwargs)


def scale_output_layer(params: th.Tensor, factor: float) -> th.Tensor:
    """The same network with the last layer's weights and bias multiplied by ``factor``."""
    scaled = params.clone()
    n_last = POLICY.hidden_sizes[-1] * POLICY.action_dim + POLICY.action_dim
    scaled[:, -n_last:] *= factor
    return scaled


@pytest.mark.parametrize("output_translation", [True, False])
def test_neuron_embedding_translates_the_output_layer_as_the_thesis(output_translation):
    th.manual_seed(0)
    embedding = make_embedding("neuron", POLICY, {**KWARGS["neuron"], "output_translation": output_translation})
    assert len(embedding.translations) == (POLICY.n_layers if output_translation else POLICY.n_layers - 1)
    params = POLICY.init_params(8)
    with th.no_grad():
        doubled, plain = embedding(scale_output_layer(params, 2.0)), embedding(params)
    if output_translation:
        # The output vectors went through a ReLU network: not linear in the last layer's parameters
        assert th.all(plain >= 0) and not th.allclose(doubled, 2 * plain)
    else:
        th.testing.assert_close(doubled, 2 * plain)
