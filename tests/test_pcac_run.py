import numpy as np
import pytest
from stable_baselines3.common.callbacks import BaseCallback, CheckpointCallback, EvalCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.logger import configure
from stable_baselines3.common.vec_env import VecNormalize

from sb3_pcvf import PCAC
from sb3_pcvf.embeddings import EMBEDDINGS

TINY = dict(
    normalize_obs=False,
    warmup_episodes=0,
    policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
    embedding_kwargs=dict(n_probes=4),
    critic_steps=2,
    actor_steps=2,
)
EMBEDDING_KWARGS = {
    "flat": {},
    "linear": {"embedding_dim": 6},
    "fingerprint": {"n_probes": 4},
    "random_probes": {"n_probes": 4},
    "neuron": {"embedding_dim": 4},
}


@pytest.mark.parametrize("value_input", ["state", "start_state", "state_action"])
@pytest.mark.parametrize("embedding", sorted(EMBEDDINGS))
def test_learn_every_value_input_and_embedding(value_input, embedding):
    model = PCAC(
        "MlpPolicy",
        "Pendulum-v1",
        value_input=value_input,
        embedding=embedding,
        **{**TINY, "embedding_kwargs": EMBEDDING_KWARGS[embedding]},
        seed=0,
    )
    model.learn(400)
    assert model.num_timesteps == 400
    expected_rows = 2 if value_input == "start_state" else 400
    assert model.replay_buffer.size() == expected_rows
    assert model.replay_buffer.n_policies == 2
    assert model._n_updates == 2


def test_early_terminating_env():
    model = PCAC("MlpPolicy", "InvertedPendulum-v5", **TINY, seed=0)
    model.learn(300)
    lengths = [info["l"] for info in model.ep_info_buffer]
    assert len(lengths) > 1 and max(lengths) < 300
    # One policy per finished episode, one row per step of a finished episode
    assert model.replay_buffer.n_policies == len(lengths)
    assert model.replay_buffer.size() == sum(lengths)


def test_multiple_envs_run_their_own_exploration_policies():
    env = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    model = PCAC("MlpPolicy", env, **TINY, seed=0)
    model.learn(800)
    assert model.num_timesteps == 800
    assert model.replay_buffer.size() == 800
    # Two envs, two episodes each: four different exploration policies
    assert model.replay_buffer.n_policies == 4
    params = model.replay_buffer.bank.get(np.unique(model.replay_buffer.policy_ids[:800]))
    assert len(np.unique(params, axis=0)) == 4


def test_predict_within_bounds_and_evaluate_policy():
    model = PCAC("MlpPolicy", "MountainCarContinuous-v0", **TINY, seed=0)
    model.learn(200)
    env = model.get_env()
    obs = env.reset()
    action, state = model.predict(obs, deterministic=True)
    assert state is None
    assert env.action_space.contains(action[0])
    mean, std = evaluate_policy(model, env, n_eval_episodes=1)
    assert np.isfinite(mean) and np.isfinite(std)


def test_training_rollouts_cut_while_evaluation_runs_full_length():
    train_env = make_vec_env("Pendulum-v1", env_kwargs=dict(max_episode_steps=50), seed=0)
    model = PCAC("MlpPolicy", train_env, **TINY, seed=0)
    model.learn(200)
    assert [info["l"] for info in model.ep_info_buffer] == [50, 50, 50, 50]
    _, lengths = evaluate_policy(model, make_vec_env("Pendulum-v1"), n_eval_episodes=2, return_episode_rewards=True)
    assert lengths == [200, 200]


def test_callbacks_and_logger(tmp_path):
    class StopAfter(BaseCallback):
        def _on_step(self) -> bool:
            return self.num_timesteps < 250

    eval_callback = EvalCallback(make_vec_env("Pendulum-v1"), eval_freq=200, n_eval_episodes=1, log_path=str(tmp_path))
    checkpoint = CheckpointCallback(200, str(tmp_path), name_prefix="pcac", save_replay_buffer=True)
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.set_logger(configure(str(tmp_path), ["csv"]))
    model.learn(1000, callback=[eval_callback, checkpoint, StopAfter()], log_interval=1)
    assert model.num_timesteps == 250
    assert eval_callback.last_mean_reward > -np.inf
    assert (tmp_path / "pcac_200_steps.zip").exists()
    assert (tmp_path / "pcac_replay_buffer_200_steps.pkl").exists()
    header = (tmp_path / "progress.csv").read_text().splitlines()[0].split(",")
    for key in ["rollout/ep_rew_mean", "time/fps", "train/critic_loss", "train/actor_loss", "train/n_policies"]:
        assert key in header


def test_progress_bar():
    model = PCAC("MlpPolicy", "Pendulum-v1", **TINY, seed=0)
    model.learn(200, progress_bar=True)
    assert model.num_timesteps == 200


def test_vec_normalize():
    env = VecNormalize(make_vec_env("Pendulum-v1", n_envs=2, seed=0), gamma=0.99)
    model = PCAC("MlpPolicy", env, **TINY, seed=0)
    model.learn(400)
    # Rows hold the normalised observations the policies acted on
    stored = model.replay_buffer.data["obs"][:400]
    assert np.abs(stored).max() <= env.clip_obs
    mean, _ = evaluate_policy(model, env, n_eval_episodes=1)
    assert np.isfinite(mean)


def test_several_actors_share_the_critic():
    model = PCAC("MlpPolicy", "Pendulum-v1", n_actors=3, **TINY, seed=0)
    before = [actor.params.detach().clone() for actor in model.actors]
    model.learn(600)
    assert len(model.actors) == model.n_actors == 3
    # Every actor is updated at every update step
    assert all(not np.allclose(b, actor.params.detach()) for b, actor in zip(before, model.actors))
    results = model.evaluate_actors(make_vec_env("Pendulum-v1"), n_eval_episodes=1)
    assert len(results) == 3
    assert model.actor is model.actors[int(np.argmax([mean for mean, _ in results]))]
    model.select_actor(1)
    assert model.actor is model.actors[1]


def test_automatic_actor_choice_ignores_fresh_networks():
    # Half the exploration rollouts are fresh networks: they say nothing of the actor they replaced
    model = PCAC("MlpPolicy", "Pendulum-v1", n_actors=2, epsilon=0.5, random_policy_prob=0.5, **TINY, seed=0)
    rollouts = []
    store = model._store_rollout
    model._store_rollout = lambda rollout: (rollouts.append(rollout), store(rollout))  # type: ignore[method-assign]
    model.learn(4000)
    made_from_actors = [rollout for rollout in rollouts if rollout.actor_index is not None]
    assert 0 < len(made_from_actors) < len(rollouts) == 20
    # Each actor's record is the returns of the rollouts made from it, the active actor the best mean
    for index, returns in enumerate(model._actor_returns):
        expected = [float(rollout.rewards.sum()) for rollout in made_from_actors if rollout.actor_index == index]
        np.testing.assert_allclose(list(returns), expected[-model.actor_window :])
    means = [np.mean(returns) if returns else -np.inf for returns in model._actor_returns]
    assert model.actor is model.actors[int(np.argmax(means))]


@pytest.mark.parametrize("value_input", ["state", "start_state"])
def test_normalized_targets_follow_stored_returns(value_input):
    model = PCAC("MlpPolicy", "Pendulum-v1", value_input=value_input, normalize_targets=True, **TINY, seed=0)
    model.learn(2000)
    targets = model.replay_buffer.data["target"][: model.replay_buffer.size()]
    # RunningMeanStd starts from a prior of weight 1e-4: negligible after 10 episodes
    np.testing.assert_allclose(model.target_rms.mean, targets.mean(), rtol=1e-3)
    np.testing.assert_allclose(model.target_rms.var, targets.var(), rtol=5e-2)
    scaled = model._critic_targets(model.replay_buffer.sample(256)).numpy()
    assert abs(scaled.mean()) < 0.5 and 0.5 < scaled.std() < 1.5
