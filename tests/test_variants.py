"""NStepPCAC, ComparingPCAC, PSSVF, PSVF, PAVF: learning runs, targets by hand, save/load, several actors, bad options."""

from typing import Optional

import gymnasium as gym
import numpy as np
import pytest
import torch as th
from gymnasium import spaces
from gymnasium.wrappers import TimeLimit
from stable_baselines3.common.env_util import make_vec_env

from sb3_pcvf import PAVF, PSSVF, PSVF, ComparingPCAC, NStepPCAC
from sb3_pcvf.comparing import comparison_targets

TINY = dict(
    normalize_obs=False, warmup_episodes=0, policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), critic_steps=2, actor_steps=2
)
PROBES = dict(embedding_kwargs=dict(n_probes=4))
# No gradient steps: only the replay rows matter
FROZEN = dict(TINY, critic_steps=0, actor_steps=0)
VARIANTS = {
    "nstep": (NStepPCAC, dict(n_steps=50, **PROBES)),
    "nstep_no_target": (NStepPCAC, dict(n_steps=50, tau=1.0, **PROBES)),
    "comparing_state": (ComparingPCAC, dict(value_input="state", **PROBES)),
    "comparing_start_state": (
        ComparingPCAC,
        dict(value_input="start_state", symmetric=True, margin=1.0, actor_loss="bce", **PROBES),
    ),
    "pssvf": (PSSVF, {}),
    "psvf": (PSVF, {}),
    "pavf": (PAVF, {}),
}


def make_model(name: str, env, **kwargs):
    algo_class, options = VARIANTS[name]
    return algo_class("MlpPolicy", env, **{**TINY, **options, **kwargs})


def rows_per_rollout(model, length: int) -> int:
    """Replay rows a finished rollout (episode or N-step segment) of ``length`` steps adds."""
    if isinstance(model, NStepPCAC) or model.value_input == "start_state":
        return 1
    return length


class CountingEnv(gym.Env):
    """Observation ``[t]`` before step ``t`` (0-based), reward ``t + 1``; a true terminal after ``terminate_at`` steps."""

    observation_space = spaces.Box(-np.inf, np.inf, (1,), np.float32)
    action_space = spaces.Box(-1.0, 1.0, (1,), np.float32)

    def __init__(self, terminate_at: Optional[int] = None) -> None:
        self.terminate_at = terminate_at
        self.t = 0

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        self.t = 0
        return np.array([0.0], dtype=np.float32), {}

    def step(self, action):
        self.t += 1
        terminated = self.terminate_at is not None and self.t >= self.terminate_at
        return np.array([self.t], dtype=np.float32), float(self.t), terminated, False, {}


def counting_env(terminal: bool, length: int = 5) -> gym.Env:
    """An episode of ``length`` steps ending in a true terminal, or cut by a time limit."""
    return CountingEnv(terminate_at=length) if terminal else TimeLimit(CountingEnv(), max_episode_steps=length)


def held_rows(model) -> dict[str, np.ndarray]:
    buffer = model.replay_buffer
    return {name: array[: buffer.size()] for name, array in buffer.data.items()}


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_learn_pendulum(name):
    model = make_model(name, "Pendulum-v1", seed=0)
    model.learn(400)
    assert model.num_timesteps == 400
    n_rollouts = 8 if isinstance(model, NStepPCAC) else 2
    assert model.replay_buffer.n_policies == model._n_updates == n_rollouts
    assert model.replay_buffer.size() == n_rollouts * rows_per_rollout(model, 400 // n_rollouts)
    assert all(th.isfinite(actor.params).all() for actor in model.actors)


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_learn_early_terminating_env(name):
    # N-step segments longer than any episode: each episode is one segment, cut short
    options = dict(n_steps=300) if VARIANTS[name][0] is NStepPCAC else {}
    model = make_model(name, "InvertedPendulum-v5", **options, seed=0)
    model.learn(300)
    lengths = [info["l"] for info in model.ep_info_buffer]
    assert len(lengths) > 1 and max(lengths) < 300
    assert model.replay_buffer.n_policies == len(lengths)
    # A training phase per segment for N-step; the others train every 200 env steps, however short the episodes
    assert model._n_updates == (len(lengths) if isinstance(model, NStepPCAC) else sum(lengths) // 200)
    assert model.replay_buffer.size() == sum(rows_per_rollout(model, length) for length in lengths)
    if isinstance(model, NStepPCAC):
        # Every episode ended in a true terminal: nothing to bootstrap
        np.testing.assert_array_equal(held_rows(model)["discount"], 0.0)


@pytest.mark.parametrize("terminal", [True, False])
def test_nstep_targets_by_hand(terminal):
    gamma = 0.5
    model = NStepPCAC("MlpPolicy", counting_env(terminal), n_steps=2, gamma=gamma, **FROZEN, **PROBES, seed=0)
    model.learn(5)
    # Segments of 2, 2 and 1 steps; rewards 1..5; the last one ends the episode at obs 5
    rows = held_rows(model)
    np.testing.assert_array_equal(rows["obs"][:, 0], [0, 2, 4])
    np.testing.assert_array_equal(rows["next_obs"][:, 0], [2, 4, 5])
    np.testing.assert_allclose(rows["partial_return"], [1 + gamma * 2, 3 + gamma * 4, 5])
    last_discount = 0.0 if terminal else gamma  # a true terminal stops the bootstrap, a time limit does not
    np.testing.assert_allclose(rows["discount"], [gamma**2, gamma**2, last_discount])
    assert model.replay_buffer.n_policies == 3

    batch = model.replay_buffer.sample(3, indices=np.arange(3))
    critic = model.policy.critic_target  # the default keeps a target critic
    with th.no_grad():
        params = th.as_tensor(model.replay_buffer.bank.get(model.replay_buffer.policy_ids[:3]))
        next_values = critic(critic.embed(params), obs=th.tensor([[2.0], [4.0], [5.0]]))
    expected = th.tensor([2.0, 5.0, 5.0]) + th.tensor([gamma**2, gamma**2, last_discount]) * next_values
    th.testing.assert_close(model.td_targets(batch), expected)


@pytest.mark.parametrize("terminal", [True, False])
def test_nstep_episode_shorter_than_n(terminal):
    gamma = 0.5
    model = NStepPCAC("MlpPolicy", counting_env(terminal), n_steps=10, gamma=gamma, **FROZEN, **PROBES, seed=0)
    model.learn(10)
    rows = held_rows(model)
    partial_return = sum(gamma**step * (step + 1) for step in range(5))
    np.testing.assert_allclose(rows["partial_return"], [partial_return] * 2)
    np.testing.assert_allclose(rows["discount"], [0.0 if terminal else gamma**5] * 2)
    np.testing.assert_array_equal(rows["next_obs"][:, 0], [5, 5])


def test_nstep_segments_of_several_envs():
    model = NStepPCAC("MlpPolicy", make_vec_env("Pendulum-v1", n_envs=2, seed=0), n_steps=50, **TINY, **PROBES, seed=0)
    model.learn(800)
    # Two envs, 400 steps each, a new exploration policy every 50 steps
    assert model.replay_buffer.size() == model.replay_buffer.n_policies == 16


def test_nstep_polyak_target_critic():
    model = NStepPCAC("MlpPolicy", "Pendulum-v1", **dict(TINY, critic_steps=1, actor_steps=0), tau=0.5, **PROBES, seed=0)
    model.learn(200)
    critic, target = model.critic, model.policy.critic_target
    old_target = [param.clone() for param in target.parameters()]
    model.train()
    for old, param, new in zip(old_target, critic.parameters(), target.parameters()):
        th.testing.assert_close(new, 0.5 * old + 0.5 * param)
    # Bootstrapped values come from the target critic
    output_layer = [module for module in target.modules() if isinstance(module, th.nn.Linear)][-1]
    with th.no_grad():
        output_layer.weight.zero_()
        output_layer.bias.zero_()
    batch = model.replay_buffer.sample(8)
    th.testing.assert_close(model.td_targets(batch), batch.data["partial_return"])
    assert NStepPCAC("MlpPolicy", "Pendulum-v1", tau=1.0, **TINY, **PROBES).policy.critic_target is None


@pytest.mark.parametrize("terminal", [True, False])
@pytest.mark.parametrize("algo_class", [PSVF, PAVF])
def test_one_step_td_rows_by_hand(algo_class, terminal):
    gamma = 0.9
    model = algo_class("MlpPolicy", counting_env(terminal, length=3), gamma=gamma, **FROZEN, seed=0)
    model.learn(3)
    rows = held_rows(model)
    np.testing.assert_array_equal(rows["obs"][:, 0], [0, 1, 2])
    np.testing.assert_array_equal(rows["next_obs"][:, 0], [1, 2, 3])
    np.testing.assert_array_equal(rows["partial_return"], [1, 2, 3])
    np.testing.assert_allclose(rows["discount"], [gamma, gamma, 0.0 if terminal else gamma])
    assert ("actions" in rows) == (algo_class is PAVF)


def test_pavf_bootstraps_with_the_stored_policy_action():
    model = PAVF("MlpPolicy", "Pendulum-v1", **FROZEN, seed=0)
    model.learn(200)
    batch = model.replay_buffer.sample(16)
    next_actions = model._next_critic_inputs(batch)["actions"]
    stored = th.as_tensor(model.replay_buffer.bank.get(model.replay_buffer.policy_ids[:1]))[0]
    next_obs = batch.data["next_obs"]
    th.testing.assert_close(next_actions, model.functional_policy.forward(stored, next_obs))
    assert not th.allclose(next_actions, model.actor(next_obs))
    # Stored actions are those of the exploration policy at the stored states
    th.testing.assert_close(batch.data["actions"], model.functional_policy.forward(stored, batch.data["obs"]))


def test_pssvf_regresses_the_undiscounted_episode_return():
    model = PSSVF("MlpPolicy", counting_env(True, length=4), **FROZEN, seed=0)
    model.learn(8)
    np.testing.assert_array_equal(held_rows(model)["target"], [10.0, 10.0])


def test_comparison_targets():
    first = th.tensor([3.0, 1.0, 2.0, 2.5, 2.0])
    second = th.tensor([1.0, 3.0, 2.0, 2.0, 2.5])
    th.testing.assert_close(comparison_targets(first, second), th.tensor([1.0, 0.0, 0.5, 1.0, 0.0]))
    # Equation 14: a win needs a lead of more than the margin, anything else is "not better"
    th.testing.assert_close(comparison_targets(first, second, margin=1.0), th.tensor([1.0, 0.0, 0.0, 0.0, 0.0]))


@pytest.mark.parametrize("value_input", ["state", "start_state"])
@pytest.mark.parametrize("symmetric", [True, False])
def test_symmetric_comparing_critic_is_antisymmetric(value_input, symmetric):
    model = ComparingPCAC("MlpPolicy", "Pendulum-v1", value_input=value_input, symmetric=symmetric, **TINY, **PROBES, seed=0)
    critic = model.critic
    generator = th.Generator().manual_seed(0)
    for n_pairs in [1, 7, 100]:
        embeddings = th.randn(2, n_pairs, critic.embedding.embedding_size, generator=generator)
        obs = th.randn(2, n_pairs, 3, generator=generator) if value_input == "state" else None
        forward_inputs = {} if obs is None else dict(obs_1=obs[0], obs_2=obs[1])
        reverse_inputs = {} if obs is None else dict(obs_1=obs[1], obs_2=obs[0])
        rows = th.arange(n_pairs)
        indices = dict(embedding_index_1=rows, embedding_index_2=n_pairs + rows)
        swapped = dict(embedding_index_1=n_pairs + rows, embedding_index_2=rows)
        with th.no_grad():
            forward = critic(th.cat([embeddings[0], embeddings[1]]), **forward_inputs, **indices)
            reverse = critic(th.cat([embeddings[0], embeddings[1]]), **reverse_inputs, **swapped)
        if symmetric:
            assert th.equal(forward, -reverse)
            th.testing.assert_close(th.sigmoid(forward), 1.0 - th.sigmoid(reverse), rtol=0.0, atol=1e-6)
        elif n_pairs > 1:
            assert not th.allclose(th.sigmoid(forward), 1.0 - th.sigmoid(reverse), rtol=0.0, atol=1e-3)


@pytest.mark.parametrize("value_input", ["state", "start_state"])
def test_comparing_actor_meets_replay_policies_on_their_own_states(value_input):
    model = ComparingPCAC(
        "MlpPolicy", "Pendulum-v1", value_input=value_input, n_actors=2, batch_size=6, **TINY, **PROBES, seed=0
    )
    model.learn(200)
    critic = model.critic
    calls = []

    def recording_forward(embeddings, obs_1=None, obs_2=None, embedding_index_1=None, embedding_index_2=None):
        calls.append((embeddings[embedding_index_1], embeddings[embedding_index_2], obs_1, obs_2))
        return type(critic).forward(critic, embeddings, obs_1, obs_2, embedding_index_1, embedding_index_2)

    critic.forward = recording_forward
    logits = model._actor_logits()
    assert logits.shape == (2, 6)
    embeddings_1, embeddings_2, obs_1, obs_2 = calls[0]
    actor_embeddings = critic.embed(model.policy.actor_params())
    th.testing.assert_close(embeddings_1, actor_embeddings.repeat_interleave(6, dim=0))
    # Each actor meets the same replay rows, the second members of every pair
    th.testing.assert_close(embeddings_2[:6], embeddings_2[6:])
    assert not th.allclose(embeddings_2[:6], actor_embeddings[:1].expand(6, -1))
    if value_input == "state":
        th.testing.assert_close(obs_1, obs_2)
    else:
        assert obs_1 is None and obs_2 is None
    # The loss reaches every actor
    grads = th.autograd.grad(-logits.mean(dim=1).sum(), [actor.params for actor in model.actors])
    assert all(grad.abs().sum() > 0 for grad in grads)


@pytest.mark.parametrize("actor_loss", ["logit", "bce"])
def test_comparing_actor_losses_learn(actor_loss):
    # A constant rate: the default decays to 0 by the one update at the end of this budget
    model = ComparingPCAC("MlpPolicy", "Pendulum-v1", actor_loss=actor_loss, learning_rate=1e-4, **TINY, **PROBES, seed=0)
    before = model.actor.params.detach().clone()
    model.learn(200)
    assert not th.allclose(before, model.actor.params)


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_save_load(tmp_path, name):
    model = make_model(name, "Pendulum-v1", n_actors=2, seed=0)
    model.learn(400)
    obs = np.stack([model.observation_space.sample() for _ in range(5)])
    actions, _ = model.predict(obs, deterministic=True)
    params = model.get_parameters()
    model.save(tmp_path / "model.zip")
    model.save_replay_buffer(tmp_path / "buffer.pkl")

    loaded = type(model).load(tmp_path / "model.zip", env=make_vec_env("Pendulum-v1"))
    np.testing.assert_array_equal(loaded.predict(obs, deterministic=True)[0], actions)
    loaded_params = loaded.get_parameters()
    assert set(loaded_params) == set(params)
    for key, value in params["policy"].items():
        th.testing.assert_close(loaded_params["policy"][key], value)
    for option in ["n_actors", "gamma", "n_steps", "tau", "value_input", "symmetric", "margin", "actor_loss"]:
        assert getattr(loaded, option, None) == getattr(model, option, None)
    assert (getattr(loaded.policy, "critic_target", None) is None) == (getattr(model, "tau", 1.0) == 1.0)
    loaded.load_replay_buffer(tmp_path / "buffer.pkl")
    loaded.learn(200, reset_num_timesteps=False)
    assert loaded.num_timesteps == 600 and loaded.replay_buffer.n_policies > model.replay_buffer.n_policies


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_three_actors(name):
    model = make_model(name, "Pendulum-v1", n_actors=3, replay_sampling="recency", seed=0)
    before = [actor.params.detach().clone() for actor in model.actors]
    model.learn(600)
    assert model.n_actors == len(model.actors) == 3
    # Initialised independently, and every actor is updated at every update step
    assert not th.allclose(before[0], before[1])
    assert all(not th.allclose(old, actor.params) for old, actor in zip(before, model.actors))
    results = model.evaluate_actors(make_vec_env("Pendulum-v1"), n_eval_episodes=1)
    assert len(results) == 3
    assert model.actor is model.actors[int(np.argmax([mean for mean, _ in results]))]


@pytest.mark.parametrize("name", ["nstep", "comparing_state", "pavf"])
def test_same_seed_same_result(name):
    first, second = (make_model(name, "Pendulum-v1", seed=3).learn(400) for _ in range(2))
    th.testing.assert_close(first.actor.params, second.actor.params, rtol=0.0, atol=0.0)


@pytest.mark.parametrize(
    "algo_class, options, option",
    [
        (NStepPCAC, dict(n_steps=0), "n_steps"),
        (NStepPCAC, dict(n_steps=-5), "n_steps"),
        (NStepPCAC, dict(tau=0.0), "tau"),
        (NStepPCAC, dict(tau=1.5), "tau"),
        (PSVF, dict(tau=-0.1), "tau"),
        (ComparingPCAC, dict(margin=-0.1), "margin"),
        (ComparingPCAC, dict(actor_loss="mse"), "actor_loss"),
        (ComparingPCAC, dict(value_input="state_action"), "value_input"),
        (ComparingPCAC, dict(batch_size=1), "batch_size"),
        (PSSVF, dict(embedding="pixels"), "embedding"),
        *[(algo_class, dict(n_actors=0), "n_actors") for algo_class in [NStepPCAC, ComparingPCAC, PSSVF, PSVF, PAVF]],
        *[(algo_class, dict(replay_sampling="lifo"), "replay_sampling") for algo_class in [NStepPCAC, ComparingPCAC, PAVF]],
    ],
)
def test_bad_options(algo_class, options, option):
    with pytest.raises(ValueError, match=option):
        algo_class("MlpPolicy", "Pendulum-v1", **options)


def test_pssvf_can_standardise_its_returns():
    model = PSSVF("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.learn(1000)
    returns = model.replay_buffer.data["target"][: model.replay_buffer.size()]
    np.testing.assert_allclose(model.target_rms.mean, returns.mean(), rtol=1e-3)
    # The default
    assert PSSVF("MlpPolicy", "Pendulum-v1", **TINY).normalize_targets is True
