import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.type_aliases import TrainFreq, TrainFrequencyUnit

from sb3_pcvf import PCAC

TINY = dict(
    normalize_obs=False,
    warmup_episodes=0,
    policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
    embedding_kwargs=dict(n_probes=4),
    critic_steps=2,
    actor_steps=2,
)


@pytest.mark.parametrize("value_input", ["state", "start_state", "state_action"])
def test_save_load_predictions_and_parameters(tmp_path, value_input):
    model = PCAC("MlpPolicy", "Pendulum-v1", value_input=value_input, n_actors=2, **TINY, seed=0)
    model.learn(400)
    obs = model.get_env().observation_space.sample()[None].repeat(5, axis=0)
    actions, _ = model.predict(obs, deterministic=True)
    params = model.get_parameters()
    model.save(tmp_path / "model.zip")

    loaded = PCAC.load(tmp_path / "model.zip")
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], actions)
    assert loaded.value_input == value_input and loaded.n_actors == 2
    loaded_params = loaded.get_parameters()
    assert (
        set(loaded_params)
        == set(params)
        == {
            "policy",
            "policy.critic.optimizer",
            "policy.actors.0.optimizer",
            "policy.actors.1.optimizer",
        }
    )
    for key, value in params["policy"].items():
        th.testing.assert_close(loaded_params["policy"][key], value)
    assert loaded_params["policy.critic.optimizer"]["state"].keys() == params["policy.critic.optimizer"]["state"].keys()


def test_load_for_inference_allocates_no_buffer(tmp_path):
    model = PCAC("MlpPolicy", "Pendulum-v1", buffer_size=10_000_000, **TINY, seed=0)
    model.save(tmp_path / "model.zip")
    loaded = PCAC.load(tmp_path / "model.zip")
    assert loaded.replay_buffer.nbytes == 0


def test_learning_continues_after_load_with_buffer(tmp_path):
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.learn(400)
    model.save(tmp_path / "model.zip")
    model.save_replay_buffer(tmp_path / "buffer.pkl")

    loaded = PCAC.load(tmp_path / "model.zip", env=make_vec_env("Pendulum-v1"))
    loaded.load_replay_buffer(tmp_path / "buffer.pkl", truncate_last_traj=True)
    assert loaded.replay_buffer.size() == 400 and loaded.replay_buffer.n_policies == 2
    np.testing.assert_array_equal(
        loaded.replay_buffer.bank.get(loaded.replay_buffer.policy_ids[:400]),
        model.replay_buffer.bank.get(model.replay_buffer.policy_ids[:400]),
    )
    loaded.learn(400, reset_num_timesteps=False)
    assert loaded.num_timesteps == 800
    assert loaded.replay_buffer.size() == 800 and loaded.replay_buffer.n_policies == 4
    assert loaded._n_updates == 4


def test_load_converts_a_train_freq_given_as_a_tuple(tmp_path):
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.learn(200)
    model.save(tmp_path / "model.zip")

    # rl-zoo3 resumes a run by passing the yml's hyperparameters, train_freq as a tuple, to load()
    loaded = PCAC.load(tmp_path / "model.zip", env=make_vec_env("Pendulum-v1"), train_freq=(2, "episode"))
    assert loaded.train_freq == TrainFreq(2, TrainFrequencyUnit.EPISODE)
    loaded.learn(400, reset_num_timesteps=False)
    assert loaded._n_updates == 2


def test_consecutive_learn_calls_start_new_episodes():
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.learn(300)
    assert model.replay_buffer.size() == 200
    model.learn(200, reset_num_timesteps=False)
    # The half-finished episode is dropped, not continued: 2 complete episodes
    assert model.num_timesteps == 500 and model.replay_buffer.size() == 400 and model.replay_buffer.n_policies == 2


def test_load_replay_buffer_rejects_a_buffer_of_another_model(tmp_path):
    model = PCAC("MlpPolicy", "Pendulum-v1", value_input="start_state", **TINY, seed=0)
    model.learn(200)
    model.save_replay_buffer(tmp_path / "buffer.pkl")
    other = PCAC("MlpPolicy", "Pendulum-v1", value_input="state", **TINY, seed=0)
    with pytest.raises(ValueError, match="fields"):
        other.load_replay_buffer(tmp_path / "buffer.pkl")
