"""Fast checks of the embedding studies under benchmarks/embeddings/."""

import numpy as np
import pytest
import torch as th
from stable_baselines3 import TD3
from torch.nn.utils import vector_to_parameters

from benchmarks.embeddings import datasets, probes, reconstruction, scalability, summary, zero_shot
from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.embeddings import make_embedding


@pytest.mark.parametrize("embedding", scalability.EMBEDDINGS)
@pytest.mark.parametrize("shape", [(8, 4, 2, 64), (3, 1, 1, 16), (17, 6, 3, 32)])
@pytest.mark.parametrize("size", [5, 124])
def test_closed_form_counts_match_modules(embedding, shape, size):
    counted, _ = scalability.module_count(embedding, size, *shape)
    assert counted == scalability.closed_form(embedding, size, *shape)
    # the meta-device count is the count of a real (CPU) module
    policy = FunctionalPolicy(shape[0], shape[1], [shape[3]] * shape[2])
    kwargs = {scalability.SIZE_OPTION[embedding]: size} if embedding in scalability.SIZE_OPTION else {}
    module = make_embedding(embedding, policy, kwargs)
    assert counted == sum(param.numel() for param in module.parameters() if param.requires_grad)


def test_scalability_reference_point():
    assert scalability.policy_params(8, 4, 2, 64) == 4996 == FunctionalPolicy(8, 4, [64, 64]).n_params
    assert scalability.closed_form("linear", 124, 8, 4, 2, 64) == 4996 * 124 + 124
    assert scalability.closed_form("fingerprint", 124, 8, 4, 2, 64) == 992
    rows = scalability.sweep()
    assert all(row["learnable_params"] == row["closed_form"] for row in rows)
    fingerprint = {row["learnable_params"] for row in rows if row["embedding"] == "fingerprint" and row["varied"] != "size"}
    assert fingerprint == {992}  # independent of the policy's depth and width


def test_split_is_by_policy():
    is_val = datasets.split_by_policy(40, 0.2, seed=0)
    assert is_val.sum() == 8
    np.testing.assert_array_equal(is_val, datasets.split_by_policy(40, 0.2, seed=0))
    assert not np.array_equal(is_val, datasets.split_by_policy(40, 0.2, seed=1))
    dataset = datasets.generate_random(0, (3, 1, 40, 5))
    val_rows = is_val[dataset.policy]
    assert set(dataset.policy[val_rows]).isdisjoint(dataset.policy[~val_rows])


def test_random_dataset_round_trip(tmp_path):
    dataset = datasets.generate_random(0, (4, 2, 6, 10))
    assert dataset.params.shape == (6, dataset.functional_policy.n_params)
    assert dataset.obs.shape == (60, 4) and dataset.actions.shape == (60, 2)
    expected = dataset.functional_policy.forward(dataset.params[dataset.policy[:, None]][:, 0], dataset.obs[:, None])[:, 0]
    np.testing.assert_allclose(dataset.actions, expected, atol=1e-5)
    datasets.save_dataset(dataset, tmp_path / "random.npz")
    loaded = datasets.load_dataset(tmp_path / "random.npz")
    np.testing.assert_array_equal(loaded.params, dataset.params)
    assert (loaded.obs_dim, loaded.action_dim) == (4, 2)


def test_td3_dataset_saves_and_reinitialises(monkeypatch):
    # 600 steps, no learning (learning_starts 1000): policies at 150 and 300 are equal; re-initialised at 300
    monkeypatch.setitem(datasets.TD3_SETTINGS, "pendulum", ("Pendulum-v1", 600, 300, 150, 2, 20))
    dataset = datasets.generate_td3("pendulum", seed=0)
    np.testing.assert_array_equal(dataset.path, [0, 0, 1, 1])
    np.testing.assert_array_equal(dataset.params[0], dataset.params[1])
    assert not np.allclose(dataset.params[1], dataset.params[2])
    assert len(dataset.obs) == 4 * 2 * 20
    # the recorded actions are those of TD3's actor network with the saved parameters
    actor = TD3("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=dict(pi=[64], qf=[8]))).actor.mu
    vector_to_parameters(th.as_tensor(dataset.params[2]), actor.parameters())
    rows = dataset.policy == 2
    with th.no_grad():
        np.testing.assert_allclose(actor(th.as_tensor(dataset.obs[rows])).numpy(), dataset.actions[rows], atol=1e-5)


def test_embedding_kwargs_give_matched_sizes():
    policy = FunctionalPolicy(17, 6, [64])
    for name in reconstruction.EMBEDDINGS:
        embedding = make_embedding(name, policy, reconstruction.embedding_kwargs(name, 132, 6))
        assert embedding.embedding_size == 132
    with pytest.raises(ValueError, match="multiple"):
        reconstruction.embedding_kwargs("fingerprint", 130, 6)


@pytest.mark.parametrize("embedding", reconstruction.EMBEDDINGS)
def test_reconstruction_learns(embedding):
    dataset = datasets.generate_random(0, (3, 1, 20, 50))
    is_val = datasets.split_by_policy(20, 0.2, seed=0)
    curves, final = reconstruction.train_reconstruction(dataset, is_val, embedding, 16, [32], 3e-3, 64, 150, 50, seed=0)
    assert [row["step"] for row in curves if row["split"] == "train"] == [0, 50, 100, 150]
    train = [row["loss"] for row in curves if row["split"] == "train"]
    assert train[-1] < train[0]
    assert set(final) == {"train", "val"}
    assert all(np.isfinite(value) and value > 0 for pair in final.values() for value in pair)


def test_near_circle():
    states = np.array([[1.0, 0.0, 3.0], [0.0, 1.05, 0.0], [0.5, 0.5, 0.0], [2.0, 0.0, 0.0]])
    np.testing.assert_array_equal(probes.near_circle(states), [True, True, False, False])


def test_probe_runs(tmp_path):
    learned = probes.run("fingerprint-10", 0, 400, 1, tmp_path)
    frozen = probes.run("random_probes-10", 0, 400, 1, tmp_path)
    neuron = probes.run("neuron-normal", 0, 400, 1, tmp_path)
    assert learned["n_probes"] == frozen["n_probes"] == 10 and neuron["n_probes"] == 124
    assert learned["mean_shift"] > 0 and frozen["mean_shift"] == 0
    with np.load(tmp_path / "probes" / "fingerprint-10_seed0_400.npz") as data:
        assert data["before"].shape == data["after"].shape == (10, 3)
    probes.plot(tmp_path, 400)
    assert (tmp_path / "probes_400.png").exists()


def test_probes_of_a_saved_model_and_its_initial_probes(tmp_path):
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf.zoo import PCVF_ALGOS

    model = PCVF_ALGOS["cmp_ss_pcac"]("MlpPolicy", make_vec_env("Pendulum-v1", seed=3), seed=3, embedding_kwargs=dict(n_probes=6), normalize_obs=False, warmup_episodes=0,
                                      policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])))  # fmt: skip
    initial = probes.probe_states(model.critic.embedding)
    model.learn(1000)
    model.save(tmp_path / "model.zip")
    row = probes.run_saved("cmp-run", "cmp_ss_pcac", tmp_path / "model.zip", 1, tmp_path)
    with np.load(tmp_path / "probes" / "cmp-run_seed3_1000.npz") as data:
        np.testing.assert_array_equal(data["before"], initial)
        np.testing.assert_array_equal(data["after"], probes.probe_states(model.critic.embedding))
    assert not np.array_equal(initial, probes.probe_states(model.critic.embedding))
    assert row["config"] == "cmp-run" and row["seed"] == 3 and row["env_steps"] == 1000 and row["wall_s"] == ""
    probes.plot(tmp_path, 1000, 3, configs=["cmp-run"], name="probes_cmp-run.png")
    assert (tmp_path / "probes_cmp-run.png").exists()


def test_probes_of_a_saved_model_trained_under_vecnormalize_are_denormalised(tmp_path):
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecNormalize

    from sb3_pcvf.zoo import PCVF_ALGOS

    env = VecNormalize(make_vec_env("Pendulum-v1", seed=3), norm_reward=False)
    model = PCVF_ALGOS["pcac"]("MlpPolicy", env, seed=3, embedding_kwargs=dict(n_probes=6), normalize_obs=False, warmup_episodes=0,
                               policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])))  # fmt: skip
    model.learn(1000)
    # the zoo's layout: <folder>/Pendulum-v1.zip and <folder>/Pendulum-v1/vecnormalize.pkl
    model.save(tmp_path / "Pendulum-v1.zip")
    (tmp_path / "Pendulum-v1").mkdir()
    env.save(str(tmp_path / "Pendulum-v1" / "vecnormalize.pkl"))
    learned = probes.probe_states(model.critic.embedding)
    probes.run_saved("normalised-run", "pcac", tmp_path / "Pendulum-v1.zip", 1, tmp_path)
    with np.load(tmp_path / "probes" / "normalised-run_seed3_1000.npz") as data:
        after = data["after"]
    np.testing.assert_allclose(after, learned * np.sqrt(env.obs_rms.var + env.epsilon) + env.obs_rms.mean, rtol=1e-6)
    assert not np.allclose(after, learned)


def test_zero_shot(tmp_path, monkeypatch):
    monkeypatch.setattr(zero_shot, "CHECKPOINTS", (0, 3))
    rows = zero_shot.study(0, 600, n_inits=2, top_k=2, eval_episodes=1, learning_rate=1e-3, cache_dir=tmp_path)
    assert [row["policy"] for row in rows] == ["best_buffer", "actor"] + ["zero_shot"] * 4
    model = zero_shot.train_critic(0, 600, tmp_path)  # loaded from the cache
    assert model.replay_buffer.size() == 3
    critic_before = [param.detach().clone() for param in model.critic.parameters()]
    values = [value for _, _, value in zero_shot.ascend(model, 0, (0, 30), learning_rate=1e-2)]
    assert values[1] > values[0]
    assert all(th.equal(a, b) for a, b in zip(critic_before, model.critic.parameters()))


def test_summary_tables(tmp_path):
    path = tmp_path / "reconstruction.csv"
    path.write_text(
        "embedding,dataset,run,split,final_loss,mean_embedding_loss,steps,date\n"
        "fingerprint,pendulum,0,val,0.1,0.4,10,2026-01-01\nfingerprint,pendulum,1,val,0.3,0.2,10,2026-01-01\n"
    )
    table = summary.reconstruction_table(path)
    assert "| pendulum | fingerprint | val | 2 | 0.2000 ± 0.1000 | 0.3000 ± 0.1000 | 2.33 | 1/2 |" in table
