"""
Learned probe states (thesis 4.5, Figures 10-12) and fixed random probes (section 6's suggestion).

State PCAC (thesis Table 1 defaults: [512, 512, 512] critic, 3-64-1 policy, no observation
normalisation, so probe states are raw Pendulum-v1 observations ``(cos, sin, angular velocity)`` and
need no de-normalisation) learns Pendulum-v1 with one of ``CONFIGS``:

- ``fingerprint-128`` / ``fingerprint-10``: learned probe states (standard-normal initialisation);
- ``random_probes-128`` / ``random_probes-10``: the same probes drawn once and frozen;
- ``neuron-xavier`` / ``neuron-normal``: the neuron embedding (124-d neuron vectors, thesis 4.5)
  whose input neuron vectors, transposed, read as 124 states.

For each run the probe states before and after training go to ``probes/<config>_seed<seed>_<steps>.npz``
and one CSV row to ``probes.csv``: the deterministic evaluation return, the fraction of probes within
0.1 of the unit circle (``|sqrt(cos^2 + sin^2) - 1| < 0.1``) before and after training, the fraction
that are reachable observations (within 0.1 of the circle and ``|velocity| <= 8``), and the mean
distance a probe moved. Finished runs are skipped, so the script resumes::

    python -m benchmarks.embeddings.probes --timesteps 100000 --seeds 0 1 --configs fingerprint-128 random_probes-128
    python -m benchmarks.embeddings.probes --plot --timesteps 100000

A model trained elsewhere (a run of :mod:`benchmarks.run` that learned the task) is read instead of
trained with ``--saved-model`` (its initial probes are rebuilt from its saved seed, see :func:`run_saved`).
If the zoo trained it under ``VecNormalize`` (``<model folder>/Pendulum-v1/vecnormalize.pkl`` exists), its probes
live in normalised observation space: they are de-normalised with the saved statistics (the initial ones with
the statistics at the start, mean 0 and variance 1) and the model is evaluated under them::

    python -m benchmarks.embeddings.probes --saved-model logs/benchmarks/Pendulum-v1/cmp_ss_pcac/seed1/cmp_ss_pcac/Pendulum-v1_1/Pendulum-v1.zip \\
        --algo cmp_ss_pcac --label cmp_ss_pcac-run
"""

import argparse
import datetime
import time
from pathlib import Path
from typing import Any, Optional

import numpy as np

from benchmarks.results_csv import append_rows, finished_keys
from benchmarks.thesis_settings import THESIS_PCAC_OPTIONS

RESULTS_DIR = Path(__file__).parents[1] / "results" / "embeddings"
ENV_ID = "Pendulum-v1"
MAX_SPEED = 8.0
CONFIGS: dict[str, tuple[str, dict[str, Any]]] = {
    "fingerprint-128": ("fingerprint", dict(n_probes=128)),
    "fingerprint-10": ("fingerprint", dict(n_probes=10)),
    "random_probes-128": ("random_probes", dict(n_probes=128)),
    "random_probes-10": ("random_probes", dict(n_probes=10)),
    "neuron-xavier": ("neuron", dict(embedding_dim=124, input_init="xavier")),
    "neuron-normal": ("neuron", dict(embedding_dim=124, input_init="normal")),
}
COLUMNS = [
    "config", "embedding", "n_probes", "seed", "env_steps", "wall_s", "eval_mean", "eval_std", "eval_episodes",
    "frac_circle_before", "frac_circle_after", "frac_reachable_after", "mean_shift", "date",
]  # fmt: skip


def probe_states(embedding: Any) -> np.ndarray:
    """
    :param embedding: A fingerprint (probe states) or neuron (input neuron vectors) embedding
    :return: Its probe states as observations ``(n, obs_dim)``
    """
    states = embedding.probes if hasattr(embedding, "probes") else embedding.input_embeddings.T
    return states.detach().cpu().numpy().copy()


def near_circle(states: np.ndarray, tolerance: float = 0.1) -> np.ndarray:
    """
    :param states: Pendulum observations ``(n, 3)``: cos, sin, angular velocity
    :param tolerance: Allowed distance from the unit circle
    :return: Boolean mask of the states within ``tolerance`` of the unit circle
    """
    return np.abs(np.hypot(states[:, 0], states[:, 1]) - 1.0) < tolerance


def run(config: str, seed: int, timesteps: int, eval_episodes: int, output_dir: Path) -> dict[str, Any]:
    """
    :param config: One of ``CONFIGS``
    :param seed: Seed
    :param timesteps: Training env steps
    :param eval_episodes: Deterministic evaluation episodes
    :param output_dir: Folder of ``probes/``
    :return: The CSV row
    """
    import torch as th
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf import PCAC

    th.set_num_threads(1)
    embedding, embedding_kwargs = CONFIGS[config]
    model = PCAC("MlpPolicy", make_vec_env(ENV_ID, seed=seed), value_input="state", embedding=embedding,
                 embedding_kwargs=embedding_kwargs, **THESIS_PCAC_OPTIONS, seed=seed)  # fmt: skip
    before = probe_states(model.critic.embedding)
    start = time.perf_counter()
    model.learn(timesteps)
    wall = time.perf_counter() - start
    return probe_row(config, embedding, model, before, wall, eval_episodes, output_dir)


def run_saved(label: str, algo: str, model_path: Path, eval_episodes: int, output_dir: Path) -> dict[str, Any]:
    """
    The probe states of a model trained elsewhere (a :mod:`benchmarks.run` run through the zoo):
    the learned ones from the saved model; the initial ones by building the model's networks again
    from its saved seed and options, which draws the same initial probes (``_setup_model`` seeds
    every generator before it builds the networks).

    :param label: Name of the run in ``probes.csv`` (its ``config``)
    :param algo: The zoo key of the saved model (``sb3_pcvf.zoo.PCVF_ALGOS``)
    :param model_path: The saved model (``.zip``)
    :param eval_episodes: Deterministic evaluation episodes
    :param output_dir: Folder of ``probes/``
    :return: The CSV row (``wall_s`` empty: the training time is the run's own)
    """
    import gymnasium as gym
    import torch as th

    from sb3_pcvf.zoo import PCVF_ALGOS

    th.set_num_threads(1)
    model = PCVF_ALGOS[algo].load(model_path, env=gym.make(ENV_ID))
    initial = PCVF_ALGOS[algo].load(model_path, env=gym.make(ENV_ID))
    initial._setup_model()
    before = probe_states(initial.critic.embedding)
    normalization = saved_normalization(model_path, model.seed + 10_000)
    return probe_row(label, model.embedding, model, before, None, eval_episodes, output_dir, normalization)


def saved_normalization(model_path: Path, seed: int) -> Optional[Any]:
    """
    :param model_path: A model saved by the zoo (``<folder>/Pendulum-v1.zip``)
    :param seed: Seed of the evaluation env
    :return: The evaluation env under the ``VecNormalize`` statistics the zoo saved with the model (not
        updated, rewards not normalised), or None if it saved none
    """
    from stable_baselines3.common.vec_env import VecNormalize

    from benchmarks.evaluation import saved_eval_env

    env = saved_eval_env(model_path, ENV_ID, seed)
    return env if isinstance(env, VecNormalize) else None


def probe_row(
    config: str,
    embedding: str,
    model: Any,
    before: np.ndarray,
    wall: Optional[float],
    eval_episodes: int,
    output_dir: Path,
    normalization: Optional[Any] = None,
) -> dict[str, Any]:
    """
    Evaluate ``model``, save its probe states before and after training, and make the CSV row.

    :param config: Name of the run
    :param embedding: Embedding name
    :param model: The trained model
    :param before: Probe states before training
    :param wall: Training time in seconds (None: unknown)
    :param eval_episodes: Deterministic evaluation episodes
    :param output_dir: Folder of ``probes/``
    :param normalization: The evaluation env under the ``VecNormalize`` statistics the model was trained
        with (None: none); ``after`` is de-normalised with them
    :return: The CSV row
    """
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.evaluation import evaluate_policy

    after = probe_states(model.critic.embedding)
    if normalization is None:
        eval_env = make_vec_env(ENV_ID, seed=model.seed + 10_000)
    else:
        eval_env = normalization
        after = normalization.unnormalize_obs(after)
    mean, std = evaluate_policy(model, eval_env, n_eval_episodes=eval_episodes)
    (output_dir / "probes").mkdir(parents=True, exist_ok=True)
    np.savez(output_dir / "probes" / f"{config}_seed{model.seed}_{model.num_timesteps}.npz", before=before, after=after)
    reachable = near_circle(after) & (np.abs(after[:, 2]) <= MAX_SPEED)
    return dict(
        config=config,
        embedding=embedding,
        n_probes=len(after),
        seed=model.seed,
        env_steps=model.num_timesteps,
        wall_s="" if wall is None else round(wall, 1),
        eval_mean=round(float(mean), 1),
        eval_std=round(float(std), 1),
        eval_episodes=eval_episodes,
        frac_circle_before=round(float(near_circle(before).mean()), 4),
        frac_circle_after=round(float(near_circle(after).mean()), 4),
        frac_reachable_after=round(float(reachable.mean()), 4),
        mean_shift=round(float(np.linalg.norm(after - before, axis=1).mean()), 4),
        date=datetime.date.today().isoformat(),
    )


def plot(
    output_dir: Path, timesteps: int, seed: int = 0, configs: Optional[list[str]] = None, name: Optional[str] = None
) -> None:
    """
    Probe states before (gray) and after (coloured by angular velocity) training, in the (cos, sin)
    plane with the unit circle, one panel per config with a saved run.

    :param output_dir: Folder of ``probes/``
    :param timesteps: Training budget of the runs to show
    :param seed: Seed of the runs to show
    :param configs: Names of the runs to show (default: ``CONFIGS``)
    :param name: File name of the plot (default: ``probes_<timesteps>.png``)
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = [(config, output_dir / "probes" / f"{config}_seed{seed}_{timesteps}.npz") for config in configs or CONFIGS]
    runs = [(config, path) for config, path in runs if path.exists()]
    n_cols = min(3, len(runs))
    n_rows = -(-len(runs) // n_cols)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=(4.6 * n_cols, 4.4 * n_rows), squeeze=False)
    angle = np.linspace(0, 2 * np.pi, 200)
    for ax, (config, path) in zip(axes.flat, runs):
        with np.load(path) as data:
            before, after = data["before"], data["after"]
        ax.plot(np.cos(angle), np.sin(angle), color="black", lw=1)
        for ring in (0.9, 1.1):
            ax.plot(ring * np.cos(angle), ring * np.sin(angle), color="black", lw=0.5, ls=":")
        for start, end in zip(before, after):
            ax.plot([start[0], end[0]], [start[1], end[1]], color="tab:blue", lw=0.5, alpha=0.4)
        ax.scatter(before[:, 0], before[:, 1], color="gray", alpha=0.4, s=12, label="before")
        points = ax.scatter(after[:, 0], after[:, 1], c=np.clip(after[:, 2], -MAX_SPEED, MAX_SPEED), cmap="coolwarm",
                            vmin=-MAX_SPEED, vmax=MAX_SPEED, s=16, label="after")  # fmt: skip
        ax.set_title(
            f"{config}, seed {seed}, {timesteps // 1000}k steps\n{near_circle(after).mean():.0%} within 0.1 of the circle after"
        )
        ax.set_xlabel("cos(theta)")
        ax.set_ylabel("sin(theta)")
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(runs) :]:
        ax.axis("off")
    axes[0][0].legend(loc="lower left", fontsize=8)
    fig.colorbar(points, ax=axes.ravel().tolist(), label="angular velocity after training (clipped to [-8, 8])", shrink=0.6)
    fig.savefig(output_dir / (name or f"probes_{timesteps}.png"), dpi=100, bbox_inches="tight")
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--configs", nargs="+", choices=list(CONFIGS), default=list(CONFIGS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--timesteps", type=int, default=100_000)
    parser.add_argument("--eval-episodes", type=int, default=10)
    parser.add_argument("--output-dir", type=Path, default=RESULTS_DIR)
    parser.add_argument("--plot", action="store_true", help="only redraw probes_<timesteps>.png from the saved runs")
    parser.add_argument("--saved-model", type=Path, default=None, help="instead of training: a model saved by the zoo")
    parser.add_argument("--algo", default=None, help="zoo key of --saved-model")
    parser.add_argument("--label", default=None, help="name of --saved-model's run in probes.csv")
    args = parser.parse_args()
    results = args.output_dir / "probes.csv"
    if args.saved_model is not None:
        if args.algo is None or args.label is None:
            parser.error("--saved-model needs --algo and --label")
        row = run_saved(args.label, args.algo, args.saved_model, args.eval_episodes, args.output_dir)
        append_row(results, row)
        plot(args.output_dir, row["env_steps"], row["seed"], configs=[args.label], name=f"probes_{args.label}.png")
        return
    if not args.plot:
        done = finished_keys(results, lambda row: (row["config"], int(row["seed"]), int(row["env_steps"])))
        for seed in args.seeds:
            for config in args.configs:
                if (config, seed, args.timesteps) in done:
                    continue
                append_row(results, run(config, seed, args.timesteps, args.eval_episodes, args.output_dir))
    plot(args.output_dir, args.timesteps, seed=args.seeds[0])


def append_row(results: Path, row: dict[str, Any]) -> None:
    """
    :param results: ``probes.csv``
    :param row: One row of it, appended (and printed)
    """
    append_rows(results, COLUMNS, [row])
    print(row, flush=True)


if __name__ == "__main__":
    main()
