import argparse

import gymnasium as gym
import numpy as np
import pytest
from stable_baselines3.common.env_util import is_wrapped

pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
pytest.importorskip("rliable", reason="the bench extra is not installed: pip install -e .[bench]")
from benchmarks.final_policies import HalfCheetahFlips  # noqa: E402
from benchmarks.turnover import TURNOVER_PITCH, EndOnTurnover, torso_pitch  # noqa: E402
from sb3_pcvf.exp_manager import PCVFExperimentManager  # noqa: E402
from sb3_pcvf.zoo import register  # noqa: E402

register()

TRAIN_ENV_WRAPPER = {"train_env_wrapper": "benchmarks.turnover.EndOnTurnover"}


def pitch_torso(env: gym.Env, pitch: float) -> None:
    """Set the root's rotation about y (``qpos[2]``) of a HalfCheetah env, the rest of its state kept."""
    simulation = env.unwrapped
    qpos, qvel = simulation.data.qpos.copy(), simulation.data.qvel.copy()
    qpos[2] = pitch
    simulation.set_state(qpos, qvel)


def test_episode_ends_once_the_cheetah_turns_over():
    env = EndOnTurnover(gym.make("HalfCheetah-v5"))
    observation, _ = env.reset(seed=0)
    assert torso_pitch(env) == pytest.approx(abs(observation[1]))
    for _ in range(3):
        *_, terminated, truncated, _ = env.step(np.zeros(6, dtype=np.float32))
        assert not terminated and not truncated
    pitch_torso(env, 1.2)
    *_, terminated, _, _ = env.step(np.zeros(6, dtype=np.float32))
    assert torso_pitch(env) < TURNOVER_PITCH and not terminated
    pitch_torso(env, -2.5)
    observation, *_, terminated, truncated, _ = env.step(np.zeros(6, dtype=np.float32))
    assert torso_pitch(env) == pytest.approx(abs(observation[1])) and torso_pitch(env) > TURNOVER_PITCH
    assert terminated and not truncated


@pytest.mark.parametrize("wrapper", [EndOnTurnover, HalfCheetahFlips])
def test_torso_wrappers_reject_other_envs(wrapper):
    with pytest.raises(ValueError, match="torso pitch is that of a HalfCheetah env, got PendulumEnv"):
        wrapper(gym.make("Pendulum-v1"))


def make_manager(tmp_path, env_id: str, hyperparams: dict[str, str]) -> PCVFExperimentManager:
    """The experiment manager as ``python -m sb3_pcvf.train --algo cmp_ss_pcac -params ...`` builds it."""
    return PCVFExperimentManager(
        argparse.Namespace(), "cmp_ss_pcac", env_id, str(tmp_path), hyperparams=hyperparams, eval_freq=-1,
        n_timesteps=1000, seed=0, verbose=0, device="cpu",
    )  # fmt: skip


def test_train_env_wrapper_wraps_the_training_envs_only(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo may write its log here
    manager = make_manager(tmp_path, "HalfCheetah-v5", {**TRAIN_ENV_WRAPPER, "env_wrapper": "gymnasium.wrappers.RecordEpisodeStatistics"})
    model, _ = manager.setup_experiment()
    assert "train_env_wrapper" not in model.get_parameters() and not hasattr(model, "train_env_wrapper")
    train_env = model.get_env().envs[0]
    assert is_wrapped(train_env, EndOnTurnover) and is_wrapped(train_env, gym.wrappers.RecordEpisodeStatistics)
    # The zoo's env_wrapper inside, the training-only one around it
    assert isinstance(train_env, EndOnTurnover) and train_env.spec.max_episode_steps == 300
    eval_env = manager.create_envs(1, eval_env=True).envs[0]
    assert not is_wrapped(eval_env, EndOnTurnover) and is_wrapped(eval_env, gym.wrappers.RecordEpisodeStatistics)
    assert eval_env.spec.max_episode_steps == 1000
    assert is_wrapped(manager.create_envs(1, no_log=True).envs[0], EndOnTurnover)


def test_train_env_wrapper_on_the_wrong_env_is_a_clear_error(tmp_path):
    manager = make_manager(tmp_path, "Pendulum-v1", TRAIN_ENV_WRAPPER)
    with pytest.raises(ValueError, match="HalfCheetah env, got PendulumEnv"):
        manager.setup_experiment()
