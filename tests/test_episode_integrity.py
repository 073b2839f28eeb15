"""Every stored rollout is one env episode (or one segment of one), whatever happens between learn() calls."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium import spaces
from stable_baselines3.common.callbacks import BaseCallback, StopTrainingOnMaxEpisodes
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

from sb3_pcvf import PCAC, ComparingPCAC, NStepPCAC

EPISODE_LENGTH = 7
TINY = dict(
    normalize_obs=False,
    warmup_episodes=0,
    policy_kwargs=dict(net_arch=dict(pi=[4], vf=[8])),
    embedding_kwargs=dict(n_probes=2),
    critic_steps=1,
    actor_steps=1,
    train_freq=(1, "episode"),
)


class CountingEnv(gym.Env):
    """Observation: the step index ``t`` within the episode; reward ``t + 1`` if ``growing_reward``, else 1."""

    metadata = {"render_modes": ["rgb_array"]}
    observation_space = spaces.Box(0.0, 100.0, (1,), dtype=np.float32)
    action_space = spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)

    def __init__(self, growing_reward: bool = False, render_mode=None) -> None:
        self.growing_reward = growing_reward
        self.render_mode = render_mode
        self.t = 0

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = 0
        return np.array([0.0], dtype=np.float32), {}

    def step(self, action):
        reward = float(self.t + 1) if self.growing_reward else 1.0
        self.t += 1
        return np.array([self.t], dtype=np.float32), reward, False, False, {}


gym.register("Counting-v0", entry_point=CountingEnv, max_episode_steps=EPISODE_LENGTH)

# sum_{k < 7} 0.99^k: the discounted return of one 7-step episode of reward 1
EPISODE_RETURN = sum(0.99**k for k in range(EPISODE_LENGTH))


class StopAt(BaseCallback):
    """Stops training once ``num_timesteps`` reaches ``stop_at``."""

    def __init__(self, stop_at: int) -> None:
        super().__init__()
        self.stop_at = stop_at

    def _on_step(self) -> bool:
        return self.num_timesteps < self.stop_at


def stored_episodes(model: PCAC) -> list[np.ndarray]:
    """:return: The observations (step indices) stored for each policy of a State PCAC buffer, oldest first"""
    buffer = model.replay_buffer
    ids = buffer.policy_ids[: buffer.size()]
    order = np.argsort(buffer.bank.births[np.unique(ids)], kind="stable")
    return [buffer.data["obs"][: buffer.size()][ids == policy_id, 0] for policy_id in np.unique(ids)[order]]


@pytest.mark.parametrize("stop_at", [EPISODE_LENGTH, 3])
def test_a_stopping_callback_neither_loses_a_step_nor_merges_episodes(stop_at):
    model = PCAC("MlpPolicy", "Counting-v0", value_input="start_state", gamma=0.99, **TINY, seed=0)
    model.learn(100, callback=StopAt(stop_at))
    assert model.num_timesteps == stop_at
    # The stopping step that ended an episode is stored with it
    assert model.replay_buffer.size() == (1 if stop_at == EPISODE_LENGTH else 0)
    model.learn(28, reset_num_timesteps=False)
    targets = model.replay_buffer.data["target"][: model.replay_buffer.size()]
    np.testing.assert_allclose(targets, EPISODE_RETURN, rtol=1e-6)
    assert len(targets) == (5 if stop_at == EPISODE_LENGTH else 4)


@pytest.mark.parametrize("stop_at", [EPISODE_LENGTH, 3])
def test_state_pcac_stores_whole_episodes_across_a_stop(stop_at):
    model = PCAC("MlpPolicy", "Counting-v0", value_input="state", gamma=0.99, **TINY, seed=0)
    model.learn(100, callback=StopAt(stop_at))
    model.learn(28, reset_num_timesteps=False)
    for episode in stored_episodes(model):
        np.testing.assert_array_equal(episode, np.arange(EPISODE_LENGTH))
    first = model.replay_buffer.data["target"][:EPISODE_LENGTH]
    np.testing.assert_allclose(first, [sum(0.99**k for k in range(EPISODE_LENGTH - t)) for t in range(7)], rtol=1e-6)


def test_stop_training_on_max_episodes_then_continue():
    model = PCAC("MlpPolicy", "Counting-v0", value_input="state", **TINY, seed=0)
    model.learn(1000, callback=StopTrainingOnMaxEpisodes(max_episodes=2))
    assert model.num_timesteps == 2 * EPISODE_LENGTH
    assert model.replay_buffer.n_policies == 2
    model.learn(3 * EPISODE_LENGTH, reset_num_timesteps=False)
    assert [len(episode) for episode in stored_episodes(model)] == [EPISODE_LENGTH] * 5


@pytest.mark.parametrize("algo_class", [PCAC, ComparingPCAC])
def test_using_the_training_env_between_learn_calls(algo_class):
    model = algo_class("MlpPolicy", "Counting-v0", value_input="state", **TINY, seed=0)
    model.learn(10)
    evaluate_policy(model, model.get_env(), n_eval_episodes=1)
    model.learn(10, reset_num_timesteps=False)
    model.get_env().reset()
    model.get_env().step(np.zeros((1, 1), dtype=np.float32))
    model.learn(20, reset_num_timesteps=False)
    episodes = stored_episodes(model)
    # One complete episode per call (10 and 20 steps); the partial ones are dropped, never continued
    assert len(episodes) == 4
    for episode in episodes:
        np.testing.assert_array_equal(episode, np.arange(EPISODE_LENGTH))


@pytest.mark.parametrize("value_input", ["state", "start_state"])
def test_pendulum_after_evaluating_on_the_training_env(value_input):
    model = PCAC("MlpPolicy", "Pendulum-v1", value_input=value_input, **TINY, seed=0)
    model.learn(300)
    evaluate_policy(model, model.get_env(), n_eval_episodes=1)
    model.learn(300, reset_num_timesteps=False)
    # 200-step episodes only, one per call: the 100 steps left over are not continued on another episode
    buffer = model.replay_buffer
    assert buffer.n_policies == 2
    if value_input == "state":
        assert sorted(np.unique(buffer.policy_ids[: buffer.size()], return_counts=True)[1]) == [200, 200]
    assert [info["l"] for info in model.ep_info_buffer] == [200, 200]


def test_nstep_segments_stay_within_their_episode():
    model = NStepPCAC("MlpPolicy", "Counting-v0", n_steps=3, **TINY, seed=0)
    model.learn(12)
    evaluate_policy(model, model.get_env(), n_eval_episodes=1)
    model.learn(14, reset_num_timesteps=False)
    size = model.replay_buffer.size()
    starts = model.replay_buffer.data["obs"][:size, 0]
    ends = model.replay_buffer.data["next_obs"][:size, 0]
    # Segments [0, 3), [3, 6), [6, 7) of each episode, in order: 12 steps finish four segments, the two
    # steps after them are dropped; 14 steps of the second call are two whole episodes
    episode = [(0, 3), (3, 6), (6, 7)]
    expected = [*episode, (0, 3), *episode, *episode]
    assert list(zip(starts.tolist(), ends.tolist())) == expected


def test_nstep_has_one_segment_length():
    model = NStepPCAC("MlpPolicy", "Counting-v0", n_steps=50, **TINY, seed=0)
    model.n_steps = 2
    model.learn(EPISODE_LENGTH)
    assert model.replay_buffer.data["obs"][: model.replay_buffer.size(), 0].tolist() == [0, 2, 4, 6]


def test_multi_actor_choice_scores_whole_episodes():
    env = make_vec_env("Counting-v0", env_kwargs=dict(growing_reward=True))
    model = NStepPCAC("MlpPolicy", env, n_steps=3, n_actors=3, **TINY, seed=0)
    rollouts = []
    store = model._store_rollout
    model._store_rollout = lambda rollout: (rollouts.append(rollout), store(rollout))  # type: ignore[method-assign]
    model.learn(8 * EPISODE_LENGTH)
    # Every recorded score is a whole episode's return, 1 + 2 + ... + 7, not a segment's
    scores = [score for returns in model._actor_returns for score in returns]
    assert len(scores) == 8 and set(scores) == {28.0}
    # The three segments of an episode are explored around one actor
    actors = [rollout.actor_index for rollout in rollouts]
    episodes = [actors[start : start + 3] for start in range(0, len(actors), 3)]
    assert len(episodes) == 8 and all(len(set(episode)) == 1 for episode in episodes)
    assert len({episode[0] for episode in episodes}) > 1


class RecordingCallback(BaseCallback):
    """Records the hooks SB3 calls, in order, and the locals seen at each step."""

    def __init__(self) -> None:
        super().__init__()
        self.events: list[str] = []
        self.step_locals: list[dict] = []

    def _on_training_start(self) -> None:
        self.events.append("training_start")

    def _on_rollout_start(self) -> None:
        self.events.append("rollout_start")

    def _on_step(self) -> bool:
        self.events.append("step")
        self.step_locals.append({name: self.locals[name] for name in ("new_obs", "rewards", "dones", "infos", "actions")})
        return True

    def _on_rollout_end(self) -> None:
        self.events.append("rollout_end")

    def _on_training_end(self) -> None:
        self.events.append("training_end")


def test_callback_hooks_follow_the_sb3_off_policy_contract():
    model = PCAC("MlpPolicy", "Counting-v0", **TINY, seed=0)
    callback = RecordingCallback()
    train = model.train
    model.train = lambda: (callback.events.append("train"), train())  # type: ignore[method-assign]
    model.learn(2 * EPISODE_LENGTH + 3, callback=callback)
    collection = ["rollout_start", *["step"] * EPISODE_LENGTH, "rollout_end", "train"]
    assert callback.events == [
        "training_start",
        *collection,
        *collection,
        "rollout_start",
        "step",
        "step",
        "step",
        "rollout_end",
        "training_end",
    ]
    dones = [bool(step["dones"][0]) for step in callback.step_locals]
    assert dones == [t == EPISODE_LENGTH - 1 for t in range(EPISODE_LENGTH)] * 2 + [False] * 3
    assert callback.step_locals[0]["new_obs"].tolist() == [[1.0]]
    assert callback.step_locals[0]["rewards"].tolist() == [1.0]
    assert callback.step_locals[EPISODE_LENGTH - 1]["infos"][0]["TimeLimit.truncated"] is True


def test_evaluate_actors_leaves_the_training_env_alone():
    model = PCAC("MlpPolicy", "Counting-v0", n_actors=2, **TINY, seed=0)
    model.learn(10)
    monitor = model.get_env().envs[0]
    episodes_before = len(monitor.get_episode_rewards())
    results = model.evaluate_actors(n_eval_episodes=2)
    assert len(results) == 2 and all(mean == EPISODE_LENGTH for mean, _ in results)
    assert len(monitor.get_episode_rewards()) == episodes_before
    model.learn(EPISODE_LENGTH, reset_num_timesteps=False)
    for episode in stored_episodes(model):
        np.testing.assert_array_equal(episode, np.arange(EPISODE_LENGTH))


def test_evaluate_actors_needs_an_env_for_an_unregistered_env():
    model = PCAC("MlpPolicy", CountingEnv(), **TINY, seed=0)
    with pytest.raises(ValueError, match="pass the evaluation env"):
        model.evaluate_actors()
