"""
The final policies of finished benchmark runs (:mod:`benchmarks.run`) evaluated again on more episodes
than the runs' own last evaluation (10), to tell a policy that fails from part of the start states from
an unlucky draw of 10. Each seed's model as the zoo saved it at the end of training
(``<logs>/<env>/<label>/seed<k>/<key>/<env>_1/<env>.zip``) is evaluated deterministically on full-length
episodes, under the ``VecNormalize`` statistics saved with it, from the same start states for every
model (one evaluation seed). A model with several actors is evaluated with the actor that scored best on
``SELECTION_EPISODES`` other episodes (evaluation seed + 1), so that no actor is chosen on the episodes
that score it (the runs' own evaluations score the actor the model deploys, chosen on its exploration
episodes; until 2026-12-22 they took the best actor on the evaluation episodes themselves, as thesis 5.3
does, which favours the luckiest draw). One row per (env, label, seed, episodes) goes to
``benchmarks/results/final_policies.csv``: ``env, algo, seed, env_steps, episodes, eval_seed, eval_mean,
eval_std, eval_p10, eval_min, date`` (``eval_p10``: the 10th percentile of the episode returns).
On Pendulum-v1 each episode also gets a row in ``benchmarks/results/final_policy_episodes.csv``: ``env, algo,
seed, episodes, eval_seed, episode, episode_return, start_angle, start_velocity, max_abs_angle`` (angles from
upright, in radians; :class:`PendulumAngles`), to see from which start states a policy loses its return; on
HalfCheetah-v5 in ``benchmarks/results/final_policy_flips.csv``: ``env, algo, seed, episodes, eval_seed, episode,
episode_return, max_abs_torso_angle, flip_step`` (:class:`HalfCheetahFlips`), to see how much of it a policy
loses by turning over.
Finished rows are skipped, so the script resumes::

    python -m benchmarks.final_policies --algos cmp_ss_pcac-lin_lr_both-2M cmp_ss_pcac-norm_obs-lin_lr-2M
"""

import argparse
import datetime
from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium as gym
import numpy as np

from benchmarks.results_csv import append_rows, finished_keys
from benchmarks.run import LOGS, RESULTS, read_csv
from benchmarks.suites import HALFCHEETAH, PENDULUM, find_spec
from benchmarks.turnover import TURNOVER_PITCH, check_halfcheetah, torso_pitch

SELECTION_EPISODES = 10
COLUMNS = [
    "env",
    "algo",
    "seed",
    "env_steps",
    "episodes",
    "eval_seed",
    "eval_mean",
    "eval_std",
    "eval_p10",
    "eval_min",
    "date",
]
EPISODE_COLUMNS = ["env", "algo", "seed", "episodes", "eval_seed", "episode", "episode_return", "start_angle",
                   "start_velocity", "max_abs_angle"]  # fmt: skip
FLIP_COLUMNS = [
    "env",
    "algo",
    "seed",
    "episodes",
    "eval_seed",
    "episode",
    "episode_return",
    "max_abs_torso_angle",
    "flip_step",
]
EVAL_SEED = 1_000


class PendulumAngles(gym.Wrapper):
    """
    Record, for every episode of Pendulum (observation: cosine and sine of the angle from upright, angular
    velocity), the start angle and angular velocity and the largest absolute angle the pendulum reaches. A
    pendulum that starts above the horizontal and reaches past pi/2 was let fall and swung up again, not held.

    :param env: A Pendulum env
    """

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.episodes: list[dict[str, float]] = []

    @staticmethod
    def angle(observation: np.ndarray) -> float:
        """
        :param observation: A Pendulum observation
        :return: Its angle from upright, in (-pi, pi]
        """
        return float(np.arctan2(observation[1], observation[0]))

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        observation, info = self.env.reset(**kwargs)
        angle = self.angle(observation)
        self.episodes.append(dict(start_angle=angle, start_velocity=float(observation[2]), max_abs_angle=abs(angle)))
        return observation, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        episode = self.episodes[-1]
        episode["max_abs_angle"] = max(episode["max_abs_angle"], abs(self.angle(observation)))
        return observation, reward, terminated, truncated, info


class HalfCheetahFlips(gym.Wrapper):
    """
    Record, for every HalfCheetah episode, the largest absolute torso pitch (:func:`~benchmarks.turnover.torso_pitch`)
    and the first step at which it passed pi/2 (-1: never). A cheetah past pi/2 has turned over: HalfCheetah does
    not end the episode, and what the rest of it earns depends on whether the policy learnt to run on its back.

    :param env: A HalfCheetah env
    """

    def __init__(self, env: gym.Env) -> None:
        check_halfcheetah(env)
        super().__init__(env)
        self.episodes: list[dict[str, float]] = []
        self._steps = 0

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        observation, info = self.env.reset(**kwargs)
        self._steps = 0
        self.episodes.append(dict(max_abs_torso_angle=torso_pitch(self.env), flip_step=-1))
        return observation, info

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        self._steps += 1
        episode, pitch = self.episodes[-1], torso_pitch(self.env)
        episode["max_abs_torso_angle"] = max(episode["max_abs_torso_angle"], pitch)
        if pitch > TURNOVER_PITCH and episode["flip_step"] < 0:
            episode["flip_step"] = self._steps
        return observation, reward, terminated, truncated, info


# Per environment: the wrapper that records each evaluation episode, the CSV its rows go to and its columns
EPISODE_RECORDS: dict[str, tuple[type[gym.Wrapper], str, list[str]]] = {
    PENDULUM: (PendulumAngles, "final_policy_episodes.csv", EPISODE_COLUMNS),
    HALFCHEETAH: (HalfCheetahFlips, "final_policy_flips.csv", FLIP_COLUMNS),
}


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


def evaluate_saved(
    model_path: Path, key: str, env: str, episodes: int, eval_seed: int
) -> tuple[np.ndarray, list[dict[str, float]]]:
    """
    :param model_path: A model saved by the zoo
    :param key: Its zoo key
    :param env: Its environment id
    :param episodes: Deterministic evaluation episodes
    :param eval_seed: Seed of the evaluation env (the same start states for every model)
    :return: The episode returns and each episode's record (``EPISODE_RECORDS``; none on other envs); of a model
        with several actors, those of the one chosen on ``SELECTION_EPISODES`` other episodes
    """
    import torch as th
    from rl_zoo3.utils import ALGOS
    from stable_baselines3.common.evaluation import evaluate_policy

    from benchmarks.evaluation import saved_eval_env
    from sb3_pcvf.zoo import register

    th.set_num_threads(1)
    register()
    recorded = env in EPISODE_RECORDS
    eval_env = saved_eval_env(model_path, env, eval_seed, wrapper_class=EPISODE_RECORDS[env][0] if recorded else None)
    model = ALGOS[key].load(model_path, env=eval_env)
    if getattr(model, "n_actors", 1) > 1:
        selection_env = saved_eval_env(model_path, env, eval_seed + 1)
        selection_env.seed(eval_seed + 1)
        results = model.evaluate_actors(selection_env, SELECTION_EPISODES, select_best=True)
        print(f"{model_path}: actor {model.pinned_actor} of {[round(mean, 1) for mean, _ in results]}", flush=True)
    # Loading seeds the env with the model's training seed (SB3's set_random_seed): seed it again
    eval_env.seed(eval_seed)
    returns, _ = evaluate_policy(model, eval_env, n_eval_episodes=episodes, deterministic=True, return_episode_rewards=True)
    # One env: episodes end in the order they start; the reset after the last one starts an episode not run
    records = eval_env.get_attr("episodes")[0][:episodes] if recorded else []
    return np.asarray(returns, dtype=float), records


def evaluation_key(row: dict[str, str]) -> tuple[str, str, int, int]:
    """
    :param row: A row of ``final_policies.csv`` or ``final_policy_episodes.csv``
    :return: Its evaluation: env, label, seed, episodes
    """
    return row["env"], row["algo"], int(row["seed"]), int(row["episodes"])


def final_policy_rows(
    env: str, labels: list[str], episodes: int, eval_seed: int, results: Path, logs: Path
) -> list[dict[str, Any]]:
    """
    Evaluate the saved final model of every finished seed of ``labels`` not yet in ``final_policies.csv`` (on an
    env of ``EPISODE_RECORDS``: or not yet in its episodes CSV).

    :param env: Environment id
    :param labels: Run labels (``benchmarks.suites``)
    :param episodes: Deterministic evaluation episodes per model
    :param eval_seed: Seed of the evaluation env
    :param results: Folder of ``summary.csv`` and ``final_policies.csv``
    :param logs: The zoo's log folder of :mod:`benchmarks.run`
    :return: The rows of the models evaluated (appended to ``final_policies.csv`` one by one, unless it had them)
    """
    path = results / "final_policies.csv"
    recorder = EPISODE_RECORDS.get(env)
    episodes_path, episode_columns = (results / recorder[1], recorder[2]) if recorder else (None, [])
    done = finished_keys(path, evaluation_key)
    done_episodes = finished_keys(episodes_path, evaluation_key) if episodes_path else set()
    finished = [row for row in read_csv(results / "summary.csv") if row["env"] == env]
    rows = []
    for label in labels:
        spec = find_spec(env, label)
        if spec is None:
            raise ValueError(f"--algos: no benchmark suite has a run labelled {label!r} on {env}")
        # A seed trained again (a longer budget) has several summary rows; its saved model is the latest run's
        latest = {int(row["seed"]): row for row in finished if row["algo"] == label}
        for seed, summary_row in latest.items():
            run_key = (env, label, seed, episodes)
            if run_key in done and (episodes_path is None or run_key in done_episodes):
                continue
            model_path = saved_model_path(logs, env, label, spec.key, seed)
            if not model_path.exists():
                print(f"{label} seed {seed}: no saved model at {model_path}, skipped", flush=True)
                continue
            returns, records = evaluate_saved(model_path, spec.key, env, episodes, eval_seed)
            row = dict(
                env=env, algo=label, seed=seed, env_steps=summary_row["env_steps"], episodes=episodes, eval_seed=eval_seed,
                eval_mean=round(float(returns.mean()), 2), eval_std=round(float(returns.std()), 2),
                eval_p10=round(float(np.percentile(returns, 10)), 2), eval_min=round(float(returns.min()), 2),
                date=datetime.date.today().isoformat(),
            )  # fmt: skip
            if run_key not in done:
                append_rows(path, COLUMNS, [row])
            if episodes_path is not None:
                episode_rows = [
                    dict(env=env, algo=label, seed=seed, episodes=episodes, eval_seed=eval_seed, episode=index,
                         episode_return=round(float(value), 2), **{name: round(item, 4) for name, item in episode.items()})
                    for index, (value, episode) in enumerate(zip(returns, records))
                ]  # fmt: skip
                append_rows(episodes_path, episode_columns, episode_rows)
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
