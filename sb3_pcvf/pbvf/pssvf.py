"""Parameter-Based Start State Value Function (Faccio et al. 2021; thesis 2.8.1)."""

from typing import Any, Optional, Union

import torch as th
from stable_baselines3.common.type_aliases import GymEnv, Schedule

from sb3_pcvf.common.exploration import NoiseStd
from sb3_pcvf.common.policies import PCVFPolicy
from sb3_pcvf.pcac import PCAC
from sb3_pcvf.pcac.pcac import DEFAULT_TRAIN_FREQ


class PSSVF(PCAC):
    """
    Parameter-Based Start State Value Function (Faccio et al. 2021, "Parameter-Based Value Functions").

    The critic ``V(theta)`` regresses the return of each exploration episode on the exploration
    policy's parameters (one replay row per episode); the actor ascends ``V(theta)``. This is Start State
    PCAC (thesis Algorithm 4) with the flat embedding and plain parameter-noise exploration;
    ``epsilon``, ``random_policy_prob`` and the other embeddings are the thesis's additions.

    Defaults: thesis Table 1, PSSVF on Pendulum (critic ``[512, 512, 512]``, actor ``[64]``). The return
    is undiscounted (``gamma=1``), as in the paper and in the thesis's implementation.

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding
    :param learning_rate: Actor learning rate (float or schedule)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows (episodes)
    :param batch_size: Minibatch size
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase every ``train_freq`` env steps (by default 200), or ``(n, "episode")``:
        every ``n`` finished exploration episodes
    :param gamma: Discount factor of the episode return
    :param noise_std: Standard deviation of the parameter noise, or a range ``(low, high)`` to draw
        it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic
    :param normalize_obs: Standardise the observations the policies see, with statistics of the warm-up
        episodes, frozen from then on
    :param warmup_episodes: Episodes of freshly initialised networks collected before the first update
        (at least 1 with ``normalize_obs``)
    :param normalize_targets: Standardise the episode returns with running statistics (the thesis code did)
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
        policy: Union[str, type[PCVFPolicy]],
        env: Union[GymEnv, str],
        embedding: str = "flat",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = 1e-4,
        critic_learning_rate: Union[float, Schedule] = 1e-4,
        buffer_size: int = 2_000_000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 1.0,
        noise_std: NoiseStd = 0.4,
        epsilon: float = 0.0,
        random_policy_prob: float = 0.0,
        n_actors: int = 1,
        train_freq: Union[int, tuple[int, str]] = DEFAULT_TRAIN_FREQ,
        normalize_obs: bool = True,
        warmup_episodes: int = 10,
        normalize_targets: bool = True,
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
        super().__init__(
            policy,
            env,
            value_input="start_state",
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
            normalize_targets=normalize_targets,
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
