import pytest
import torch as th

from sb3_pcvf.common.critics import PairCritic, PolicyConditionedCritic
from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.embeddings import make_embedding

POLICY = FunctionalPolicy(obs_dim=3, action_dim=2, hidden_sizes=[5])


@pytest.mark.parametrize("state_dim, action_dim", [(3, 0), (3, 2), (0, 0)])
@pytest.mark.parametrize("hidden_sizes", [[], [8], [8, 6]])
def test_critic_is_an_mlp_over_the_concatenation(state_dim, action_dim, hidden_sizes):
    critic = PolicyConditionedCritic(
        make_embedding("fingerprint", POLICY, {"n_probes": 4}), state_dim, action_dim, hidden_sizes
    )
    embeddings = th.randn(6, critic.embedding.embedding_size)
    obs = th.randn(6, 3) if state_dim else None
    actions = th.randn(6, 2) if action_dim else None
    # The same function written as one linear layer over [obs, actions, embedding]
    inputs = th.cat([tensor for tensor in (obs, actions, embeddings) if tensor is not None], dim=1)
    blocks = [critic.input_layer.weight] if critic.input_layer is not None else []
    weight = th.cat([*blocks, critic.embedding_layer.weight], dim=1)
    hidden = inputs @ weight.T + critic.embedding_layer.bias
    expected = critic.head(hidden).squeeze(-1)
    values = critic(embeddings, obs=obs, actions=actions)
    assert values.shape == (6,)
    th.testing.assert_close(values, expected)


def test_embedding_index_equals_repeated_embeddings():
    critic = PolicyConditionedCritic(make_embedding("flat", POLICY), 3, 0, [8])
    embeddings = th.randn(2, POLICY.n_params)
    index = th.tensor([0, 1, 1, 0, 1])
    obs = th.randn(5, 3)
    th.testing.assert_close(critic(embeddings, obs=obs, embedding_index=index), critic(embeddings[index], obs=obs))


@pytest.mark.parametrize("state_dim", [3, 0])
@pytest.mark.parametrize("antisymmetric", [True, False])
def test_pair_critic_indexes_distinct_embeddings(state_dim, antisymmetric):
    critic = PairCritic(make_embedding("flat", POLICY), state_dim, [8], antisymmetric)
    params = th.randn(3, POLICY.n_params)
    embeddings = critic.embed(params)
    first, second = th.tensor([0, 2, 1, 0]), th.tensor([1, 1, 2, 2])
    obs = {"obs_1": th.randn(4, 3), "obs_2": th.randn(4, 3)} if state_dim else {}
    indexed = critic(embeddings, embedding_index_1=first, embedding_index_2=second, **obs)
    # Rows of the concatenation [s_1, phi_1, s_2, phi_2] through the MLP, the second term swapped if antisymmetric
    members = [embeddings[first], embeddings[second]]
    if state_dim:
        members = [th.cat([obs["obs_1"], members[0]], dim=1), th.cat([obs["obs_2"], members[1]], dim=1)]
    expected = critic.mlp(th.cat(members, dim=1)).squeeze(-1)
    if antisymmetric:
        expected = expected - critic.mlp(th.cat(members[::-1], dim=1)).squeeze(-1)
    th.testing.assert_close(indexed, expected)
    assert indexed.shape == (4,)
