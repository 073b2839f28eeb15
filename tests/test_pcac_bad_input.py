import re

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces

from sb3_pcvf import PCAC, PSSVF, ComparingPCAC
from sb3_pcvf.pcac import BootstrappedPCAC


class DictObsEnv(gym.Env):
    observation_space = spaces.Dict({"a": spaces.Box(-1, 1, (2,))})
    action_space = spaces.Box(-1, 1, (1,))

    def reset(self, *, seed=None, options=None):
        return self.observation_space.sample(), {}

    def step(self, action):
        return self.observation_space.sample(), 0.0, False, False, {}


class ImageObsEnv(DictObsEnv):
    observation_space = spaces.Box(0, 255, (16, 16, 3), dtype=np.uint8)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(value_input="action"), "value_input must be one of"),
        (dict(embedding="graph"), "embedding must be one of"),
        (dict(embedding_kwargs=dict(probes=3)), "unknown options"),
        (dict(embedding_kwargs=dict(n_probes=0)), "n_probes"),
        (dict(embedding="neuron", embedding_kwargs=dict(embedding_dim=0)), "embedding_dim"),
        (dict(embedding="linear", embedding_kwargs=dict(embedding_dim=-2)), "embedding_dim"),
        (dict(batch_size=0), "batch_size"),
        (dict(buffer_size=0), "buffer_size"),
        (dict(buffer_size=-5), "buffer_size"),
        (dict(n_actors=0), "n_actors"),
        (dict(noise_std=-0.1), "noise_std"),
        (dict(noise_std=(0.2, 0.1)), "noise_std as a range"),
        (dict(epsilon=1.5), "epsilon"),
        (dict(epsilon=-0.1), "epsilon"),
        (dict(random_policy_prob=2.0), "random_policy_prob"),
        (dict(random_policy_prob=-1e-3), "random_policy_prob"),
        (dict(epsilon=0.6, random_policy_prob=0.6), "epsilon \\+ random_policy_prob"),
        (dict(gamma=1.5), "gamma"),
        (dict(critic_steps=-1), "critic_steps"),
        (dict(train_freq=0), "train_freq's frequency must be > 0"),
        (dict(train_freq=(2, "rollout")), "train_freq's unit must be one of"),
        (dict(train_freq="episode"), "train_freq must be an int"),
        (dict(replay_sampling="prioritized"), "replay_sampling must be one of"),
        (dict(policy_kwargs=dict(net_arch=[64, 64])), "net_arch"),
    ],
)
def test_bad_options_name_the_option(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PCAC("MlpPolicy", "Pendulum-v1", **kwargs)


@pytest.mark.parametrize(
    "env, match",
    [
        ("CartPole-v1", "action space must be a continuous"),
        (DictObsEnv(), "observation space must be a flat"),
        (ImageObsEnv(), "observation space must be a flat"),
    ],
)
def test_unsupported_spaces(env, match):
    with pytest.raises(ValueError, match=match):
        PCAC("MlpPolicy", env)


def test_multi_discrete_actions_rejected():
    env = DictObsEnv()
    env.observation_space = spaces.Box(-1, 1, (2,))
    env.action_space = spaces.MultiDiscrete([2, 3])
    with pytest.raises(ValueError, match="action space must be a continuous"):
        PCAC("MlpPolicy", env)


@pytest.mark.parametrize(
    "low, high",
    [
        (-np.inf, np.inf),
        (0.0, np.inf),
        (-np.inf, 1.0),
        (np.array([-1.0, -1.0], np.float32), np.array([1.0, np.inf], np.float32)),
    ],
)
def test_unbounded_action_spaces_rejected(low, high):
    env = DictObsEnv()
    env.observation_space = spaces.Box(-1, 1, (2,))
    env.action_space = spaces.Box(low, high, (2,), dtype=np.float32)
    with pytest.raises(ValueError, match="action space must be bounded.*Box"):
        PCAC("MlpPolicy", env)


@pytest.mark.parametrize("value_input, rows_per_policy", [("state", 200), ("start_state", 1)])
def test_buffer_memory_estimate(value_input, rows_per_policy):
    model = PCAC("MlpPolicy", "Pendulum-v1", value_input=value_input, buffer_size=10_000)
    # 3-64-1 actor: 3 * 64 + 64 + 64 + 1 parameters, float32, plus two int64 counters per policy
    policy_bytes = 4 * 321 + 16
    # Rows: obs (3 float32) and target (float32) for State PCAC, the target alone for Start State; an int64 id each
    row_bytes = (16 if value_input == "state" else 4) + 8
    n_policies = 10_000 // rows_per_policy
    assert model.estimate_buffer_nbytes() == 10_000 * row_bytes + n_policies * policy_bytes


def test_a_buffer_larger_than_the_free_memory_warns():
    with pytest.warns(UserWarning, match="buffer_size=1000000000.*lower buffer_size"):
        model = PSSVF("MlpPolicy", "Pendulum-v1", buffer_size=10**9)
    # Nothing is allocated before the first rows arrive
    assert model.replay_buffer.nbytes == 0


@pytest.mark.parametrize(
    "algo_class, value_input, accepted",
    [
        (BootstrappedPCAC, "start_state", "('state', 'state_action')"),
        (ComparingPCAC, "state_action", "('state', 'start_state')"),
    ],
)
def test_each_class_names_the_value_inputs_it_accepts(algo_class, value_input, accepted):
    with pytest.raises(ValueError, match=re.escape(f"value_input must be one of {accepted}, got {value_input!r}")):
        algo_class("MlpPolicy", "Pendulum-v1", value_input=value_input)
