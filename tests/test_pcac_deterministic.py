import numpy as np
import pytest
from stable_baselines3.common.env_util import make_vec_env

from sb3_pcvf import PCAC

TINY = dict(
    normalize_obs=False,
    warmup_episodes=0,
    policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
    embedding_kwargs=dict(n_probes=4),
    critic_steps=2,
    actor_steps=2,
)


def train(seed: int, **kwargs) -> PCAC:
    env = make_vec_env("Pendulum-v1", n_envs=2)
    model = PCAC("MlpPolicy", env, seed=seed, epsilon=0.2, random_policy_prob=0.2, **TINY, **kwargs)
    model.learn(800)
    return model


@pytest.mark.parametrize("replay_sampling", ["uniform", "recency"])
def test_same_seed_same_result(replay_sampling):
    first, second = train(3, replay_sampling=replay_sampling), train(3, replay_sampling=replay_sampling)
    obs = np.random.default_rng(0).normal(size=(10, 3)).astype(np.float32)
    np.testing.assert_array_equal(first.predict(obs)[0], second.predict(obs)[0])
    np.testing.assert_array_equal(first.actor.params.detach().numpy(), second.actor.params.detach().numpy())
    size = first.replay_buffer.size()
    assert size == second.replay_buffer.size() == 800
    np.testing.assert_array_equal(first.replay_buffer.data["target"][:size], second.replay_buffer.data["target"][:size])


def test_other_seed_other_result():
    obs = np.random.default_rng(0).normal(size=(10, 3)).astype(np.float32)
    assert not np.array_equal(train(3).predict(obs)[0], train(4).predict(obs)[0])
