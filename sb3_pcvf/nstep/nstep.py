"""N-step Policy-Conditioned Actor Critic (thesis 5.1, Algorithm 2)."""

from typing import Any, Optional, Union

import numpy as np
import torch as th
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_pcvf.common.base_class import Rollout
from sb3_pcvf.common.exploration import NoiseStd
from sb3_pcvf.common.returns import discounted_returns_to_go
from sb3_pcvf.common.validation import check_positive
from sb3_pcvf.pcac.bootstrapped import BootstrappedPCAC
from sb3_pcvf.pcac.pcac import DEFAULT_LEARNING_RATE
from sb3_pcvf.pcac.policies import BootstrappedPolicy


class NStepPCAC(BootstrappedPCAC):
    """
    N-step Policy-Conditioned Actor Critic (Griesbach 2022, section 5.1, Algorithm 2).

    A training episode is cut into segments of ``n_steps`` steps, each run by a new exploration
    policy, so one episode explores several policies. A segment is one replay row: its first state
    ``s_0``, the state ``s_n`` after it, its policy, its discounted partial return
    ``sum_k gamma^k r_k`` and whether it ended in a true terminal state. The critic ``V(s, phi(pi))``
    regresses

    ``y = partial_return + (1 - terminal) * gamma^n * V'(s_n, phi'(pi))``

    with ``n`` the segment's length (shorter than ``n_steps`` where the episode ended first). A time
    limit is bootstrapped through; a true terminal is not. The actor ascends ``V(s, phi(pi_theta))`` on
    start states of segments from the buffer, as in State PCAC.

    Target network: by default (``tau < 1``) ``V'`` is a Polyak-averaged copy of the critic (embedding
    included), updated after every critic gradient step; with ``tau = 1`` it is the critic itself, as
    Algorithm 2 is written. The default ``tau=0.005`` per step matches the thesis's implementation
    (0.05 once per phase of 10 critic steps: ``0.995^10 ~ 0.95``). On Pendulum-v1 (defaults, 50k steps,
    seeds 0-2, 10 evaluation episodes) the two were alike: -1156 on average with the target critic,
    -1191 without, within seed noise.

    Defaults: thesis Table 6, N-step on Pendulum (critic ``[512, 512, 512]``, actor ``[64]``, 512
    fingerprint probes, ``gamma=0.98``).

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param n_steps: Steps of each exploration policy before the next one takes over
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding (``n_probes``, ``embedding_dim``, ...)
    :param learning_rate: Actor learning rate (float or schedule; by default decayed linearly from 1e-3
        to 0 over the ``learn()`` budget)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows (segments)
    :param batch_size: Minibatch size
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase after every finished segment (by default ``(1, "episode")``), or every
        ``train_freq`` env steps (an ``int``)
    :param gamma: Discount factor
    :param tau: Polyak coefficient of the target critic, applied after every critic gradient step; 1: no target critic
    :param noise_std: Standard deviation of the parameter noise, or a range ``(low, high)`` to draw
        it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic
    :param normalize_obs: Standardise the observations the policies see, with statistics of the warm-up
        episodes, frozen from then on
    :param warmup_episodes: Episodes of freshly initialised networks collected before the first update
        (at least 1 with ``normalize_obs``)
    :param replay_sampling: ``"uniform"`` or ``"recency"`` (policies weighted by ``(1 / age) ** recency_exponent``)
    :param recency_exponent: Exponent of recency-weighted sampling
    :param policy_kwargs: Extra arguments of the policy, e.g. ``net_arch=dict(pi=[64], vf=[512, 512, 512])``
    :param stats_window_size: Episodes averaged for the rollout logs
    :param tensorboard_log: Tensorboard log folder
    :param verbose: 0 none, 1 training information, 2 debug
    :param seed: Seed of the pseudo random generators
    :param device: Torch device
    :param _init_setup_model: Whether to build the networks at creation
    """

    def __init__(
        self,
        policy: Union[str, type[BootstrappedPolicy]],
        env: Union[GymEnv, str],
        n_steps: int = 50,
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = DEFAULT_LEARNING_RATE,
        critic_learning_rate: Union[float, Schedule] = 1e-3,
        buffer_size: int = 5000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 0.98,
        tau: float = 0.005,
        noise_std: NoiseStd = 0.1,
        epsilon: float = 0.0,
        random_policy_prob: float = 0.0,
        n_actors: int = 1,
        train_freq: Union[int, tuple[int, str]] = (1, "episode"),
        normalize_obs: bool = True,
        warmup_episodes: int = 10,
        replay_sampling: str = "uniform",
        recency_exponent: float = 1.1,
        policy_kwargs: Optional[dict[str, Any]] = None,
        stats_window_size: int = 100,
        tensorboard_log: Optional[str] = None,
        verbose: int = 0,
        seed: Optional[int] = None,
        device: Union[th.device, str] = "auto",
        _init_setup_model: bool = True,
    ) -> None:
        check_positive("n_steps", n_steps)
        self.n_steps = n_steps
        super().__init__(
            policy,
            env,
            value_input="state",
            tau=tau,
            embedding=embedding,
            embedding_kwargs=embedding_kwargs,
            learning_rate=learning_rate,
            critic_learning_rate=critic_learning_rate,
            buffer_size=buffer_size,
            batch_size=batch_size,
            critic_steps=critic_steps,
            actor_steps=actor_steps,
            gamma=gamma,
            noise_std=noise_std,
            epsilon=epsilon,
            random_policy_prob=random_policy_prob,
            n_actors=n_actors,
            train_freq=train_freq,
            normalize_obs=normalize_obs,
            warmup_episodes=warmup_episodes,
            replay_sampling=replay_sampling,
            recency_exponent=recency_exponent,
            policy_kwargs=policy_kwargs,
            stats_window_size=stats_window_size,
            tensorboard_log=tensorboard_log,
            verbose=verbose,
            seed=seed,
            device=device,
            _init_setup_model=_init_setup_model,
        )

    def _segment_length(self) -> Optional[int]:
        return self.n_steps

    def _rows_per_rollout(self) -> Optional[int]:
        # One row per segment
        return 1

    def _store_rollout(self, rollout: Rollout) -> None:
        length = len(rollout.rewards)
        rows = {
            "obs": rollout.obs[:1],
            "next_obs": rollout.final_obs[None],
            "partial_return": discounted_returns_to_go(rollout.rewards, self.gamma)[:1],
            "discount": np.array([self.gamma**length * (1.0 - float(rollout.terminated))], dtype=np.float32),
        }
        self.replay_buffer.add(rollout.params, rows)
