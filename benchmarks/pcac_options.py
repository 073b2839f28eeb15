"""
How State PCAC (thesis Table 1) handles time limits and the scale of its targets, measured on
Pendulum-v1, whose 200-step time limit is the only way an episode ends:

- ``thesis``: the time limit ends the Monte Carlo sum (the default);
- ``time_feature``: sb3-contrib's ``TimeFeatureWrapper`` tells the critic (and the policy) the time left;
- ``normalize_targets``: targets standardised with running statistics;
- ``normalize_obs``: observations normalised by ``VecNormalize`` (rewards not), as the thesis fed
  normalised observations to policy and critic; evaluation uses the training statistics, frozen.

Each (variant, seed) trains for ``--timesteps`` env steps, then is evaluated deterministically on
``--eval-episodes`` full-length episodes. One CSV row per finished run goes to
``benchmarks/results/pcac_options.csv``; finished runs are skipped, so the script resumes::

    python -m benchmarks.pcac_options --timesteps 100000 --seeds 0 1 2 --workers 2
"""

import argparse
import csv
import datetime
import multiprocessing
import time
from pathlib import Path

from benchmarks.results_csv import append_rows, finished_keys
from benchmarks.thesis_settings import THESIS_PCAC_OPTIONS

RESULTS = Path(__file__).parent / "results" / "pcac_options.csv"
COLUMNS = ["variant", "seed", "env_steps", "wall_s", "eval_mean", "eval_std", "eval_episodes", "date"]
VARIANTS = ("thesis", "time_feature", "normalize_targets", "normalize_obs")
ENV_ID = "Pendulum-v1"


def run(variant: str, seed: int, timesteps: int, eval_episodes: int) -> dict:
    """
    :param variant: One of ``VARIANTS``
    :param seed: Seed
    :param timesteps: Training env steps
    :param eval_episodes: Deterministic evaluation episodes
    :return: The CSV row
    """
    import torch as th
    from sb3_contrib.common.wrappers import TimeFeatureWrapper
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.evaluation import evaluate_policy
    from stable_baselines3.common.vec_env import VecNormalize

    from sb3_pcvf import PCAC

    th.set_num_threads(1)
    wrapper = TimeFeatureWrapper if variant == "time_feature" else None
    env = make_vec_env(ENV_ID, seed=seed, wrapper_class=wrapper)
    if variant == "normalize_obs":
        env = VecNormalize(env, norm_obs=True, norm_reward=False)
    model = PCAC("MlpPolicy", env, **{**THESIS_PCAC_OPTIONS, "normalize_targets": variant == "normalize_targets"}, seed=seed)
    start = time.perf_counter()
    model.learn(timesteps)
    wall = time.perf_counter() - start
    eval_env = make_vec_env(ENV_ID, seed=seed + 10_000, wrapper_class=wrapper)
    if variant == "normalize_obs":
        eval_env = VecNormalize(eval_env, norm_obs=True, norm_reward=False, training=False)
        eval_env.obs_rms = env.obs_rms.copy()
    mean, std = evaluate_policy(model, eval_env, n_eval_episodes=eval_episodes, deterministic=True)
    return dict(
        variant=variant,
        seed=seed,
        env_steps=model.num_timesteps,
        wall_s=round(wall, 1),
        eval_mean=round(float(mean), 1),
        eval_std=round(float(std), 1),
        eval_episodes=eval_episodes,
        date=datetime.date.today().isoformat(),
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--timesteps", type=int, default=100_000)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS))
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2, help="parallel runs (at most 2 on this machine)")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()

    done = finished_keys(args.output, lambda row: (row["variant"], int(row["seed"]), int(row["env_steps"])))
    todo = [
        (variant, seed, args.timesteps, args.eval_episodes)
        for seed in args.seeds
        for variant in args.variants
        if (variant, seed, args.timesteps) not in done
    ]
    args.output.parent.mkdir(parents=True, exist_ok=True)
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        for row in pool.imap_unordered(_run_star, todo):
            append_rows(args.output, COLUMNS, [row])
            print(row, flush=True)
    summarize(args.output, args.timesteps)


def summarize(path: Path, timesteps: int) -> None:
    """
    Print, per variant, the mean and standard deviation over seeds of the evaluation return.

    :param path: The results CSV
    :param timesteps: Budget of the runs to summarise
    """
    import numpy as np

    with open(path) as file:
        rows = [row for row in csv.DictReader(file) if int(row["env_steps"]) == timesteps]
    for variant in VARIANTS:
        returns = [float(row["eval_mean"]) for row in rows if row["variant"] == variant]
        if returns:
            print(
                f"{variant:>18}: {np.mean(returns):8.1f} +/- {np.std(returns):6.1f} over {len(returns)} seeds at {timesteps} steps"
            )


def _run_star(args: tuple) -> dict:
    return run(*args)


if __name__ == "__main__":
    main()
