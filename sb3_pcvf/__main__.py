"""
Train State PCAC (thesis Table 1 settings) and print its evaluation::

    python -m sb3_pcvf [--env Pendulum-v1] [--timesteps 200000] [--seed 0] [--save pcac_pendulum]
"""

import argparse

import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

from sb3_pcvf import PCAC


def main() -> None:
    parser = argparse.ArgumentParser(description="Train State PCAC and print its evaluation.")
    parser.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id")
    parser.add_argument("--timesteps", type=int, default=200_000, help="training env steps")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-episodes", type=int, default=20, help="deterministic evaluation episodes")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (1 is fastest for these networks)")
    parser.add_argument("--save", default=None, help="path to save the trained model to")
    parser.add_argument("--verbose", type=int, default=0)
    args = parser.parse_args()
    if args.timesteps <= 0:
        parser.error(f"--timesteps must be > 0, got {args.timesteps}")

    th.set_num_threads(args.threads)
    model = PCAC("MlpPolicy", args.env, seed=args.seed, verbose=args.verbose)
    model.learn(total_timesteps=args.timesteps, progress_bar=False)
    if args.save:
        model.save(args.save)
    mean, std = evaluate_policy(model, make_vec_env(args.env, seed=args.seed + 1000), n_eval_episodes=args.eval_episodes)
    print(f"State PCAC on {args.env} after {args.timesteps} steps (seed {args.seed}): "
          f"evaluation return {mean:.1f} +/- {std:.1f} over {args.eval_episodes} episodes")


if __name__ == "__main__":
    main()
