"""Observation statistics of the warm-up, frozen inside the algorithm, and the warm-up itself."""

import json
import zipfile

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.type_aliases import TrainFreq, TrainFrequencyUnit

from sb3_pcvf import PAVF, PCAC, ComparingPCAC, NStepPCAC
from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.normalization import ObservationNormalizer

TINY = dict(policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), critic_steps=2, actor_steps=2)
PROBES = dict(embedding_kwargs=dict(n_probes=4))


class RecordObservations(gym.Wrapper):
    """Keeps every raw observation the agent is given and every action it sends."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.observations: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self.observations.append(obs)
        return obs, info

    def step(self, action):
        self.actions.append(np.array(action))
        obs, reward, terminated, truncated, info = self.env.step(action)
        self.observations.append(obs)
        return obs, reward, terminated, truncated, info


def test_normalizer_statistics_and_folding():
    rng = np.random.default_rng(0)
    obs = rng.normal([3.0, -2.0, 1.0], [1.0, 5.0, 0.1], size=(500, 3))
    normalizer = ObservationNormalizer(3)
    np.testing.assert_array_equal(normalizer.normalize_numpy(obs[:5]), obs[:5].astype(np.float32))
    for chunk in np.array_split(obs, 7):
        normalizer.update(chunk)
    normalizer.freeze()
    np.testing.assert_allclose(normalizer.mean.numpy(), obs.mean(axis=0), rtol=1e-5)
    np.testing.assert_allclose(normalizer.std.numpy(), obs.std(axis=0), rtol=1e-5)
    normalizer.update(obs + 100.0)
    np.testing.assert_allclose(normalizer.mean.numpy(), obs.mean(axis=0), rtol=1e-5)
    # A policy of raw observations, folded, acts identically on normalised ones
    policy = FunctionalPolicy(3, 2, [8, 8])
    params = policy.init_params(4).numpy()
    folded = normalizer.fold_into_policies(policy, params)
    raw_actions = policy.forward(params, obs.astype(np.float32))
    np.testing.assert_allclose(policy.forward(folded, normalizer.normalize_numpy(obs)), raw_actions, atol=1e-5)
    assert not np.allclose(policy.forward(params, normalizer.normalize_numpy(obs)), raw_actions, atol=1e-3)


@pytest.mark.parametrize(
    "algo_class, options",
    [(PCAC, dict(value_input="state", **PROBES)), (NStepPCAC, dict(n_steps=50, **PROBES)), (PAVF, {})],
)
def test_warm_up_then_frozen_statistics(algo_class, options):
    recorder = RecordObservations(gym.make("Pendulum-v1"))
    model = algo_class(
        "MlpPolicy", make_vec_env(lambda: recorder), normalize_obs=True, warmup_episodes=2, **TINY, **options, seed=0
    )
    updates = []
    train = model.train
    model.train = lambda: (updates.append(model.num_timesteps), train())  # type: ignore[method-assign]
    model.learn(400)
    # Warm-up: two episodes of fresh networks, no update before the second ends; the statistics of what they saw
    assert updates == [400] and model.in_warmup is False
    normalizer = model.policy.obs_normalizer
    # The observations acted on: each episode's 200, without the first episode's terminal observation
    seen = np.delete(np.array(recorder.observations[:401]), 200, axis=0)
    np.testing.assert_allclose(normalizer.mean.numpy(), seen.mean(axis=0), rtol=1e-4, atol=1e-6)
    np.testing.assert_allclose(normalizer.std.numpy(), seen.std(axis=0), rtol=1e-4)
    # The warm-up rows are rewritten in the normalised space, with policies that act as they did
    buffer = model.replay_buffer
    rows = buffer.data["obs"][: buffer.size()]
    params = buffer.bank.get(buffer.policy_ids[: buffer.size()])
    if algo_class is NStepPCAC:
        np.testing.assert_allclose(rows, normalizer.normalize_numpy(seen[::50]), atol=1e-5)
        return
    np.testing.assert_allclose(rows, normalizer.normalize_numpy(seen), atol=1e-5)
    actions = model.functional_policy.forward(params, rows[:, None, :])[:, 0]
    np.testing.assert_allclose(actions * 2.0, np.array(recorder.actions[:400]), atol=1e-4)
    # Then training starts, on normalised observations
    model.learn(200, reset_num_timesteps=False)
    assert len(updates) == 1 + (4 if algo_class is NStepPCAC else 1)


def test_predict_normalises_and_survives_save_load(tmp_path):
    model = PCAC("MlpPolicy", "Pendulum-v1", normalize_obs=True, warmup_episodes=1, **TINY, **PROBES, seed=0)
    model.learn(400)
    obs = np.stack([model.observation_space.sample() for _ in range(8)])
    actions, _ = model.predict(obs, deterministic=True)
    normalizer = model.policy.obs_normalizer
    with th.no_grad():
        expected = model.actor(th.as_tensor(normalizer.normalize_numpy(obs))).numpy() * 2.0
    np.testing.assert_allclose(actions, expected, atol=1e-6)
    model.save(tmp_path / "model.zip")
    loaded = PCAC.load(tmp_path / "model.zip")
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], actions)
    assert loaded.policy.obs_normalizer.is_frozen and loaded.in_warmup is False


def test_warm_up_resumes_after_save_load(tmp_path):
    model = ComparingPCAC("MlpPolicy", "Pendulum-v1", normalize_obs=True, warmup_episodes=3, **TINY, **PROBES, seed=0)
    model.learn(400)
    assert model.in_warmup and model._warmup_episodes_done == 2
    model.save(tmp_path / "model.zip")
    loaded = ComparingPCAC.load(tmp_path / "model.zip", env=make_vec_env("Pendulum-v1"))
    th.testing.assert_close(loaded.policy.obs_normalizer.running_mean, model.policy.obs_normalizer.running_mean)
    loaded.learn(200, reset_num_timesteps=False)
    assert not loaded.in_warmup and loaded.policy.obs_normalizer.is_frozen
    assert float(loaded.policy.obs_normalizer.running_count) == 600


def as_saved_by_0_1_0(path, destination, embedding_kwargs_dropped=()):
    """
    Rewrite a zip as sb3-pcvf 0.1.0 saved it: without the attributes that did not exist then.

    :param path: A zip saved now
    :param destination: Where to write the older zip
    :param embedding_kwargs_dropped: Options of ``embedding_kwargs`` that did not exist then
    """
    with zipfile.ZipFile(path) as archive:
        files = {name: archive.read(name) for name in archive.namelist()}
    data = json.loads(files["data"])
    for name in (
        "normalize_obs",
        "warmup_episodes",
        "_warmup_episodes_done",
        "_algorithm_name",
        "train_freq",
        "_collected_since_training",
    ):
        del data[name]
    for name in embedding_kwargs_dropped:
        del data["embedding_kwargs"][name]
    files["data"] = json.dumps(data).encode()
    with zipfile.ZipFile(destination, "w") as archive:
        for name, content in files.items():
            archive.writestr(name, content)


def test_models_saved_before_the_options_load_as_they_trained(tmp_path):
    old_options = dict(normalize_obs=False, warmup_episodes=0)
    model = PCAC("MlpPolicy", "Pendulum-v1", **old_options, **TINY, **PROBES, seed=0).learn(200)
    model.save(tmp_path / "model.zip")
    as_saved_by_0_1_0(tmp_path / "model.zip", tmp_path / "old.zip")
    loaded = PCAC.load(tmp_path / "old.zip")
    assert loaded.normalize_obs is False and loaded.policy.obs_normalizer is None
    # It trained with a phase after every episode
    assert loaded.train_freq == TrainFreq(1, TrainFrequencyUnit.EPISODE) and loaded._collected_since_training == 0
    obs = np.stack([model.observation_space.sample() for _ in range(4)])
    np.testing.assert_array_equal(loaded.predict(obs)[0], model.predict(obs)[0])


def test_neuron_models_of_0_1_0_load_without_the_output_translation(tmp_path):
    # 0.1.0 built the neuron embedding without a translation after the output layer
    embedding_kwargs = dict(embedding_dim=8, output_translation=False)
    model = PCAC(
        "MlpPolicy",
        "Pendulum-v1",
        embedding="neuron",
        embedding_kwargs=embedding_kwargs,
        normalize_obs=False,
        warmup_episodes=0,
        **TINY,
        seed=0,
    ).learn(200)
    model.save(tmp_path / "model.zip")
    as_saved_by_0_1_0(tmp_path / "model.zip", tmp_path / "old.zip", embedding_kwargs_dropped=("output_translation",))
    loaded = PCAC.load(tmp_path / "old.zip")
    assert loaded.policy.critic.embedding.output_translation is False
    params = model.policy.actor_params().detach()
    th.testing.assert_close(loaded.policy.critic.embed(params), model.policy.critic.embed(params))
    # A neuron model saved now keeps the translation it was built with
    current = PCAC("MlpPolicy", "Pendulum-v1", embedding="neuron", embedding_kwargs=dict(embedding_dim=8), **TINY, seed=0)
    current.save(tmp_path / "current.zip")
    assert PCAC.load(tmp_path / "current.zip").policy.critic.embedding.output_translation is True


@pytest.mark.parametrize(
    "options, match",
    [(dict(normalize_obs=True, warmup_episodes=0), "warmup_episodes >= 1"), (dict(warmup_episodes=-1), "warmup_episodes")],
)
def test_bad_warm_up_options(options, match):
    with pytest.raises(ValueError, match=match):
        PCAC("MlpPolicy", "Pendulum-v1", **options)
