"""
Policy datasets for the action reconstruction study (thesis 4.2): policies saved during SB3 TD3
training, each recorded as (state, action) pairs over a few deterministic rollouts, plus random
networks queried on standard-normal states. Every policy is a 1-hidden-layer (64) tanh network
(thesis 4.1), stored as a flat ``FunctionalPolicy`` parameter vector.

TD3 (zoo hyperparameters, except ``learning_starts`` 1000, batch size 128 and a [128, 128] critic,
for the budget)
saves its actor every ``save_freq`` steps and re-initialises the actor (weights, target and Adam
state; the critic and replay buffer are kept) every ``reinit_freq`` steps, so the set spans
``total_steps / reinit_freq`` improvement paths. Datasets are cached as ``.npz``; existing files are
skipped, so the script resumes. ``--describe`` writes ``datasets.csv``: sizes, and the returns of one
full-length deterministic episode of every TD3 policy::

    python -m benchmarks.embeddings.datasets --seed 0
    python -m benchmarks.embeddings.datasets --describe
"""

import argparse
import csv
import time
from pathlib import Path
from typing import NamedTuple

import gymnasium as gym
import numpy as np
import torch as th
from stable_baselines3 import TD3
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.noise import NormalActionNoise
from torch.nn.utils import parameters_to_vector

from benchmarks.embeddings.rollouts import evaluate, rollout
from sb3_pcvf.common.functional_policy import FunctionalPolicy

DATA_DIR = Path(__file__).parents[1] / "results" / "embeddings" / "data"
DATASETS = ("pendulum", "halfcheetah", "random")
HIDDEN_SIZES = [64]
# name: env id, TD3 steps, re-initialisation interval, save interval, rollouts per policy, steps per rollout
TD3_SETTINGS = {
    "pendulum": ("Pendulum-v1", 16_000, 4_000, 400, 4, 200),
    "halfcheetah": ("HalfCheetah-v5", 12_000, 3_000, 300, 2, 300),
}
# Random networks: inputs, outputs (130 = 65 probes x 2 outputs: thesis A.2.2), networks, states each
RANDOM_SETTINGS = (4, 2, 300, 100)


DESCRIBE_COLUMNS = ["dataset", "policies", "paths", "pairs", "obs_dim", "action_dim", "policy_params",
                    "return_min", "return_median", "return_max"]  # fmt: skip


class PolicyDataset(NamedTuple):
    """(state, action) pairs of a set of policies."""

    params: np.ndarray  # (n_policies, P)
    obs: np.ndarray  # (N, obs_dim)
    actions: np.ndarray  # (N, action_dim), in [-1, 1]
    policy: np.ndarray  # (N,): index into params
    path: np.ndarray  # (n_policies,): improvement path (TD3 re-initialisation) of each policy
    obs_dim: int
    action_dim: int

    @property
    def functional_policy(self) -> FunctionalPolicy:
        """The architecture of the dataset's policies."""
        return FunctionalPolicy(self.obs_dim, self.action_dim, HIDDEN_SIZES)


class _SaveAndReinit(BaseCallback):
    """
    Saves TD3's actor with its rollouts every ``save_freq`` steps; re-initialises it every ``reinit_freq``.

    :param policy: The architecture of TD3's actor
    :param env_id: Env of the recorded rollouts
    :param save_freq: Steps between saved policies
    :param reinit_freq: Steps between re-initialisations
    :param n_rollouts: Rollouts recorded per saved policy
    :param max_steps: Steps per recorded rollout
    :param seed: Seed of the recording env resets
    """

    def __init__(
        self,
        policy: FunctionalPolicy,
        env_id: str,
        save_freq: int,
        reinit_freq: int,
        n_rollouts: int,
        max_steps: int,
        seed: int,
    ) -> None:
        super().__init__()
        self.functional_policy = policy
        self.env = gym.make(env_id)
        self.save_freq, self.reinit_freq = save_freq, reinit_freq
        self.n_rollouts, self.max_steps, self.seed = n_rollouts, max_steps, seed
        self.params: list[np.ndarray] = []
        self.paths: list[int] = []
        self.obs: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []
        self.policy_index: list[np.ndarray] = []

    def _on_step(self) -> bool:
        step = self.num_timesteps
        if step % self.save_freq == 0:
            params = parameters_to_vector(self.model.actor.mu.parameters()).detach().numpy().copy()
            for _ in range(self.n_rollouts):
                obs, actions, _ = rollout(
                    self.env, self.functional_policy, params, seed=self.seed + len(self.obs), max_steps=self.max_steps
                )
                self.obs.append(obs)
                self.actions.append(actions)
                self.policy_index.append(np.full(len(obs), len(self.params)))
            self.params.append(params)
            self.paths.append((step - 1) // self.reinit_freq)
        if step % self.reinit_freq == 0:
            actor = self.model.actor
            for module in actor.mu:
                if isinstance(module, th.nn.Linear):
                    module.reset_parameters()
            self.model.actor_target.load_state_dict(actor.state_dict())
            actor.optimizer.state.clear()
        return True


def generate_td3(name: str, seed: int) -> PolicyDataset:
    """
    :param name: ``"pendulum"`` or ``"halfcheetah"``
    :param seed: Seed of TD3 and of the recorded rollouts
    :return: The dataset
    """
    env_id, total_steps, reinit_freq, save_freq, n_rollouts, max_steps = TD3_SETTINGS[name]
    env = gym.make(env_id)
    obs_dim, action_dim = env.observation_space.shape[0], env.action_space.shape[0]
    model = TD3(
        "MlpPolicy",
        env,
        learning_starts=1000,
        batch_size=128,
        action_noise=NormalActionNoise(np.zeros(action_dim), 0.1 * np.ones(action_dim)),
        gamma=0.98 if name == "pendulum" else 0.99,
        policy_kwargs=dict(net_arch=dict(pi=HIDDEN_SIZES, qf=[128, 128])),
        seed=seed,
    )
    policy = FunctionalPolicy(obs_dim, action_dim, HIDDEN_SIZES)
    callback = _SaveAndReinit(policy, env_id, save_freq, reinit_freq, n_rollouts, max_steps, seed + 10_000)
    model.learn(total_steps, callback=callback)
    return PolicyDataset(
        params=np.stack(callback.params).astype(np.float32),
        obs=np.concatenate(callback.obs),
        actions=np.concatenate(callback.actions),
        policy=np.concatenate(callback.policy_index),
        path=np.asarray(callback.paths),
        obs_dim=obs_dim,
        action_dim=action_dim,
    )


def generate_random(seed: int, settings: tuple[int, int, int, int] = RANDOM_SETTINGS) -> PolicyDataset:
    """
    Freshly initialised networks (PyTorch's ``nn.Linear`` default) queried on standard-normal states.

    :param seed: Seed
    :param settings: Inputs, outputs, number of networks, states per network
    :return: The dataset
    """
    obs_dim, action_dim, n_policies, n_states = settings
    generator = th.Generator().manual_seed(seed)
    policy = FunctionalPolicy(obs_dim, action_dim, HIDDEN_SIZES)
    th.manual_seed(seed)
    params = policy.init_params(n_policies)
    obs = th.randn(n_policies, n_states, obs_dim, generator=generator)
    with th.no_grad():
        actions = policy.forward(params, obs)
    return PolicyDataset(
        params=params.numpy(),
        obs=obs.reshape(-1, obs_dim).numpy(),
        actions=actions.reshape(-1, action_dim).numpy(),
        policy=np.repeat(np.arange(n_policies), n_states),
        path=np.arange(n_policies),
        obs_dim=obs_dim,
        action_dim=action_dim,
    )


def save_dataset(dataset: PolicyDataset, path: Path) -> None:
    """
    :param dataset: The dataset
    :param path: ``.npz`` file
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **dataset._asdict())


def load_dataset(path: Path) -> PolicyDataset:
    """
    :param path: ``.npz`` file written by :func:`save_dataset`
    :return: The dataset
    """
    with np.load(path) as data:
        fields = {name: data[name] for name in PolicyDataset._fields}
    fields["obs_dim"], fields["action_dim"] = int(fields["obs_dim"]), int(fields["action_dim"])
    return PolicyDataset(**fields)


def split_by_policy(n_policies: int, val_fraction: float, seed: int) -> np.ndarray:
    """
    :param n_policies: Number of policies
    :param val_fraction: Fraction of policies held out for validation
    :param seed: Seed of the split
    :return: Boolean mask ``(n_policies,)``, True for validation policies
    """
    n_val = max(1, int(round(n_policies * val_fraction)))
    is_val = np.zeros(n_policies, dtype=bool)
    is_val[np.random.default_rng(seed).choice(n_policies, n_val, replace=False)] = True
    return is_val


def describe(data_dir: Path, output: Path) -> None:
    """
    :param data_dir: Folder of the cached datasets
    :param output: CSV file, one row per dataset
    """
    rows = []
    for name in DATASETS:
        dataset = load_dataset(data_dir / f"{name}.npz")
        row = dict(dataset=name, policies=len(dataset.params), paths=len(set(dataset.path)), pairs=len(dataset.obs),
                   obs_dim=dataset.obs_dim, action_dim=dataset.action_dim, policy_params=dataset.params.shape[1])  # fmt: skip
        if name in TD3_SETTINGS:
            env_id = TD3_SETTINGS[name][0]
            returns = [evaluate(env_id, dataset.functional_policy, params, 1, seed=0)[0] for params in dataset.params]
            row.update(return_min=round(min(returns), 1), return_median=round(float(np.median(returns)), 1),
                       return_max=round(max(returns), 1))  # fmt: skip
        rows.append(row)
    with open(output, "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=DESCRIBE_COLUMNS)
        writer.writeheader()
        writer.writerows(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--datasets", nargs="+", choices=DATASETS, default=list(DATASETS))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--output-dir", type=Path, default=DATA_DIR)
    parser.add_argument("--describe", action="store_true", help="only write datasets.csv")
    args = parser.parse_args()
    th.set_num_threads(1)
    if args.describe:
        describe(args.output_dir, args.output_dir.parent / "datasets.csv")
        return
    for name in args.datasets:
        path = args.output_dir / f"{name}.npz"
        if path.exists():
            continue
        start = time.perf_counter()
        dataset = generate_random(args.seed) if name == "random" else generate_td3(name, args.seed)
        save_dataset(dataset, path)
        print(
            f"{name}: {len(dataset.params)} policies, {len(dataset.obs)} pairs, "
            f"{path.stat().st_size / 1e6:.2f} MB, {time.perf_counter() - start:.0f} s",
            flush=True,
        )


if __name__ == "__main__":
    main()
