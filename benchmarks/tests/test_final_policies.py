"""Re-evaluating the saved final policies of benchmark runs, and their table in the report."""

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pandas as pd
import pytest

pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
pytest.importorskip("rliable", reason="the bench extra is not installed: pip install -e .[bench]")

from stable_baselines3.common.env_util import make_vec_env  # noqa: E402
from stable_baselines3.common.evaluation import evaluate_policy  # noqa: E402
from stable_baselines3.common.vec_env import VecNormalize  # noqa: E402

from benchmarks import report  # noqa: E402
from benchmarks.evaluation import saved_eval_env  # noqa: E402
from benchmarks.final_policies import (  # noqa: E402
    COLUMNS,
    EPISODE_COLUMNS,
    SELECTION_EPISODES,
    PendulumAngles,
    evaluate_saved,
    final_policy_rows,
    saved_model_path,
)
from benchmarks.run import read_csv  # noqa: E402
from sb3_pcvf import PCAC  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
TINY = [
    "normalize_obs:False",
    "warmup_episodes:0",
    "policy_kwargs:dict(net_arch=dict(pi=[8],vf=[16]))",
    "embedding_kwargs:dict(n_probes=4)",
    "critic_steps:1",
    "actor_steps:1",
]


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory) -> Path:
    """A finished 400-step State PCAC run of the benchmark runner, trained under ``VecNormalize``."""
    folder = tmp_path_factory.mktemp("run")
    command = [
        sys.executable, "-m", "benchmarks.run", "--suite", "pendulum-pcvf", "--algos", "pcac", "--seeds", "0",
        "--timesteps", "400", "--n-evals", "1", "--eval-episodes", "1",
        "--results", str(folder / "results"), "--logs", str(folder / "logs"),
        "--params", *TINY, "normalize:dict(norm_obs=True,norm_reward=False)",
    ]  # fmt: skip
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    return folder


def test_saved_policy_is_evaluated_under_its_statistics_from_fixed_start_states(finished_run):
    model_path = saved_model_path(finished_run / "logs", "Pendulum-v1", "pcac", "pcac", 0)
    env = saved_eval_env(model_path, "Pendulum-v1", seed=3)
    assert isinstance(env, VecNormalize) and not env.training and not env.norm_reward
    # The statistics are the run's, not fresh ones
    assert not np.allclose(env.obs_rms.var, 1.0)
    first, starts = evaluate_saved(model_path, "pcac", "Pendulum-v1", episodes=2, eval_seed=3)
    again, starts_again = evaluate_saved(model_path, "pcac", "Pendulum-v1", episodes=2, eval_seed=3)
    assert first.shape == (2,) and np.all(first < 0)
    np.testing.assert_allclose(first, again)
    assert len(starts) == 2 and starts == starts_again and starts[0] != starts[1]
    # The start states are the evaluation seed's, whatever seed the model was trained with
    observation = make_vec_env("Pendulum-v1", seed=3).reset()[0]
    assert starts[0]["start_angle"] == pytest.approx(float(np.arctan2(observation[1], observation[0])), abs=1e-6)
    other = evaluate_saved(model_path, "pcac", "Pendulum-v1", episodes=2, eval_seed=4)[1]
    assert other[0]["start_angle"] != starts[0]["start_angle"]
    # Without saved statistics the env is the plain one
    assert not isinstance(saved_eval_env(finished_run / "elsewhere" / "Pendulum-v1.zip", "Pendulum-v1", seed=3), VecNormalize)


def pinned(model_path: Path, index: int) -> PCAC:
    model = PCAC.load(model_path)
    model.select_actor(index)
    return model


def seeded_env(seed: int):
    env = make_vec_env("Pendulum-v1", seed=seed)
    env.seed(seed)
    return env


def test_several_actors_are_evaluated_with_the_one_chosen_on_other_episodes(tmp_path):
    policy_kwargs = dict(net_arch=dict(pi=[8], vf=[16]))
    model = PCAC(
        "MlpPolicy", "Pendulum-v1", n_actors=3, embedding_kwargs=dict(n_probes=4), policy_kwargs=policy_kwargs, seed=0
    )
    model.learn(400)
    model_path = tmp_path / "Pendulum-v1.zip"
    model.save(model_path)
    returns, _ = evaluate_saved(model_path, "pcac", "Pendulum-v1", episodes=3, eval_seed=5)
    # The actor is the best on the episodes of the next evaluation seed; it is scored on the evaluation seed's
    selection = [
        evaluate_policy(pinned(model_path, k), seeded_env(6), n_eval_episodes=SELECTION_EPISODES)[0] for k in range(3)
    ]
    chosen = int(np.argmax(selection))
    expected, _ = evaluate_policy(pinned(model_path, chosen), seeded_env(5), n_eval_episodes=3, return_episode_rewards=True)
    np.testing.assert_allclose(returns, expected)


def test_rows_are_written_once_per_seed_and_episode_count(finished_run):
    results, logs = finished_run / "results", finished_run / "logs"
    rows = final_policy_rows("Pendulum-v1", ["pcac"], episodes=3, eval_seed=5, results=results, logs=logs)
    assert len(rows) == 1
    written = read_csv(results / "final_policies.csv")
    assert list(written[0]) == COLUMNS
    row = written[0]
    assert (row["algo"], row["seed"], row["env_steps"], row["episodes"], row["eval_seed"]) == ("pcac", "0", "400", "3", "5")
    assert float(row["eval_min"]) <= float(row["eval_p10"]) <= float(row["eval_mean"]) < 0
    episodes = read_csv(results / "final_policy_episodes.csv")
    assert list(episodes[0]) == EPISODE_COLUMNS and [int(episode["episode"]) for episode in episodes] == [0, 1, 2]
    returns = [float(episode["episode_return"]) for episode in episodes]
    assert np.mean(returns) == pytest.approx(float(row["eval_mean"]), abs=0.01)
    for episode in episodes:
        start, largest = abs(float(episode["start_angle"])), float(episode["max_abs_angle"])
        assert start <= largest <= np.pi and abs(float(episode["start_velocity"])) <= 1.0
    assert final_policy_rows("Pendulum-v1", ["pcac"], episodes=3, eval_seed=5, results=results, logs=logs) == []
    assert len(read_csv(results / "final_policies.csv")) == 1
    # A seed evaluated before the episodes were recorded gets its episodes, not a second row
    (results / "final_policy_episodes.csv").unlink()
    assert len(final_policy_rows("Pendulum-v1", ["pcac"], episodes=3, eval_seed=5, results=results, logs=logs)) == 1
    assert len(read_csv(results / "final_policies.csv")) == 1
    assert read_csv(results / "final_policy_episodes.csv") == episodes
    with pytest.raises(ValueError, match="--algos: no benchmark suite has a run labelled 'nope'"):
        final_policy_rows("Pendulum-v1", ["nope"], episodes=3, eval_seed=5, results=results, logs=logs)


def test_report_table_sets_the_runs_own_final_evaluation_beside_the_re_evaluation(tmp_path):
    summary = pd.DataFrame(
        dict(env="Pendulum-v1", algo="pcac", seed=[0, 1], env_steps=400, wall_s=1.0, eval_mean=[-150.0, -250.0],
             eval_std=10.0, eval_episodes=10, date="2026-12-16")
    )  # fmt: skip
    path = tmp_path / "final_policies.csv"
    pd.DataFrame(
        dict(env="Pendulum-v1", algo="pcac", seed=[0, 1], env_steps=400, episodes=100, eval_seed=1000,
             eval_mean=[-160.0, -300.0], eval_std=50.0, eval_p10=[-200.0, -700.0], eval_min=-900.0, date="2026-12-16")
    ).to_csv(path, index=False)  # fmt: skip
    text = report.final_policies(path, summary)
    assert "`python -m benchmarks.final_policies --algos pcac --episodes 100`" in text and "evaluation seed 1000" in text
    line = next(line for line in text.splitlines() if line.startswith("| Pendulum-v1 | `pcac`"))
    assert (
        line
        # Sample standard deviations (ddof=1) over the two seeds
        == "| Pendulum-v1 | `pcac` | 0,1 | 100 | -200.0 +/- 70.7 | **-230.0 +/- 99.0** | -160.0, -300.0 | -450.0 | 2026-12-16 |"
    )
    # One seed: no spread to show
    pd.read_csv(path).assign(algo="td3").head(1).to_csv(path, index=False)
    line = next(line for line in report.final_policies(path, summary.assign(algo="td3")).splitlines() if "| `td3`" in line)
    assert line == "| Pendulum-v1 | `td3` | 0 | 100 | -150.0 (1 seed) | **-160.0 (1 seed)** | -160.0 | -200.0 | 2026-12-16 |"
    # A label on another env is its own row, and its command names the env
    pd.read_csv(path).assign(env="HalfCheetah-v5", algo="cmp_ss_pcac", eval_mean=2000.0).to_csv(path, index=False)
    text = report.final_policies(path, summary.assign(env="HalfCheetah-v5", algo="cmp_ss_pcac", eval_mean=1000.0))
    assert "`python -m benchmarks.final_policies --algos cmp_ss_pcac --env HalfCheetah-v5 --episodes 100`" in text
    assert "| HalfCheetah-v5 | `cmp_ss_pcac` | 0 | 100 | 1000.0 (1 seed) | **2000.0 (1 seed)** |" in text


def test_pendulum_angles_record_the_start_state_and_a_fall():
    env = PendulumAngles(gym.make("Pendulum-v1"))
    for seed in range(20):
        observation, _ = env.reset(seed=seed)
        angle, velocity = env.unwrapped.state
        if abs(angle) < np.pi / 2:
            break
    episode = env.episodes[-1]
    assert episode["start_angle"] == pytest.approx(angle) and episode["start_velocity"] == pytest.approx(velocity)
    assert episode["max_abs_angle"] == pytest.approx(abs(angle))
    # Without torque a pendulum that starts above the horizontal falls past it
    for _ in range(100):
        env.step(np.zeros(1, dtype=np.float32))
    assert episode["max_abs_angle"] > np.pi / 2
    env.reset(seed=0)
    assert len(env.episodes) == seed + 2


def test_halfcheetah_episodes_are_recorded_by_the_re_evaluation(tmp_path):
    model = PCAC(
        "MlpPolicy",
        "HalfCheetah-v5",
        embedding_kwargs=dict(n_probes=4),
        policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
        seed=0,
    )
    model.learn(300)
    model.save(tmp_path / "HalfCheetah-v5.zip")
    returns, records = evaluate_saved(tmp_path / "HalfCheetah-v5.zip", "pcac", "HalfCheetah-v5", episodes=2, eval_seed=5)
    assert returns.shape == (2,) and len(records) == 2
    for record in records:
        assert set(record) == {"max_abs_torso_angle", "flip_step"}
        assert (record["flip_step"] >= 0) == (record["max_abs_torso_angle"] > np.pi / 2)


def test_report_counts_the_episodes_turned_over(tmp_path):
    path = tmp_path / "final_policy_flips.csv"
    pd.DataFrame(
        dict(env="HalfCheetah-v5", algo="cmp_ss_pcac", seed=[0, 0, 0, 1], episodes=[3, 3, 3, 1], eval_seed=1000,
             episode=[0, 1, 2, 0], episode_return=[3000.0, -500.0, 500.0, 1200.0],
             max_abs_torso_angle=[0.5, 3.5, 3.4, 1.2], flip_step=[-1, 100, 600, -1])
    ).to_csv(path, index=False)  # fmt: skip
    lines = [line for line in report.final_policy_flips(path).splitlines() if line.startswith("| `cmp_ss_pcac`")]
    assert lines == [
        "| `cmp_ss_pcac` | 0 | 3 | 1000.0 | 2 | 0.0 | 3000.0 | 350 |",
        "| `cmp_ss_pcac` | 1 | 1 | 1200.0 | 0 | - | 1200.0 | - |",
    ]


def test_report_breaks_the_returns_down_by_start_angle(tmp_path):
    path = tmp_path / "final_policy_episodes.csv"
    # Two seeds, two episodes each: one near upright and held, one from below the horizontal
    pd.DataFrame(
        dict(env="Pendulum-v1", algo="pcac", seed=[0, 0, 1, 1], episodes=2, eval_seed=1000, episode=[0, 1, 0, 1],
             episode_return=[-10.0, -300.0, -30.0, -500.0], start_angle=[0.3, -3.0, 0.3, -3.0],
             start_velocity=0.5, max_abs_angle=[0.3, 3.1, 2.0, 3.1])
    ).to_csv(path, index=False)  # fmt: skip
    line = next(line for line in report.final_policy_angles(path).splitlines() if line.startswith("| `pcac`"))
    assert line == "| `pcac` | 0,1 | 2 | -210.0 | -20.0 (1) | - | - | -400.0 (1) | 50% of 1 |"
