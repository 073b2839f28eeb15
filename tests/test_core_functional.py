import numpy as np
import pytest
import torch as th
from torch.nn.utils import parameters_to_vector

from sb3_pcvf.common.functional_policy import FunctionalPolicy


@pytest.mark.parametrize("hidden_sizes", [[], [8], [16, 8]])
def test_functional_policy_equals_module_forward(hidden_sizes):
    policy = FunctionalPolicy(obs_dim=5, action_dim=3, hidden_sizes=hidden_sizes)
    module = policy.make_module()
    params = parameters_to_vector(module.parameters()).detach()
    assert params.shape == (policy.n_params,)
    obs = th.randn(7, 5)
    th.testing.assert_close(policy.forward(params, obs), module(obs))
    actions = policy.forward(params.numpy(), obs.numpy())
    np.testing.assert_allclose(actions, module(obs).detach().numpy(), rtol=1e-5, atol=1e-6)


def test_batched_forward_on_shared_and_own_inputs():
    policy = FunctionalPolicy(obs_dim=4, action_dim=2, hidden_sizes=[6, 5])
    params = policy.init_params(3)
    shared_obs = th.randn(9, 4)
    own_obs = th.randn(3, 9, 4)
    shared = policy.forward(params, shared_obs)
    own = policy.forward(params, own_obs)
    assert shared.shape == own.shape == (3, 9, 2)
    for index in range(3):
        th.testing.assert_close(shared[index], policy.forward(params[index], shared_obs))
        th.testing.assert_close(own[index], policy.forward(params[index], own_obs[index]))
    np.testing.assert_allclose(policy.forward(params.numpy(), own_obs.numpy()), own.numpy(), rtol=1e-5, atol=1e-6)


def test_forward_is_differentiable_in_params():
    policy = FunctionalPolicy(obs_dim=3, action_dim=1, hidden_sizes=[4])
    params = policy.init_params(2).requires_grad_(True)
    policy.forward(params, th.randn(5, 3)).sum().backward()
    assert params.grad is not None and params.grad.shape == params.shape
    assert th.all(params.grad.abs().sum(dim=1) > 0)


def test_init_params_follow_linear_default_bounds():
    policy = FunctionalPolicy(obs_dim=16, action_dim=2, hidden_sizes=[4])
    params = policy.init_params(50)
    first_weight, first_bias = policy.layer_params(params, 0)
    second_weight, _ = policy.layer_params(params, 1)
    assert first_weight.abs().max() <= 1 / 4 and first_bias.abs().max() <= 1 / 4
    assert second_weight.abs().max() <= 1 / 2
    # Uniform on +-bound: the spread reaches close to the bound
    assert first_weight.abs().max() > 0.2 and second_weight.abs().max() > 0.4


@pytest.mark.parametrize("hidden_sizes", [[], [6], [6, 5]])
@pytest.mark.parametrize("action_dim", [1, 2])
@pytest.mark.parametrize("grad_params, grad_obs", [(True, True), (True, False), (False, True)])
def test_shared_inputs_backward_equals_one_policy_at_a_time(hidden_sizes, action_dim, grad_params, grad_obs):
    # The batched forward on shared inputs has a hand-written backward; the one-policy path uses autograd's
    policy = FunctionalPolicy(obs_dim=3, action_dim=action_dim, hidden_sizes=hidden_sizes)
    params = policy.init_params(4).double().requires_grad_(grad_params)
    obs = th.randn(9, 3, dtype=th.float64).requires_grad_(grad_obs)
    weights = th.randn(4, 9, action_dim, dtype=th.float64)
    inputs = [tensor for tensor in (params, obs) if tensor.requires_grad]
    grads = th.autograd.grad((policy.forward(params, obs) * weights).sum(), inputs)
    one_at_a_time = sum((policy.forward(params[index], obs) * weights[index]).sum() for index in range(4))
    for grad, expected in zip(grads, th.autograd.grad(one_at_a_time, inputs)):
        th.testing.assert_close(grad, expected)
    assert th.autograd.gradcheck(policy.forward, (params, obs))
