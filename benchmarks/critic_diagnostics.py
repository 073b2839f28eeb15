"""
What State PCAC's critic knows about the policies around its actor, on Pendulum-v1.

Each (variant, seed) trains State PCAC (thesis Table 1 with one of ``VARIANTS``' changes) for
``--timesteps`` env steps, then freezes it and measures, on ``--start-states`` fixed start states:

- for the actor and for ``--policies`` perturbations ``theta + sigma * N(0, I)`` at each ``sigma`` of
  ``SIGMAS`` (0.1 is the thesis's exploration noise): the true discounted return from the start
  states (deterministic rollouts) against the critic's value there;
- ``spearman``: the rank correlation between true and predicted returns across the perturbations of
  one sigma (what the actor's gradient needs: which neighbour is better);
- ``ascent_true_change`` / ``ascent_pred_change``: how the true and the predicted return of the actor
  change after ``--ascent-steps`` actor steps on the frozen critic (the actor update alone).

One CSV row per (variant, seed, sigma) goes to ``benchmarks/results/critic_diagnostics.csv``; finished
(variant, seed, timesteps) are skipped, so the script resumes::

    python -m benchmarks.critic_diagnostics --variants thesis noise_range --seeds 0 1 --timesteps 100000
"""

import argparse
import copy
import datetime
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.results_csv import append_rows, finished_keys
from benchmarks.thesis_settings import THESIS_PCAC_OPTIONS

RESULTS = Path(__file__).parent / "results" / "critic_diagnostics.csv"
ENV_ID = "Pendulum-v1"
SIGMAS = (0.03, 0.1, 0.3)
# Options of each variant on top of PCAC's defaults (thesis Table 1)
VARIANTS: dict[str, dict[str, Any]] = {
    "thesis": {},
    "noise_range": dict(noise_std=(0.01, 0.3)),
    "recency": dict(replay_sampling="recency"),
}
COLUMNS = [
    "variant", "seed", "env_steps", "start_states", "ascent_steps", "sigma", "n_policies", "true_mean", "pred_mean", "mean_abs_error", "spearman",
    "actor_true", "actor_pred", "ascent_true_change", "ascent_pred_change", "date",
]  # fmt: skip


def spearman(x: np.ndarray, y: np.ndarray) -> float:
    """
    :param x: Values
    :param y: Values paired with ``x`` (no ties expected: continuous returns)
    :return: Spearman's rank correlation of ``x`` and ``y``
    """
    return float(np.corrcoef(np.argsort(np.argsort(x)), np.argsort(np.argsort(y)))[0, 1])


class FrozenCriticProbe:
    """
    True and predicted discounted returns of flat parameter vectors, from fixed start states.

    :param model: A trained State PCAC (``value_input="state"``, raw observations)
    :param start_seeds: Env seeds of the start states
    """

    def __init__(self, model: Any, start_seeds: list[int]) -> None:
        import gymnasium as gym

        self.model = model
        self.policy = model.functional_policy
        self.envs = [gym.make(ENV_ID) for _ in start_seeds]
        self.start_seeds = start_seeds
        self.start_obs = np.stack([env.reset(seed=seed)[0] for env, seed in zip(self.envs, start_seeds)]).astype(np.float32)
        space = model.action_space
        self.action_scale, self.action_offset = (space.high - space.low) / 2, (space.high + space.low) / 2

    def true_return(self, params: np.ndarray) -> float:
        """
        :param params: Flat parameters ``(P,)``
        :return: Mean discounted return of the deterministic policy over the start states
        """
        layers = self.policy.numpy_layers(params.astype(np.float32))
        returns = []
        for env, seed in zip(self.envs, self.start_seeds):
            obs, _ = env.reset(seed=seed)
            total, discount, done = 0.0, 1.0, False
            while not done:
                action = self.policy.apply_numpy_layers(layers, obs[None].astype(np.float32))[0]
                obs, reward, terminated, truncated, _ = env.step(action * self.action_scale + self.action_offset)
                total += discount * float(reward)
                discount *= self.model.gamma
                done = terminated or truncated
            returns.append(total)
        return float(np.mean(returns))

    def predicted_return(self, params: np.ndarray) -> float:
        """
        :param params: Flat parameters ``(P,)``
        :return: The critic's mean value of the policy at the start states (in return units)
        """
        import torch as th

        critic = self.model.policy.critic
        with th.no_grad():
            embeddings = critic.embed(th.as_tensor(params[None], dtype=th.float32))
            index = th.zeros(len(self.start_obs), dtype=th.long)
            values = critic(embeddings, obs=th.as_tensor(self.start_obs), embedding_index=index)
        if self.model.normalize_targets:
            rms = self.model.target_rms
            values = values * float(np.sqrt(rms.var + 1e-8)) + float(rms.mean)
        return float(values.mean())


def run(variant: str, seed: int, timesteps: int, n_policies: int, start_states: int, ascent_steps: int) -> list[dict]:
    """
    :param variant: One of ``VARIANTS``
    :param seed: Seed of training and of the perturbations
    :param timesteps: Training env steps
    :param n_policies: Perturbations per sigma
    :param start_states: Start states of every return
    :param ascent_steps: Actor steps on the frozen critic
    :return: The CSV rows, one per sigma
    """
    import torch as th
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf import PCAC

    th.set_num_threads(1)
    model = PCAC("MlpPolicy", make_vec_env(ENV_ID, seed=seed), seed=seed, **{**THESIS_PCAC_OPTIONS, **VARIANTS[variant]})
    model.learn(timesteps)
    start_seeds = list(range(10_000, 10_000 + start_states))
    probe = FrozenCriticProbe(model, start_seeds)
    theta = model.policy.actor_params()[0].detach().numpy().copy()
    actor_true, actor_pred = probe.true_return(theta), probe.predicted_return(theta)

    ascended = copy.deepcopy(model)
    for _ in range(ascent_steps):
        ascended._actor_gradient_step(-ascended._actor_values().mean(dim=1).sum())
    ascended_params = ascended.policy.actor_params()[0].detach().numpy()
    ascended_probe = FrozenCriticProbe(ascended, start_seeds)
    ascent_true, ascent_pred = ascended_probe.true_return(ascended_params), ascended_probe.predicted_return(ascended_params)

    rng = np.random.default_rng(seed)
    rows = []
    for sigma in SIGMAS:
        perturbed = [theta + sigma * rng.standard_normal(theta.shape).astype(np.float32) for _ in range(n_policies)]
        true = np.array([probe.true_return(params) for params in perturbed])
        pred = np.array([probe.predicted_return(params) for params in perturbed])
        rows.append(
            dict(
                variant=variant,
                seed=seed,
                env_steps=model.num_timesteps,
                start_states=start_states,
                ascent_steps=ascent_steps,
                sigma=sigma,
                n_policies=n_policies,
                true_mean=round(float(true.mean()), 1),
                pred_mean=round(float(pred.mean()), 1),
                mean_abs_error=round(float(np.abs(true - pred).mean()), 1),
                spearman=round(spearman(true, pred), 3),
                actor_true=round(actor_true, 1),
                actor_pred=round(actor_pred, 1),
                ascent_true_change=round(ascent_true - actor_true, 1),
                ascent_pred_change=round(ascent_pred - actor_pred, 1),
                date=datetime.date.today().isoformat(),
            )
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--variants", nargs="+", choices=list(VARIANTS), default=list(VARIANTS))
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1])
    parser.add_argument("--timesteps", type=int, default=100_000)
    parser.add_argument("--policies", type=int, default=20, help="perturbations per sigma")
    parser.add_argument("--start-states", type=int, default=10)
    parser.add_argument("--ascent-steps", type=int, default=100, help="actor steps on the frozen critic")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()

    done = finished_keys(args.output, lambda row: (row["variant"], int(row["seed"]), int(row["env_steps"])))
    for seed in args.seeds:
        for variant in args.variants:
            if (variant, seed, args.timesteps) in done:
                continue
            rows = run(variant, seed, args.timesteps, args.policies, args.start_states, args.ascent_steps)
            append_rows(args.output, COLUMNS, rows)
            for row in rows:
                print(row, flush=True)


if __name__ == "__main__":
    main()
