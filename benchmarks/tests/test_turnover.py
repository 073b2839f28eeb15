import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
pytest.importorskip("rliable", reason="the bench extra is not installed: pip install -e .[bench]")
from benchmarks.final_policies import HalfCheetahFlips  # noqa: E402
from benchmarks.turnover import TURNOVER_PITCH, EndOnTurnover, torso_pitch  # noqa: E402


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


def test_turnover_penalty_lands_on_the_turning_step_only():
    plain, penalised = EndOnTurnover(gym.make("HalfCheetah-v5")), EndOnTurnover(gym.make("HalfCheetah-v5"), penalty=3000.0)
    for env in (plain, penalised):
        env.reset(seed=0)
    action = np.full(6, 0.5, dtype=np.float32)
    for _ in range(3):
        (*_, plain_reward, _, _, _), (*_, penalised_reward, _, _, _) = plain.step(action), penalised.step(action)
        assert penalised_reward == plain_reward
    for env in (plain, penalised):
        pitch_torso(env, 2.5)
    (*_, plain_reward, plain_end, _, _), (*_, penalised_reward, penalised_end, _, _) = (
        plain.step(action),
        penalised.step(action),
    )
    assert plain_end and penalised_end and penalised_reward == pytest.approx(plain_reward - 3000.0)


@pytest.mark.parametrize("penalty", [-1.0, float("nan"), float("inf")])
def test_turnover_penalty_rejects_what_is_no_cost(penalty):
    with pytest.raises(ValueError, match="penalty must be a finite number >= 0"):
        EndOnTurnover(gym.make("HalfCheetah-v5"), penalty=penalty)


@pytest.mark.parametrize("wrapper", [EndOnTurnover, HalfCheetahFlips])
def test_torso_wrappers_reject_other_envs(wrapper):
    with pytest.raises(ValueError, match="torso pitch is that of a HalfCheetah env, got PendulumEnv"):
        wrapper(gym.make("Pendulum-v1"))


def test_halfcheetah_flips_record_when_the_cheetah_turns_over():
    env = HalfCheetahFlips(gym.make("HalfCheetah-v5"))
    env.reset(seed=0)
    episode = env.episodes[-1]
    assert episode["flip_step"] == -1 and episode["max_abs_torso_angle"] < 0.2
    for _ in range(3):
        env.step(np.zeros(6, dtype=np.float32))
    assert episode["flip_step"] == -1
    # Pitch the torso past pi/2 (qpos[2] is the root's rotation about y, observation[1])
    pitch_torso(env, 2.5)
    observation, *_ = env.step(np.zeros(6, dtype=np.float32))
    assert episode["flip_step"] == 4 and episode["max_abs_torso_angle"] == pytest.approx(abs(observation[1]))
    assert episode["max_abs_torso_angle"] > np.pi / 2
    env.step(np.zeros(6, dtype=np.float32))
    assert episode["flip_step"] == 4
    env.reset(seed=1)
    assert len(env.episodes) == 2 and env.episodes[-1]["flip_step"] == -1
