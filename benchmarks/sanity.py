"""
Sanity run of one algorithm class on Pendulum-v1 with its default settings: train, then evaluate
10 deterministic episodes; prints one JSON line::

    python benchmarks/sanity.py CLASS STEPS SEED ['{"kwarg": value}']

The sanity logs in ``benchmarks/results/sanity/`` were printed by this script.
"""

import json
import sys
import time

import torch
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

import sb3_pcvf


def main() -> None:
    torch.set_num_threads(1)
    name, steps, seed = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    kwargs = json.loads(sys.argv[4]) if len(sys.argv) > 4 else {}
    model = getattr(sb3_pcvf, name)("MlpPolicy", "Pendulum-v1", seed=seed, **kwargs)
    start = time.time()
    model.learn(steps)
    train_s = time.time() - start
    mean, std = evaluate_policy(model, make_vec_env("Pendulum-v1", seed=1000 + seed), n_eval_episodes=10)
    ep_rew_mean = float(sum(info["r"] for info in model.ep_info_buffer) / len(model.ep_info_buffer))
    print(
        json.dumps(
            dict(
                algo=name,
                kwargs=kwargs,
                steps=steps,
                seed=seed,
                mean=round(mean, 1),
                std=round(std, 1),
                train_s=round(train_s),
                ep_rew_mean=round(ep_rew_mean, 1),
            )
        ),
        flush=True,
    )


if __name__ == "__main__":
    main()
