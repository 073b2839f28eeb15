"""
Train a PCVF algorithm at the thesis's Pendulum settings and print its evaluation::

    python -m sb3_pcvf [--algo cmp_ss_pcac] [--env Pendulum-v1] [--timesteps 500000] [--seed 0] [--save model]

``cmp_ss_pcac`` (the default) is Comparing Start State PCAC with the thesis's Table 6 settings, the
variant that learned Pendulum-v1 in our benchmarks; ``pcac`` is State PCAC with Table 1's.
"""

import argparse
from typing import Callable

import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

from sb3_pcvf import PCAC, ComparingPCAC

# Name and constructor (env, seed, verbose) of each algorithm; the classes' defaults are the thesis's Pendulum settings
ALGORITHMS: dict[str, tuple[str, Callable[[str, int, int], BaseAlgorithm]]] = {
    "cmp_ss_pcac": (
        "Comparing Start State PCAC",
        lambda env, seed, verbose: ComparingPCAC(
            "MlpPolicy",
            env,
            value_input="start_state",
            embedding_kwargs=dict(n_probes=256),
            buffer_size=1000,
            seed=seed,
            verbose=verbose,
        ),  # fmt: skip
    ),
    "pcac": ("State PCAC", lambda env, seed, verbose: PCAC("MlpPolicy", env, seed=seed, verbose=verbose)),
}


def main() -> None:
    parser = argparse.ArgumentParser(description="Train a PCVF algorithm and print its evaluation.")
    parser.add_argument("--algo", choices=list(ALGORITHMS), default="cmp_ss_pcac", help="algorithm (thesis settings)")
    parser.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id")
    parser.add_argument("--timesteps", type=int, default=500_000, help="training env steps")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=20, help="deterministic evaluation episodes")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (1 is fastest for these networks)")
    parser.add_argument("--save", default=None, help="path to save the trained model to")
    parser.add_argument("--verbose", type=int, default=0)
    args = parser.parse_args()
    if args.timesteps <= 0:
        parser.error(f"--timesteps must be > 0, got {args.timesteps}")

    th.set_num_threads(args.threads)
    name, make_model = ALGORITHMS[args.algo]
    model = make_model(args.env, args.seed, args.verbose)
    model.learn(total_timesteps=args.timesteps, progress_bar=False)
    if args.save:
        model.save(args.save)
    mean, std = evaluate_policy(model, make_vec_env(args.env, seed=args.seed + 1000), n_eval_episodes=args.eval_episodes)
    print(f"{name} on {args.env} after {args.timesteps} steps (seed {args.seed}): "
          f"evaluation return {mean:.1f} +/- {std:.1f} over {args.eval_episodes} episodes")  # fmt: skip


if __name__ == "__main__":
    main()
