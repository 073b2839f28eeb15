"""
Train a PCVF algorithm at its defaults on Pendulum-v1, print its evaluation and draw its learning curve::

    python -m sb3_pcvf [--algo pcac] [--timesteps 500000] [--seed 0] [--save model] [--plot curve.png]

``pcac`` (the default) is State PCAC, ``PCAC("MlpPolicy", env)``; ``cmp_ss_pcac`` is Comparing Start
State PCAC with the exploration of its shipped yml. Training shows a progress bar; a deterministic
evaluation on a separate env runs every ``--eval-freq`` steps (SB3's ``EvalCallback``), which keeps
the model of the best one and, with ``--stop-when-solved``, ends training at the first that reaches the
solved return. That model is then scored on ``--eval-episodes`` episodes of another env, none of which
chose it. The learning curve is drawn against env steps and against training CPU seconds, next to
the TD3 runs of the committed benchmark results where the repository's ``benchmarks/results`` is at
hand.
"""

import argparse
import csv
import tempfile
import time
from pathlib import Path
from typing import Callable, Optional

import numpy as np
import torch as th
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import EvalCallback, StopTrainingOnRewardThreshold
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

from sb3_pcvf import PCAC, ComparingStartStatePCAC

SOLVED = {"Pendulum-v1": -200.0}
REFERENCE_RESULTS = Path(__file__).resolve().parent.parent / "benchmarks" / "results"

# Name and constructor (env, seed, verbose) of each algorithm: the class defaults
ALGORITHMS: dict[str, tuple[str, Callable[[str, int, int], BaseAlgorithm]]] = {
    "pcac": ("State PCAC", lambda env, seed, verbose: PCAC("MlpPolicy", env, seed=seed, verbose=verbose)),
    "cmp_ss_pcac": (
        "Comparing Start State PCAC",
        lambda env, seed, verbose: ComparingStartStatePCAC(
            "MlpPolicy",
            env,
            embedding_kwargs=dict(n_probes=256),
            noise_std=0.2,
            epsilon=0.1,
            random_policy_prob=0.1,
            seed=seed,
            verbose=verbose,
        ),  # fmt: skip
    ),
}


class LearningCurve(EvalCallback):
    """
    ``EvalCallback`` that also records each evaluation's env steps and the CPU seconds of training
    before it (its own evaluations excluded).
    """

    def _init_callback(self) -> None:
        super()._init_callback()
        self.points: list[tuple[int, float, float]] = []
        self._eval_cpu_s = 0.0
        self._start_cpu_s = time.process_time()

    def _on_step(self) -> bool:
        if self.eval_freq <= 0 or self.n_calls % self.eval_freq != 0:
            return True
        start = time.process_time()
        training_cpu_s = self.training_cpu_s()
        result = super()._on_step()
        self._eval_cpu_s += time.process_time() - start
        self.points.append((self.num_timesteps, training_cpu_s, float(self.last_mean_reward)))
        return result

    def training_cpu_s(self) -> float:
        """:return: CPU seconds of training since ``learn()`` started, evaluations excluded"""
        return time.process_time() - self._start_cpu_s - self._eval_cpu_s


def reference_curves(env_id: str, algo: str = "td3") -> list[np.ndarray]:
    """
    :param env_id: Environment
    :param algo: Benchmark label
    :return: The committed learning curves of ``algo`` (rows: env steps, training CPU s, mean return),
        one per seed; none outside a clone of the repository
    """
    curves = []
    for path in sorted((REFERENCE_RESULTS / env_id / algo).glob("seed*.csv")):
        with open(path, newline="") as file:
            rows = list(csv.DictReader(file))
        curves.append(np.array([[float(r["env_steps"]), float(r["cpu_s"]), float(r["eval_mean"])] for r in rows]))
    return curves


def plot_curve(
    path: Path,
    name: str,
    env_id: str,
    points: list[tuple[int, float, float]],
    final: tuple[int, float, float],
    solved: Optional[float],
) -> Optional[str]:
    """
    Draw the run's learning curve against env steps and against training CPU seconds, with TD3's.

    :param path: PNG to write
    :param name: Algorithm name for the legend
    :param env_id: Environment
    :param points: (env steps, training CPU s, mean return) of each evaluation during training
    :param final: The same for the deployed model's final evaluation, drawn at the end of training
    :param solved: Return at which the task counts as solved, drawn as a line
    :return: A note when no TD3 reference was found
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curve = np.array(points).reshape(-1, 3)
    references = reference_curves(env_id)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    # Env steps on a log axis (TD3 trains 20k steps, PCVF some 100k), from the first evaluation after step 0
    for axis, column, label in ((axes[0], 0, "env steps"), (axes[1], 1, "training CPU seconds (one core)")):
        shown = (lambda rows: rows[rows[:, 0] > 0]) if column == 0 else (lambda rows: rows)
        axis.plot(shown(curve)[:, column], shown(curve)[:, 2], color="tab:blue", marker=".", label=name)
        axis.plot(final[column], final[2], color="tab:blue", marker="*", markersize=12, linestyle="",
                  label="deployed model, final evaluation")  # fmt: skip
        for index, reference in enumerate(references):
            axis.plot(shown(reference)[:, column], shown(reference)[:, 2], color="tab:gray", linestyle="--",
                      linewidth=1, label=f"TD3, rl-zoo3 settings ({len(references)} seeds)" if index == 0 else None)  # fmt: skip
        if solved is not None:
            axis.axhline(solved, color="tab:green", linestyle=":", label=f"solved ({solved:g})")
        axis.set_xlabel(label)
        axis.grid(alpha=0.3)
    axes[0].set_xscale("log")
    axes[0].set_ylabel("mean evaluation return")
    axes[1].legend(loc="lower right")
    fig.suptitle(f"{name} on {env_id}")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    if not references:
        return f"no TD3 reference curve: {REFERENCE_RESULTS / env_id / 'td3'} is not here (it comes with a clone)"
    return None


def main() -> None:
    parser = argparse.ArgumentParser(description="Train a PCVF algorithm at its defaults and evaluate it.")
    parser.add_argument("--algo", choices=list(ALGORITHMS), default="pcac", help="algorithm (class defaults)")
    parser.add_argument("--env", default="Pendulum-v1", help="gymnasium environment id")
    parser.add_argument("--timesteps", type=int, default=500_000, help="training env steps")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--eval-freq", type=int, default=25_000, help="env steps between evaluations (0: none)")
    parser.add_argument("--eval-episodes", type=int, default=20, help="deterministic episodes of the final evaluation")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (1 is fastest for these networks)")
    parser.add_argument(
        "--stop-when-solved",
        action="store_true",
        help="end training at the first evaluation (10 episodes) that reaches the solved return (Pendulum-v1: -200)",
    )
    parser.add_argument("--save", default=None, help="path to save the deployed model to")
    parser.add_argument("--plot", default="learning_curve.png", help="learning-curve PNG to write ('' for none)")
    parser.add_argument("--no-progress-bar", action="store_true", help="train without the progress bar")
    parser.add_argument("--verbose", type=int, default=0)
    args = parser.parse_args()
    for option in ("timesteps", "eval_episodes"):
        if getattr(args, option) <= 0:
            parser.error(f"--{option.replace('_', '-')} must be > 0, got {getattr(args, option)}")
    if args.eval_freq < 0:
        parser.error(f"--eval-freq must be >= 0, got {args.eval_freq}")
    if args.stop_when_solved and (args.env not in SOLVED or args.eval_freq == 0):
        parser.error(f"--stop-when-solved needs evaluations (--eval-freq > 0) on an env with a solved return: {list(SOLVED)}")

    th.set_num_threads(args.threads)
    name, make_model = ALGORITHMS[args.algo]
    model = make_model(args.env, args.seed, args.verbose)
    solved = SOLVED.get(args.env)
    stop = StopTrainingOnRewardThreshold(solved) if args.stop_when_solved and solved is not None else None
    with tempfile.TemporaryDirectory() as best_model_folder:
        curve = LearningCurve(
            make_vec_env(args.env, seed=args.seed + 2000),
            n_eval_episodes=10,
            eval_freq=args.eval_freq or -1,
            best_model_save_path=best_model_folder if args.eval_freq else None,
            callback_on_new_best=stop,
            verbose=0,
        )
        model.learn(total_timesteps=args.timesteps, callback=curve, progress_bar=not args.no_progress_bar)
        training_cpu_s, trained_steps = curve.training_cpu_s(), model.num_timesteps
        if curve.points:
            # Deploy the model of the best evaluation, as SB3's EvalCallback saved it
            model = type(model).load(Path(best_model_folder) / "best_model", device=model.device)
    if args.save:
        model.save(args.save)
    mean, std = evaluate_policy(model, make_vec_env(args.env, seed=args.seed + 1000), n_eval_episodes=args.eval_episodes)
    verdict = "" if solved is None else f": {'solved' if mean >= solved else 'not solved'} (>= {solved:g})"
    chosen = ""
    if curve.points:
        best_steps, _, best_return = max(curve.points, key=lambda point: point[2])
        chosen = f", the model of its best evaluation: {best_return:.1f} at {best_steps} steps"
    print(f"{name} on {args.env} after {trained_steps} steps (seed {args.seed}, {training_cpu_s:.0f} CPU s of training"
          f"{chosen}): evaluation return {mean:.1f} +/- {std:.1f} over {args.eval_episodes} other episodes{verdict}")  # fmt: skip
    if args.plot:
        final = (trained_steps, training_cpu_s, float(mean))
        note = plot_curve(Path(args.plot), name, args.env, curve.points, final, solved)
        print(f"learning curve: {args.plot}" + (f" ({note})" if note else ""))


if __name__ == "__main__":
    main()
