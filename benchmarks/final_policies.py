"""
The final policies of finished benchmark runs (:mod:`benchmarks.run`) evaluated again on more episodes
than the runs' own last evaluation (10), to tell a policy that fails from part of the start states from
an unlucky draw of 10. Each seed's model as the zoo saved it at the end of training
(``<logs>/<env>/<label>/seed<k>/<key>/<env>_1/<env>.zip``) is evaluated deterministically on full-length
episodes, under the ``VecNormalize`` statistics saved with it, from the same start states for every
model (one evaluation seed). One row per (env, label, seed, episodes) goes to
``benchmarks/results/final_policies.csv``: ``env, algo, seed, env_steps, episodes, eval_seed, eval_mean,
eval_std, eval_p10, eval_min, date`` (``eval_p10``: the 10th percentile of the episode returns).
Finished rows are skipped, so the script resumes::

    python -m benchmarks.final_policies --algos cmp_ss_pcac-lin_lr_both-2M cmp_ss_pcac-norm_obs-lin_lr-2M
"""

import argparse
import datetime
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.results_csv import append_rows, finished_keys
from benchmarks.run import LOGS, RESULTS, read_csv
from benchmarks.suites import find_spec

COLUMNS = ["env", "algo", "seed", "env_steps", "episodes", "eval_seed", "eval_mean", "eval_std", "eval_p10", "eval_min", "date"]
EVAL_SEED = 1_000


def saved_model_path(logs: Path, env: str, label: str, key: str, seed: int) -> Path:
    """
    :param logs: The zoo's log folder of :mod:`benchmarks.run`
    :param env: Environment id
    :param label: Run label
    :param key: The run's zoo key
    :param seed: Seed
    :return: Where the zoo saved the run's final model
    """
    return logs / env / label / f"seed{seed}" / key / f"{env}_1" / f"{env}.zip"


def evaluate_saved(model_path: Path, key: str, env: str, episodes: int, eval_seed: int) -> np.ndarray:
    """
    :param model_path: A model saved by the zoo
    :param key: Its zoo key
    :param env: Its environment id
    :param episodes: Deterministic evaluation episodes
    :param eval_seed: Seed of the evaluation env (the same start states for every model)
    :return: The episode returns
    """
    import torch as th
    from rl_zoo3.utils import ALGOS
    from stable_baselines3.common.evaluation import evaluate_policy

    from benchmarks.evaluation import saved_eval_env
    from sb3_pcvf.zoo import register

    th.set_num_threads(1)
    register()
    eval_env = saved_eval_env(model_path, env, eval_seed)
    model = ALGOS[key].load(model_path, env=eval_env)
    returns, _ = evaluate_policy(model, eval_env, n_eval_episodes=episodes, deterministic=True, return_episode_rewards=True)
    return np.asarray(returns, dtype=float)


def final_policy_rows(
    env: str, labels: list[str], episodes: int, eval_seed: int, results: Path, logs: Path
) -> list[dict[str, Any]]:
    """
    Evaluate the saved final model of every finished seed of ``labels`` not yet in ``final_policies.csv``.

    :param env: Environment id
    :param labels: Run labels (``benchmarks.suites``)
    :param episodes: Deterministic evaluation episodes per model
    :param eval_seed: Seed of the evaluation env
    :param results: Folder of ``summary.csv`` and ``final_policies.csv``
    :param logs: The zoo's log folder of :mod:`benchmarks.run`
    :return: The new rows (also appended to ``final_policies.csv`` one by one)
    """
    path = results / "final_policies.csv"
    done = finished_keys(path, lambda row: (row["env"], row["algo"], int(row["seed"]), int(row["episodes"])))
    finished = [row for row in read_csv(results / "summary.csv") if row["env"] == env]
    rows = []
    for label in labels:
        spec = find_spec(env, label)
        if spec is None:
            raise ValueError(f"--algos: no benchmark suite has a run labelled {label!r} on {env}")
        # A seed trained again (a longer budget) has several summary rows; its saved model is the latest run's
        latest = {int(row["seed"]): row for row in finished if row["algo"] == label}
        for seed, summary_row in latest.items():
            if (env, label, seed, episodes) in done:
                continue
            model_path = saved_model_path(logs, env, label, spec.key, seed)
            if not model_path.exists():
                print(f"{label} seed {seed}: no saved model at {model_path}, skipped", flush=True)
                continue
            returns = evaluate_saved(model_path, spec.key, env, episodes, eval_seed)
            row = dict(
                env=env, algo=label, seed=seed, env_steps=summary_row["env_steps"], episodes=episodes, eval_seed=eval_seed,
                eval_mean=round(float(returns.mean()), 2), eval_std=round(float(returns.std()), 2),
                eval_p10=round(float(np.percentile(returns, 10)), 2), eval_min=round(float(returns.min()), 2),
                date=datetime.date.today().isoformat(),
            )  # fmt: skip
            append_rows(path, COLUMNS, [row])
            print(row, flush=True)
            rows.append(row)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algos", nargs="+", required=True, help="run labels of benchmarks.suites")
    parser.add_argument("--env", default="Pendulum-v1")
    parser.add_argument("--episodes", type=int, default=100, help="deterministic evaluation episodes per model")
    parser.add_argument("--eval-seed", type=int, default=EVAL_SEED, help="seed of the evaluation env")
    parser.add_argument("--results", type=Path, default=RESULTS, help="folder of summary.csv and final_policies.csv")
    parser.add_argument("--logs", type=Path, default=LOGS, help="the zoo's log folder of benchmarks.run")
    args = parser.parse_args()
    if args.episodes <= 0:
        parser.error(f"--episodes must be > 0, got {args.episodes}")
    final_policy_rows(args.env, args.algos, args.episodes, args.eval_seed, args.results, args.logs)


if __name__ == "__main__":
    main()
