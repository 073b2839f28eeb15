import numpy as np
import pytest
import torch as th

from sb3_pcvf.common.exploration import ParameterExplorer
from sb3_pcvf.common.functional_policy import FunctionalPolicy


def make_explorer(noise_std, epsilon=0.0, random_policy_prob=0.0):
    policy = FunctionalPolicy(obs_dim=3, action_dim=1, hidden_sizes=[64])
    return ParameterExplorer(policy, noise_std, epsilon, random_policy_prob), policy.init_params(1)[0]


def test_fixed_noise_std_perturbs_every_parameter_at_that_scale():
    explorer, params = make_explorer(0.1)
    stds = [float((explorer(params).params - params).std()) for _ in range(20)]
    np.testing.assert_allclose(stds, 0.1, rtol=0.15)


def test_noise_range_draws_a_log_uniform_scale_per_policy():
    th.manual_seed(0)
    explorer, params = make_explorer((0.01, 0.3))
    stds = np.array([float((explorer(params).params - params).std()) for _ in range(400)])
    assert stds.min() > 0.01 * 0.8 and stds.max() < 0.3 * 1.2
    # Log-uniform: half the draws below the geometric mean of the bounds
    assert 0.4 < np.mean(stds < np.sqrt(0.01 * 0.3)) < 0.6


def test_epsilon_one_explores_with_the_actor_itself():
    explorer, params = make_explorer((0.01, 0.3), epsilon=1.0)
    exploration = explorer(params)
    th.testing.assert_close(exploration.params, params)
    assert not exploration.fresh


def test_random_policy_prob_one_explores_with_fresh_networks_only():
    explorer, params = make_explorer(0.1, random_policy_prob=1.0)
    explorations = [explorer(params) for _ in range(5)]
    assert all(exploration.fresh for exploration in explorations)
    assert all(not th.allclose(exploration.params, params) for exploration in explorations)


@pytest.mark.parametrize("noise_std", [(0.3, 0.01), (0.0, 0.1), (0.1,), -0.1])
def test_bad_noise_std_names_the_option(noise_std):
    with pytest.raises(ValueError, match="noise_std"):
        make_explorer(noise_std)
