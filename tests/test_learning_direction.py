"""Learning side of every algorithm: update directions, gradient step counts, action bounds and targets by hand."""

import copy
from typing import Optional

import gymnasium as gym
import numpy as np
import pytest
import torch as th
import torch.nn.functional as F
from gymnasium import spaces
from gymnasium.wrappers import TimeLimit
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.type_aliases import TrainFreq, TrainFrequencyUnit

from sb3_pcvf import PAVF, PCAC, PSSVF, PSVF, ComparingPCAC, NStepPCAC
from sb3_pcvf.pcac import BootstrappedPCAC

# One training phase per finished rollout, so that the counts below are per episode (N-step: per segment)
TINY = dict(
    normalize_obs=False,
    warmup_episodes=0,
    policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
    critic_steps=2,
    actor_steps=2,
    train_freq=(1, "episode"),
)
PROBES = dict(embedding_kwargs=dict(n_probes=4))
CONFIGS = {
    "pcac_state": (PCAC, dict(value_input="state", **PROBES)),
    "pcac_start_state": (PCAC, dict(value_input="start_state", **PROBES)),
    "pcac_state_action": (PCAC, dict(value_input="state_action", **PROBES)),
    "nstep": (NStepPCAC, dict(n_steps=2, **PROBES)),
    "comparing_state": (ComparingPCAC, dict(value_input="state", **PROBES)),
    "comparing_start_state": (ComparingPCAC, dict(value_input="start_state", symmetric=True, actor_loss="bce", **PROBES)),
    "pssvf": (PSSVF, {}),
    "psvf": (PSVF, {}),
    "pavf": (PAVF, {}),
}
GAMMA = 0.9
# An episode of rewards 1, 2, 3, 4, 5 with gamma 0.9, written out. Returns-to-go: G_4 = 5, G_3 = 4 + 0.9 * 5, ...
RETURNS_TO_GO = [11.4265, 11.585, 10.65, 8.5, 5.0]
# Bootstrapped rows (partial returns, discounts) if a time limit ends the episode; a true terminal
# makes the last discount 0. One-step rows, and N-step rows of segments [0, 1, 2] and [3, 4]:
# 1 + 0.9 * 2 + 0.81 * 3 with 0.9^3, then 4 + 0.9 * 5 with 0.9^2
ONE_STEP_ROWS = ([1.0, 2.0, 3.0, 4.0, 5.0], [0.9, 0.9, 0.9, 0.9, 0.9])
NSTEP_ROWS = ([5.23, 8.5], [0.729, 0.81])
LOW, HIGH = 0.0, 10.0


class CountingEnv(gym.Env):
    """
    Observation ``[t]`` before step ``t`` (0-based), reward ``t + 1`` plus ``bonus`` times the number of
    earlier episodes, actions in ``[0, 10]``; a true terminal after ``terminate_at`` steps. Records
    every (observation, action) it is given.
    """

    observation_space = spaces.Box(-np.inf, np.inf, (1,), np.float32)
    action_space = spaces.Box(LOW, HIGH, (1,), np.float32)

    def __init__(self, terminate_at: Optional[int] = None, bonus: float = 0.0) -> None:
        self.terminate_at = terminate_at
        self.bonus = bonus
        self.t = 0
        self.episode = -1
        self.received: list[tuple[float, np.ndarray]] = []

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        self.t = 0
        self.episode += 1
        return np.array([0.0], dtype=np.float32), {}

    def step(self, action):
        self.received.append((float(self.t), np.array(action, dtype=np.float32)))
        self.t += 1
        terminated = self.terminate_at is not None and self.t >= self.terminate_at
        reward = self.t + self.bonus * self.episode
        return np.array([self.t], dtype=np.float32), float(reward), terminated, False, {}


def episodes_of_five(terminal: bool = False, bonus: float = 0.0) -> tuple[gym.Env, CountingEnv]:
    """:return: An env whose episodes last 5 steps (a true terminal or a time limit), and its recording core"""
    core = CountingEnv(terminate_at=5 if terminal else None, bonus=bonus)
    return (core if terminal else TimeLimit(core, max_episode_steps=5)), core


def make_model(name: str, env: gym.Env, **kwargs):
    algo_class, options = CONFIGS[name]
    return algo_class("MlpPolicy", env, **{**TINY, **options, "seed": 0, **kwargs})


def silence(model) -> None:
    """Give the model a logger without outputs, so that its updates can run before ``learn``."""
    model.set_logger(Logger(folder=None, output_formats=[]))


def rows_held(model) -> dict[str, np.ndarray]:
    buffer = model.replay_buffer
    return {name: array[: buffer.size()] for name, array in buffer.data.items()}


def row_params(model) -> np.ndarray:
    """:return: The parameters of the policy of every row held ``(n_rows, P)``"""
    buffer = model.replay_buffer
    return buffer.bank.get(buffer.policy_ids[: buffer.size()])


def value_of_actor(model, index: int) -> float:
    """
    :return: The critic's mean value of actor ``index`` over the states held (start state: its value);
        for Comparing, its mean logit of beating the policy of every row held, on that row's state
    """
    critic = model.policy.critic
    size = model.replay_buffer.size()
    batch = model.replay_buffer.sample(size, indices=np.arange(size))
    params = model.policy.actors[index].params
    with th.no_grad():
        embedding = critic.embed(params[None])
        if isinstance(model, ComparingPCAC):
            embeddings = th.cat([embedding, critic.embed(batch.policy_params)])
            obs = batch.data.get("obs")
            first = th.zeros(size, dtype=th.long)
            logits = critic(
                embeddings, obs_1=obs, obs_2=obs, embedding_index_1=first, embedding_index_2=1 + batch.policy_index
            )
            return logits.mean().item()
        if model.value_input == "start_state":
            return critic(embedding).item()
        obs = batch.data["obs"]
        inputs = dict(obs=obs)
        if model.value_input == "state_action":
            inputs["actions"] = model.functional_policy.forward(params, obs)
        return critic(embedding.expand(len(obs), -1), **inputs).mean().item()


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_actor_step_climbs_the_frozen_critic(name):
    """An actor step raises the critic's value of every actor (Comparing: its logit of winning) and leaves the critic alone."""
    env, _ = episodes_of_five()
    # The critic learns on 3 episodes; the actors start their first steps from a fresh optimizer state
    model = make_model(name, env, n_actors=2, learning_rate=1e-3, actor_steps=0, batch_size=64)
    model.learn(15)
    model.actor_steps = 3
    critic_before = copy.deepcopy(model.policy.critic.state_dict())
    actors_before = [actor.params.detach().clone() for actor in model.policy.actors]
    values_before = [value_of_actor(model, index) for index in range(2)]
    model._train_actor()
    for key, value in model.policy.critic.state_dict().items():
        assert th.equal(value, critic_before[key]), key
    for index, actor in enumerate(model.policy.actors):
        assert not th.equal(actor.params, actors_before[index])
        assert value_of_actor(model, index) > values_before[index]


@pytest.mark.parametrize("name", ["pcac_state_action", "pavf"])
def test_state_action_actor_climbs_through_its_actions(name):
    """The state-action actor also climbs Q through the actions it takes, not only through its embedding."""
    env, _ = episodes_of_five()
    model = make_model(name, env, learning_rate=1e-3, actor_steps=0, batch_size=64)
    model.learn(15)
    # A critic blind to the policy embedding: only the actor's actions can raise Q(s, pi(s), phi(pi))
    with th.no_grad():
        model.policy.critic.embedding_layer.weight.zero_()
    model.actor_steps = 3
    value_before = value_of_actor(model, 0)
    model._train_actor()
    assert value_of_actor(model, 0) > value_before


def two_policies(model) -> tuple[np.ndarray, np.ndarray]:
    """:return: Two policies whose actions lie far apart (output biases +1.5 and -1.5)"""
    params = model.functional_policy.init_params(2).numpy()
    _, bias_start, bias_end, _, _ = model.functional_policy.layers[-1]
    params[0, bias_start:bias_end] = 1.5
    params[1, bias_start:bias_end] = -1.5
    return params[0], params[1]


def add_rows(model, params: np.ndarray, value: float, obs: np.ndarray) -> None:
    """Rows of a policy whose every state is worth ``value`` (as a Monte Carlo return or an exact TD target)."""
    fields = model.replay_buffer.fields
    if "discount" in fields:
        # Discount 0: the TD target is the partial return, whatever the next state
        rows = dict(obs=obs, next_obs=obs[::-1].copy(), partial_return=np.full(len(obs), value), discount=np.zeros(len(obs)))
    elif "obs" in fields:
        rows = dict(obs=obs, target=np.full(len(obs), value))
    else:
        rows = dict(target=np.array([value]))
    if "actions" in fields:
        rows["actions"] = model.functional_policy.forward(params, obs)
    model.replay_buffer.add(params, {key: np.asarray(array, dtype=np.float32) for key, array in rows.items()})


def critic_values(model, params: np.ndarray, obs: np.ndarray) -> th.Tensor:
    """:return: ``V(s, phi(pi))``, ``V(phi(pi))`` or ``Q(s, pi(s), phi(pi))`` of one policy on ``obs``"""
    critic = model.policy.critic
    params_t = th.as_tensor(params)
    obs_t = th.as_tensor(obs)
    with th.no_grad():
        embedding = critic.embed(params_t[None])
        if model.value_input == "start_state":
            return critic(embedding)
        inputs = dict(obs=obs_t)
        if model.value_input == "state_action":
            inputs["actions"] = model.functional_policy.forward(params_t, obs_t)
        return critic(embedding.expand(len(obs), -1), **inputs)


def pair_logits(model, first: np.ndarray, second: np.ndarray, obs: np.ndarray) -> th.Tensor:
    """:return: The Comparing critic's logits that ``first`` earns more than ``second``, on each state of ``obs``"""
    critic = model.policy.critic
    obs_t = th.as_tensor(obs) if model.value_input == "state" else None
    n_rows = len(obs)
    with th.no_grad():
        embeddings = critic.embed(th.as_tensor(np.stack([first, second])))
        first, second = th.zeros(n_rows, dtype=th.long), th.ones(n_rows, dtype=th.long)
        return critic(embeddings, obs_1=obs_t, obs_2=obs_t, embedding_index_1=first, embedding_index_2=second)


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_critic_ranks_the_better_policy_higher(name):
    """A critic fitted on two policies of different values ranks them (and predicts the values) correctly."""
    model = make_model(name, episodes_of_five()[0], critic_steps=300, critic_learning_rate=1e-2)
    silence(model)
    better, worse = two_policies(model)
    obs = np.arange(5, dtype=np.float32)[:, None]
    add_rows(model, better, 3.0, obs)
    add_rows(model, worse, 1.0, obs)
    model._train_critic()
    if isinstance(model, ComparingPCAC):
        assert (pair_logits(model, better, worse, obs) > 0).all()
        assert (pair_logits(model, worse, better, obs) < 0).all()
    else:
        better_values, worse_values = critic_values(model, better, obs), critic_values(model, worse, obs)
        assert (better_values > worse_values).all()
        th.testing.assert_close(better_values, th.full_like(better_values, 3.0), atol=0.5, rtol=0.0)
        th.testing.assert_close(worse_values, th.full_like(worse_values, 1.0), atol=0.5, rtol=0.0)


def count_steps(optimizer: th.optim.Optimizer) -> list[int]:
    """:return: A one-element counter of the optimizer's steps from now on"""
    counter = [0]
    optimizer.register_step_post_hook(lambda *_: counter.__setitem__(0, counter[0] + 1))
    return counter


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_optimizers_take_the_configured_number_of_steps(name):
    """critic_steps critic steps and actor_steps steps of every actor per finished rollout (N-step: per segment)."""
    env, _ = episodes_of_five()
    model = make_model(name, env, n_actors=2, critic_steps=3, actor_steps=2)
    critic_counter = count_steps(model.policy.critic.optimizer)
    actor_counters = [count_steps(actor.optimizer) for actor in model.policy.actors]
    # 4 episodes of 5 steps; N-step: segments of 2, 2 and 1 steps, 3 per episode
    model.learn(20)
    n_rollouts = 12 if name == "nstep" else 4
    assert critic_counter[0] == 3 * n_rollouts
    assert [counter[0] for counter in actor_counters] == [2 * n_rollouts] * 2
    model.train()
    assert critic_counter[0] == 3 * (n_rollouts + 1)
    assert [counter[0] for counter in actor_counters] == [2 * (n_rollouts + 1)] * 2


@pytest.mark.parametrize("name", sorted(CONFIGS))
@pytest.mark.parametrize(
    "train_freq, phases, nstep_phases",
    # 4 episodes of 5 steps (N-step: 12 segments): every 10 env steps, every 2 rollouts, every 3 env steps
    [(10, 2, 2), ((2, "episode"), 2, 6), ((3, "step"), 6, 6)],
)
def test_train_freq_counts_env_steps_or_rollouts(name, train_freq, phases, nstep_phases):
    """A training phase for every train_freq env steps, or rollouts, stored; phases run as rollouts finish."""
    env, _ = episodes_of_five()
    model = make_model(name, env, critic_steps=1, actor_steps=1, train_freq=train_freq)
    critic_counter = count_steps(model.policy.critic.optimizer)
    model.learn(20)
    assert critic_counter[0] == (nstep_phases if name == "nstep" else phases)


def test_train_freq_starts_counting_with_the_rollout_that_ends_the_warm_up():
    env, _ = episodes_of_five()
    model = make_model("pcac_state", env, critic_steps=1, actor_steps=1, warmup_episodes=2, train_freq=10)
    critic_counter = count_steps(model.policy.critic.optimizer)
    # Episodes 2 to 6 count: 25 steps, two phases, 5 steps carried over to the next phase
    model.learn(30)
    assert critic_counter[0] == 2 and model._collected_since_training == 5


@pytest.mark.parametrize("algo_class", [PCAC, PSSVF, PSVF, PAVF, ComparingPCAC])
def test_default_train_freq_is_a_phase_every_200_env_steps(algo_class):
    """Per episode on Pendulum-v1, where the defaults were chosen; as many gradient steps per env step on shorter episodes."""
    env, _ = episodes_of_five()
    model = algo_class("MlpPolicy", env, **{**TINY, "train_freq": 200}, seed=0)
    assert algo_class("MlpPolicy", env).train_freq == TrainFreq(200, TrainFrequencyUnit.STEP)
    critic_counter = count_steps(model.policy.critic.optimizer)
    model.learn(400)
    assert critic_counter[0] == 2 * model.critic_steps


def test_nstep_default_train_freq_is_a_phase_per_segment():
    assert NStepPCAC("MlpPolicy", episodes_of_five()[0]).train_freq == TrainFreq(1, TrainFrequencyUnit.EPISODE)


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_env_receives_actions_rescaled_to_its_bounds(name):
    """Exploration actions in [-1, 1] reach the env rescaled to its bounds; predict is rescaled too."""
    env, core = episodes_of_five()
    model = make_model(name, env)
    added = []
    add = model.replay_buffer.add

    def recording_add(params, rows):
        added.append(params.copy())
        return add(params, rows)

    model.replay_buffer.add = recording_add
    model.learn(10)
    rollout_lengths = [2, 2, 1] * 2 if name == "nstep" else [5, 5]
    assert len(added) == len(rollout_lengths) and len(core.received) == 10
    policy_of_step = np.repeat(np.arange(len(added)), rollout_lengths)
    half_range = (HIGH - LOW) / 2
    for (obs, action), policy in zip(core.received, policy_of_step):
        raw = model.functional_policy.forward(added[policy], np.array([[obs]], dtype=np.float32))[0]
        np.testing.assert_allclose(action, LOW + (raw + 1.0) * half_range, rtol=1e-5, atol=1e-5)
    if "actions" in model.replay_buffer.fields:
        # Stored actions are the raw ones in [-1, 1]
        stored = rows_held(model)["actions"]
        received = np.stack([action for _, action in core.received])
        np.testing.assert_allclose(received, LOW + (stored + 1.0) * half_range, rtol=1e-5)
    obs = np.linspace(-20.0, 20.0, 41, dtype=np.float32)[:, None]
    actions, _ = model.predict(obs, deterministic=True)
    assert ((actions >= LOW) & (actions <= HIGH)).all() and actions.min() < actions.max()
    with th.no_grad():
        expected = LOW + (model.actor(th.as_tensor(obs)).numpy() + 1.0) * half_range
    np.testing.assert_allclose(actions, expected, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("name", ["pcac_state", "pcac_state_action", "comparing_state"])
@pytest.mark.parametrize("terminal", [True, False])
def test_returns_to_go_by_hand(name, terminal):
    """Every step's row holds its discounted return-to-go, a Monte Carlo sum (terminal or time limit alike)."""
    env, _ = episodes_of_five(terminal)
    model = make_model(name, env, gamma=GAMMA, critic_steps=0, actor_steps=0)
    model.learn(10)
    rows = rows_held(model)
    np.testing.assert_array_equal(rows["obs"][:, 0], [0, 1, 2, 3, 4] * 2)
    np.testing.assert_allclose(rows["target"], RETURNS_TO_GO * 2, rtol=1e-6)


@pytest.mark.parametrize(
    "name, gamma, episode_return",
    [("pcac_start_state", GAMMA, 11.4265), ("comparing_start_state", GAMMA, 11.4265), ("pssvf", None, 15.0)],
)
def test_start_state_episode_return_by_hand(name, gamma, episode_return):
    """One row per episode, holding the return from its first step."""
    # PSSVF's default gamma is 1: the plain sum 1 + 2 + 3 + 4 + 5
    options = {} if gamma is None else dict(gamma=gamma)
    model = make_model(name, episodes_of_five()[0], critic_steps=0, actor_steps=0, **options)
    model.learn(10)
    np.testing.assert_allclose(rows_held(model)["target"], [episode_return] * 2, rtol=1e-6)


def bootstrapped_rows(name: str, terminal: bool) -> tuple[list[float], list[float]]:
    """:return: The partial returns and discounts of the rows of one episode (hand-computed above)"""
    partial_returns, discounts = NSTEP_ROWS if name == "nstep" else ONE_STEP_ROWS
    return partial_returns, [*discounts[:-1], 0.0] if terminal else discounts


@pytest.mark.parametrize("terminal", [True, False])
def test_nstep_rows_by_hand(terminal):
    """A row per segment: start state, state after it, discounted partial return, gamma^n (0 at a true terminal)."""
    env, _ = episodes_of_five(terminal)
    model = make_model("nstep", env, n_steps=3, gamma=GAMMA, critic_steps=0, actor_steps=0)
    model.learn(5)
    rows = rows_held(model)
    partial_returns, discounts = bootstrapped_rows("nstep", terminal)
    np.testing.assert_array_equal(rows["obs"][:, 0], [0, 3])
    np.testing.assert_array_equal(rows["next_obs"][:, 0], [3, 5])
    np.testing.assert_allclose(rows["partial_return"], partial_returns, rtol=1e-6)
    np.testing.assert_allclose(rows["discount"], discounts, rtol=1e-6)


@pytest.mark.parametrize("name", ["psvf", "pavf"])
@pytest.mark.parametrize("terminal", [True, False])
def test_one_step_rows_by_hand(name, terminal):
    """A row per transition, discount gamma (0 at a true terminal, gamma at a time limit)."""
    env, _ = episodes_of_five(terminal)
    model = make_model(name, env, gamma=GAMMA, critic_steps=0, actor_steps=0)
    model.learn(5)
    rows = rows_held(model)
    partial_returns, discounts = bootstrapped_rows(name, terminal)
    np.testing.assert_array_equal(rows["obs"][:, 0], [0, 1, 2, 3, 4])
    np.testing.assert_array_equal(rows["next_obs"][:, 0], [1, 2, 3, 4, 5])
    np.testing.assert_array_equal(rows["partial_return"], partial_returns)
    np.testing.assert_allclose(rows["discount"], discounts, rtol=1e-6)
    if name == "pavf":
        own_actions = model.functional_policy.forward(row_params(model)[0], rows["obs"])
        np.testing.assert_allclose(rows["actions"], own_actions, rtol=1e-5)


@pytest.mark.parametrize(
    "name, options",
    [("psvf", {}), ("pavf", {}), ("pavf", dict(tau=0.5)), ("nstep", dict(n_steps=3)), ("nstep", dict(n_steps=3, tau=1.0))],
)
@pytest.mark.parametrize("terminal", [True, False])
def test_td_targets_by_hand(name, options, terminal):
    """TD targets are r + discount * V'(s'), V' the target critic if any, PAVF bootstrapping with the row's own policy."""
    env, _ = episodes_of_five(terminal)
    # Critic steps move the critic away from its target copy, if it has one
    model = make_model(name, env, gamma=GAMMA, critic_steps=5, actor_steps=1, critic_learning_rate=1e-2, **options)
    model.learn(5)
    assert isinstance(model, BootstrappedPCAC)
    size = model.replay_buffer.size()
    batch = model.replay_buffer.sample(size, indices=np.arange(size))
    partial_returns, discounts = bootstrapped_rows(name, terminal)
    uses_target = model.tau < 1.0
    assert (model.policy.critic_target is not None) == uses_target
    bootstrap = model.policy.critic_target if uses_target else model.policy.critic
    expected = []
    for params, next_obs, reward, discount in zip(row_params(model), rows_held(model)["next_obs"], partial_returns, discounts):
        params_t, next_obs_t = th.as_tensor(params), th.as_tensor(next_obs[None])
        inputs = dict(obs=next_obs_t)
        if name == "pavf":
            # The action of the row's own exploration policy at the next state
            inputs["actions"] = model.functional_policy.forward(params_t, next_obs_t)
        with th.no_grad():
            next_value = bootstrap(bootstrap.embedding(params_t[None]), **inputs).item()
        expected.append(reward + discount * next_value)
    th.testing.assert_close(model.td_targets(batch), th.tensor(expected, dtype=th.float32), rtol=1e-5, atol=1e-5)
    if uses_target:
        # The critic has moved away from its target copy, so the two would give different targets
        pairs = zip(model.policy.critic.parameters(), bootstrap.parameters())
        assert any(not th.allclose(own, target) for own, target in pairs)


@pytest.mark.parametrize("name", ["pcac_state", "pcac_start_state", "pcac_state_action", "pssvf"])
def test_normalized_targets_by_hand(name):
    """Rows keep the raw returns; the critic regresses them standardised by target_rms."""
    # The second episode earns 1 more per step: its returns-to-go grow by 1 + 0.9 + ... + 0.9^(4 - t)
    env, _ = episodes_of_five(bonus=1.0)
    model = make_model(name, env, gamma=GAMMA, normalize_targets=True, critic_steps=0, actor_steps=0)
    model.learn(10)
    second_episode = [15.5216, 15.024, 13.36, 10.4, 6.0]
    if model.value_input == "start_state":
        returns = np.array([RETURNS_TO_GO[0], second_episode[0]])
    else:
        returns = np.array(RETURNS_TO_GO + second_episode)
    np.testing.assert_allclose(rows_held(model)["target"], returns, rtol=1e-6)
    # RunningMeanStd starts from a prior of weight 1e-4
    np.testing.assert_allclose(model.target_rms.mean, returns.mean(), rtol=1e-4)
    np.testing.assert_allclose(model.target_rms.var, returns.var(), rtol=5e-3)
    mean, std = float(model.target_rms.mean), float(np.sqrt(model.target_rms.var + 1e-8))

    batches = []
    sample = model.replay_buffer.sample

    def recording_sample(*args, **kwargs):
        batches.append(sample(*args, **kwargs))
        return batches[-1]

    model.replay_buffer.sample = recording_sample
    critic_before = copy.deepcopy(model.policy.critic)
    model.critic_steps = 1
    model._train_critic()
    (batch,) = batches
    inputs = {key: batch.data[key] for key in ("obs", "actions") if key in batch.data}
    with th.no_grad():
        values = critic_before(critic_before.embedding(batch.policy_params), embedding_index=batch.policy_index, **inputs)
    expected = F.mse_loss(values, (batch.data["target"] - mean) / std).item()
    assert model.logger.name_to_value["train/critic_loss"] == pytest.approx(expected, rel=1e-5)
    # The raw returns would give a much larger loss
    assert F.mse_loss(values, batch.data["target"]).item() > 10 * expected
