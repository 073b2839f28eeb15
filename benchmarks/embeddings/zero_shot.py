"""
Zero-shot policy improvement (Faccio et al. 2022; Harb et al. 2020): after Start State PCAC has
trained a critic ``V(phi(pi))`` on Pendulum-v1 (fingerprint, 512 probes, thesis Table 1 settings,
a buffer of 1000 episodes), the critic is frozen and freshly initialised policies are improved by
gradient ascent on the critic's value alone, with no environment step; their deterministic returns
are compared with the best policies in the replay buffer and with the trained actor.

"Best buffer policy": the ``--top-k`` buffer policies with the highest stored (discounted) episode
return are re-evaluated on the same evaluation episodes and the best mean is kept. The trained model
and buffer are cached under ``benchmarks/results/tmp/embeddings/``; a critic seed whose rows are in
``zero_shot.csv`` is skipped, so the script resumes::

    python -m benchmarks.embeddings.zero_shot --timesteps 100000 --seeds 0 1
"""

import argparse
import csv
import datetime
from pathlib import Path
from typing import Any

import numpy as np
import torch as th

from benchmarks.embeddings.rollouts import evaluate
from benchmarks.results_csv import append_rows, finished_keys
from benchmarks.thesis_settings import THESIS_PCAC_OPTIONS

RESULTS_DIR = Path(__file__).parents[1] / "results" / "embeddings"
CACHE_DIR = Path(__file__).parents[1] / "results" / "tmp" / "embeddings"
ENV_ID = "Pendulum-v1"
CHECKPOINTS = (0, 10, 30, 100, 300, 1000, 3000)
COLUMNS = ["seed", "timesteps", "policy", "init_seed", "ascent_steps", "critic_value", "eval_mean", "eval_std", "date"]


def train_critic(seed: int, timesteps: int, cache_dir: Path) -> Any:
    """
    :param seed: Seed of Start State PCAC
    :param timesteps: Training env steps
    :param cache_dir: Where the trained model and its buffer are cached
    :return: The trained (or cached) model, with its replay buffer
    """
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf import PCAC

    path = cache_dir / f"ss_pcac_seed{seed}_{timesteps}"
    env = make_vec_env(ENV_ID, seed=seed)
    if path.with_suffix(".zip").exists() and path.with_suffix(".pkl").exists():
        model = PCAC.load(path.with_suffix(".zip"), env=env)
        model.load_replay_buffer(path.with_suffix(".pkl"))
        return model
    model = PCAC("MlpPolicy", env, value_input="start_state", buffer_size=1000, **THESIS_PCAC_OPTIONS, seed=seed)
    model.learn(timesteps)
    cache_dir.mkdir(parents=True, exist_ok=True)
    model.save(path.with_suffix(".zip"))
    model.save_replay_buffer(path.with_suffix(".pkl"))
    return model


def critic_value(model: Any, params: th.Tensor) -> th.Tensor:
    """
    :param model: A Start State PCAC model
    :param params: Policy parameter vectors ``(B, P)``
    :return: The critic's values ``(B,)`` (differentiable in ``params``)
    """
    return model.critic(model.critic.embed(params))


def ascend(
    model: Any, init_seed: int, checkpoints: tuple[int, ...], learning_rate: float
) -> list[tuple[int, np.ndarray, float]]:
    """
    Gradient ascent of a fresh policy on the frozen critic, with Adam.

    :param model: A Start State PCAC model
    :param init_seed: Seed of the fresh policy's initialisation
    :param checkpoints: Ascent steps at which the policy is returned
    :param learning_rate: Adam learning rate
    :return: ``(steps, parameters, critic value)`` at each checkpoint
    """
    model.critic.requires_grad_(False)
    th.manual_seed(init_seed)
    params = th.nn.Parameter(model.functional_policy.init_params(1)[0])
    optimizer = th.optim.Adam([params], lr=learning_rate)
    snapshots = []
    for step in range(max(checkpoints) + 1):
        value = critic_value(model, params[None])[0]
        if step in checkpoints:
            snapshots.append((step, params.detach().numpy().copy(), value.item()))
        optimizer.zero_grad()
        (-value).backward()
        optimizer.step()
    return snapshots


def study(
    seed: int, timesteps: int, n_inits: int, top_k: int, eval_episodes: int, learning_rate: float, cache_dir: Path
) -> list[dict[str, Any]]:
    """
    :param seed: Seed of the critic's training run
    :param timesteps: Its env steps
    :param n_inits: Fresh policies improved zero-shot
    :param top_k: Buffer policies re-evaluated to find the best one
    :param eval_episodes: Deterministic evaluation episodes of every policy (same reset seeds for all)
    :param learning_rate: Adam learning rate of the ascent
    :param cache_dir: Model cache
    :return: CSV rows
    """
    model = train_critic(seed, timesteps, cache_dir)
    policy, eval_seed = model.functional_policy, seed + 10_000
    date = datetime.date.today().isoformat()
    base = dict(seed=seed, timesteps=timesteps, date=date)
    rows = []

    def add(name: str, params: np.ndarray, init_seed: int, steps: int) -> None:
        with th.no_grad():
            value = critic_value(model, th.as_tensor(params, dtype=th.float32)[None]).item()
        mean, std = evaluate(ENV_ID, policy, params, eval_episodes, eval_seed)
        rows.append(dict(base, policy=name, init_seed=init_seed, ascent_steps=steps, critic_value=round(value, 2),
                         eval_mean=round(mean, 1), eval_std=round(std, 1)))  # fmt: skip

    buffer = model.replay_buffer
    size = buffer.size()
    targets = buffer.data["target"][:size]
    best_rows = np.argsort(targets)[::-1][:top_k]
    candidates = buffer.bank.get(buffer.policy_ids[best_rows])
    scores = [evaluate(ENV_ID, policy, params, eval_episodes, eval_seed)[0] for params in candidates]
    add("best_buffer", candidates[int(np.argmax(scores))], -1, 0)
    add("actor", model.actor.params.detach().numpy().copy(), -1, 0)
    for init_seed in range(n_inits):
        for steps, params, _ in ascend(model, 1000 + init_seed, CHECKPOINTS, learning_rate):
            add("zero_shot", params, init_seed, steps)
    return rows


def plot(path: Path, output: Path) -> None:
    """
    :param path: ``zero_shot.csv``
    :param output: PNG file: return and critic value against ascent steps, per critic seed
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(path) as file:
        rows = list(csv.DictReader(file))
    seeds = sorted({int(row["seed"]) for row in rows})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for index, seed in enumerate(seeds):
        color = f"C{index}"
        mine = [row for row in rows if int(row["seed"]) == seed]
        zero = [row for row in mine if row["policy"] == "zero_shot"]
        steps = sorted({int(row["ascent_steps"]) for row in zero})
        for ax, column in zip(axes, ("eval_mean", "critic_value")):
            values = np.array([[float(row[column]) for row in zero if int(row["ascent_steps"]) == step] for step in steps])
            x = [step + 1 for step in steps]
            ax.plot(x, values.mean(1), "o-", color=color, label=f"zero-shot, critic seed {seed} ({values.shape[1]} inits)")
            ax.fill_between(x, values.mean(1) - values.std(1), values.mean(1) + values.std(1), color=color, alpha=0.2)
            for name, style in (("best_buffer", "--"), ("actor", ":")):
                ref = [float(row[column]) for row in mine if row["policy"] == name]
                ax.axhline(ref[0], color=color, ls=style, label=f"{name.replace('_', ' ')}, seed {seed}")
    axes[0].set_ylabel("evaluation return (undiscounted)")
    axes[1].set_ylabel("critic value (discounted return estimate)")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_xlabel("ascent steps + 1 (no environment steps)")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Zero-shot improvement of fresh policies on a frozen Start State PCAC critic (Pendulum-v1)")
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--timesteps", type=int, default=100_000)
    parser.add_argument("--n-inits", type=int, default=5)
    parser.add_argument("--top-k", type=int, default=20)
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--learning-rate", type=float, default=1e-3)
    parser.add_argument("--output-dir", type=Path, default=RESULTS_DIR)
    parser.add_argument("--cache-dir", type=Path, default=CACHE_DIR)
    args = parser.parse_args()
    th.set_num_threads(1)
    results = args.output_dir / "zero_shot.csv"
    done = finished_keys(results, lambda row: (int(row["seed"]), int(row["timesteps"])))
    for seed in args.seeds:
        if (seed, args.timesteps) in done:
            continue
        rows = study(seed, args.timesteps, args.n_inits, args.top_k, args.eval_episodes, args.learning_rate, args.cache_dir)
        append_rows(results, COLUMNS, rows)
        for row in rows:
            if row["policy"] != "zero_shot" or row["ascent_steps"] in (0, max(CHECKPOINTS)):
                print(row, flush=True)
    plot(results, args.output_dir / "zero_shot.png")


if __name__ == "__main__":
    main()
