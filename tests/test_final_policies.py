"""Re-evaluating the saved final policies of benchmark runs, and their table in the report."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
pytest.importorskip("rliable", reason="the bench extra is not installed: pip install -e .[bench]")

from stable_baselines3.common.vec_env import VecNormalize  # noqa: E402

from benchmarks import report  # noqa: E402
from benchmarks.evaluation import saved_eval_env  # noqa: E402
from benchmarks.final_policies import COLUMNS, evaluate_saved, final_policy_rows, saved_model_path  # noqa: E402
from benchmarks.run import read_csv  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TINY = ["policy_kwargs:dict(net_arch=dict(pi=[8],vf=[16]))", "embedding_kwargs:dict(n_probes=4)", "critic_steps:1", "actor_steps:1"]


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
    first = evaluate_saved(model_path, "pcac", "Pendulum-v1", episodes=2, eval_seed=3)
    again = evaluate_saved(model_path, "pcac", "Pendulum-v1", episodes=2, eval_seed=3)
    assert first.shape == (2,) and np.all(first < 0)
    np.testing.assert_allclose(first, again)
    # Without saved statistics the env is the plain one
    assert not isinstance(saved_eval_env(finished_run / "elsewhere" / "Pendulum-v1.zip", "Pendulum-v1", seed=3), VecNormalize)


def test_rows_are_written_once_per_seed_and_episode_count(finished_run):
    results, logs = finished_run / "results", finished_run / "logs"
    rows = final_policy_rows("Pendulum-v1", ["pcac"], episodes=3, eval_seed=5, results=results, logs=logs)
    assert len(rows) == 1
    written = read_csv(results / "final_policies.csv")
    assert list(written[0]) == COLUMNS
    row = written[0]
    assert (row["algo"], row["seed"], row["env_steps"], row["episodes"], row["eval_seed"]) == ("pcac", "0", "400", "3", "5")
    assert float(row["eval_min"]) <= float(row["eval_p10"]) <= float(row["eval_mean"]) < 0
    assert final_policy_rows("Pendulum-v1", ["pcac"], episodes=3, eval_seed=5, results=results, logs=logs) == []
    assert len(read_csv(results / "final_policies.csv")) == 1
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
    assert "--algos pcac --episodes 100" in text and "evaluation seed 1000" in text
    line = next(line for line in text.splitlines() if line.startswith("| `pcac`"))
    assert line == "| `pcac` | 0,1 | 100 | -200.0 +/- 50.0 | **-230.0 +/- 70.0** | -160.0, -300.0 | -450.0 | 2026-12-16 |"
