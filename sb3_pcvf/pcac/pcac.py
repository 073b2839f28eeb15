"""Policy-Conditioned Actor Critic: State, Start State and State-Action variants (thesis 3.3, A.1)."""

from typing import Any, ClassVar, Optional, Union

import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.running_mean_std import RunningMeanStd
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import LinearSchedule

from sb3_pcvf.common.base_class import BasePCVF, Rollout
from sb3_pcvf.common.buffers import FieldSpec, PolicyBatch
from sb3_pcvf.common.exploration import NoiseStd
from sb3_pcvf.common.policies import VALUE_INPUTS, PCVFPolicy
from sb3_pcvf.common.returns import discounted_returns_to_go
from sb3_pcvf.common.validation import check_choice
from sb3_pcvf.embeddings import check_embedding

# The actor's default learning rate: decayed linearly from 1e-3 to 0 over the learn() budget
DEFAULT_LEARNING_RATE = LinearSchedule(1e-3, 0.0, 1.0)
# A training phase every 200 env steps: one per episode on Pendulum-v1, where the defaults were chosen, and the
# same number of gradient steps per env step on tasks whose episodes are shorter or end early
DEFAULT_TRAIN_FREQ = 200
# Four actors share the critic by default, so that a run whose single actor would settle in a poor local optimum
# still deploys one that learned (thesis 5.3)
DEFAULT_N_ACTORS = 4


class PCAC(BasePCVF):
    """
    Policy-Conditioned Actor Critic (Griesbach 2022, "Improving Policy-Conditioned Value Functions").

    The critic is given an embedding of the policy it evaluates and regresses Monte Carlo returns:

    - ``value_input="state"`` (State PCAC, Algorithm 1): ``V(s_t, phi(pi)) ~ G_t``, the discounted
      return-to-go of every step;
    - ``value_input="start_state"`` (Start State PCAC, Algorithm 4): ``V(phi(pi)) ~ G_0``, one row per episode;
    - ``value_input="state_action"`` (State-Action PCAC, Algorithm 5): ``Q(s_t, a_t, phi(pi)) ~ G_t``.

    The actor ascends the critic's value of its own embedding (differentiable in its parameters), on
    states sampled from the buffer. Exploration policies are parameter-noise copies of the actor
    (see :class:`~sb3_pcvf.common.exploration.ParameterExplorer`); each is stored once in the buffer's
    policy bank.

    Time limits: a time-limit truncation ends the Monte Carlo sum as the thesis does (the discount
    bounds the bias); to tell the critic the remaining time, wrap the env with sb3-contrib's
    ``TimeFeatureWrapper``. To cut training rollouts to N steps while evaluating on the full episode,
    make the training env with ``max_episode_steps=N`` (for example
    ``make_vec_env("HalfCheetah-v5", env_kwargs=dict(max_episode_steps=300))``) and evaluate on an env
    made without it. Under ``VecNormalize``, rows keep the normalised observations the exploration
    policy acted on, and policies are embedded as functions of normalised observations.

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param value_input: ``"state"``, ``"start_state"`` or ``"state_action"``
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding (``n_probes``, ``embedding_dim``, ...)
    :param learning_rate: Actor learning rate (float or schedule; by default decayed linearly from 1e-3
        to 0 over the ``learn()`` budget)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows (transitions; episodes for ``"start_state"``)
    :param batch_size: Minibatch size
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase every ``train_freq`` env steps (by default 200), or ``(n, "episode")``:
        every ``n`` finished exploration episodes
    :param gamma: Discount factor of the Monte Carlo returns
    :param noise_std: Standard deviation of the parameter noise, or a range ``(low, high)`` to draw
        it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic (by default 4; ``predict`` uses the one whose recent
        exploration episodes earned most)
    :param normalize_obs: Standardise the observations the policies see, with statistics of the warm-up
        episodes, frozen from then on
    :param warmup_episodes: Episodes of freshly initialised networks collected before the first update
        (at least 1 with ``normalize_obs``)
    :param normalize_targets: Standardise the Monte Carlo targets with running statistics of all
        targets stored so far (SB3's ``RunningMeanStd``): the critic predicts standardised returns; the
        actor's objective only changes by a positive scale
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

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": PCVFPolicy}
    # The value inputs this class accepts (checked once, in PCAC.__init__)
    value_inputs: ClassVar[tuple[str, ...]] = VALUE_INPUTS

    def __init__(
        self,
        policy: Union[str, type[PCVFPolicy]],
        env: Union[GymEnv, str],
        value_input: str = "state",
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = DEFAULT_LEARNING_RATE,
        critic_learning_rate: Union[float, Schedule] = 1e-3,
        buffer_size: int = 200_000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 0.99,
        noise_std: NoiseStd = 0.1,
        epsilon: float = 0.0,
        random_policy_prob: float = 0.0,
        n_actors: int = DEFAULT_N_ACTORS,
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
        check_choice("value_input", value_input, self.value_inputs)
        check_embedding(embedding, embedding_kwargs)
        self.value_input = value_input
        self.embedding = embedding
        self.embedding_kwargs = embedding_kwargs
        self.normalize_targets = normalize_targets
        self.target_rms = RunningMeanStd()
        super().__init__(
            policy,
            env,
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

    def _policy_options(self) -> dict[str, Any]:
        return dict(value_input=self.value_input, embedding=self.embedding, embedding_kwargs=self.embedding_kwargs)

    def _buffer_fields(self) -> FieldSpec:
        obs_shape = self.observation_space.shape
        action_shape = self.action_space.shape
        assert obs_shape is not None and action_shape is not None
        if self.value_input == "start_state":
            return {"target": ((), np.float32)}
        fields: FieldSpec = {"obs": (obs_shape, np.float32), "target": ((), np.float32)}
        if self.value_input == "state_action":
            fields["actions"] = (action_shape, np.float32)
        return fields

    def _rows_per_rollout(self) -> Optional[int]:
        # One row per episode for the start-state critic
        return 1 if self.value_input == "start_state" else super()._rows_per_rollout()

    def _store_rollout(self, rollout: Rollout) -> None:
        returns = discounted_returns_to_go(rollout.rewards, self.gamma)
        if self.value_input == "start_state":
            returns = returns[:1]
        if self.normalize_targets:
            self.target_rms.update(returns)
        if self.value_input == "start_state":
            rows = {"target": returns}
        else:
            rows = {"obs": rollout.obs, "target": returns}
            if self.value_input == "state_action":
                rows["actions"] = rollout.actions
        self.replay_buffer.add(rollout.params, rows)

    def _critic_inputs(self, data: dict[str, th.Tensor]) -> dict[str, th.Tensor]:
        return {name: data[name] for name in ("obs", "actions") if name in data}

    def train(self) -> None:
        self.policy.set_training_mode(True)
        self._update_learning_rates()
        self._train_critic()
        self._train_actor()
        self._n_updates += 1
        self.logger.record("train/n_updates", self._n_updates, exclude="tensorboard")

    def _train_critic(self) -> None:
        """``critic_steps`` regression steps of the critic (embedding included) on ``_critic_targets``."""
        critic = self.policy.critic
        losses = []
        for _ in range(self.critic_steps):
            batch = self.replay_buffer.sample(self.batch_size)
            embeddings = critic.embed(batch.policy_params)
            values = critic(embeddings, embedding_index=batch.policy_index, **self._critic_inputs(batch.data))
            loss = F.mse_loss(values, self._critic_targets(batch))
            self._critic_gradient_step(loss)
            losses.append(loss.item())
        if losses:
            self.logger.record("train/critic_loss", float(np.mean(losses)))

    def _critic_targets(self, batch: PolicyBatch) -> th.Tensor:
        """
        :param batch: Sampled rows
        :return: The critic's regression targets: the stored Monte Carlo returns, standardised if
            ``normalize_targets``
        """
        targets = batch.data["target"]
        if not self.normalize_targets:
            return targets
        return (targets - float(self.target_rms.mean)) / float(np.sqrt(self.target_rms.var + 1e-8))

    def _train_actor(self) -> None:
        """``actor_steps`` steps of every actor up the critic's value of its own embedding."""
        losses = []
        for _ in range(self.actor_steps):
            loss = -self._actor_values().mean(dim=1).sum()
            self._actor_gradient_step(loss)
            losses.append(loss.item() / self.n_actors)
        if losses:
            self.logger.record("train/actor_loss", float(np.mean(losses)))

    def _actor_values(self) -> th.Tensor:
        """
        :return: The critic's values of every actor, ``(n_actors, n_states)``: on sampled states, or
            ``(n_actors, 1)`` for the start-state critic; differentiable in the actors' parameters
        """
        params = self.policy.actor_params()
        embeddings = self.policy.critic.embed(params)
        if self.value_input == "start_state":
            return self.policy.critic(embeddings)[:, None]
        obs = self.replay_buffer.sample_data(self.batch_size, ("obs",))["obs"]
        inputs = {"obs": obs.repeat(self.n_actors, 1)}
        if self.value_input == "state_action":
            inputs["actions"] = self.functional_policy.forward(params, obs).reshape(self.n_actors * len(obs), -1)
        actor_index = th.arange(self.n_actors, device=self.device).repeat_interleave(len(obs))
        values = self.policy.critic(embeddings, embedding_index=actor_index, **inputs)
        return values.reshape(self.n_actors, len(obs))


class StartStatePCAC(PCAC):
    """
    Start State PCAC (thesis Algorithm 4): :class:`PCAC` whose critic ``V(phi(pi))`` regresses the
    return of each exploration episode from the policy embedding alone, one replay row per episode.
    The rl-zoo3 key ``ss_pcac``; defaults as :class:`PCAC`, but ``buffer_size`` counts episodes (1000,
    thesis Table 1).

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param value_input: Always ``"start_state"`` (any other value raises a ``ValueError``)
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding (``n_probes``, ``embedding_dim``, ...)
    :param learning_rate: Actor learning rate (float or schedule; by default decayed linearly from 1e-3
        to 0 over the ``learn()`` budget)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows (episodes)
    :param batch_size: Minibatch size
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase every ``train_freq`` env steps (by default 200), or ``(n, "episode")``:
        every ``n`` finished exploration episodes
    :param gamma: Discount factor of the Monte Carlo returns
    :param noise_std: Standard deviation of the parameter noise, or a range ``(low, high)`` to draw
        it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic (by default 4; ``predict`` uses the one whose recent
        exploration episodes earned most)
    :param normalize_obs: Standardise the observations the policies see, with statistics of the warm-up
        episodes, frozen from then on
    :param warmup_episodes: Episodes of freshly initialised networks collected before the first update
        (at least 1 with ``normalize_obs``)
    :param normalize_targets: Standardise the Monte Carlo targets with running statistics of all
        targets stored so far (SB3's ``RunningMeanStd``): the critic predicts standardised returns; the
        actor's objective only changes by a positive scale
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
        value_input: str = "start_state",
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = DEFAULT_LEARNING_RATE,
        critic_learning_rate: Union[float, Schedule] = 1e-3,
        buffer_size: int = 1000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 0.99,
        noise_std: NoiseStd = 0.1,
        epsilon: float = 0.0,
        random_policy_prob: float = 0.0,
        n_actors: int = DEFAULT_N_ACTORS,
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
        if value_input != "start_state":
            raise ValueError(
                f"StartStatePCAC fixes value_input='start_state', got value_input={value_input!r}; "
                "use PCAC to choose value_input"
            )
        super().__init__(
            policy,
            env,
            value_input=value_input,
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


class StateActionPCAC(PCAC):
    """
    State-Action PCAC (thesis Algorithm 5): :class:`PCAC` whose critic ``Q(s_t, a_t, phi(pi))``
    regresses the return-to-go of every step; the actor ascends ``Q(s, pi(s), phi(pi))``. The rl-zoo3
    key ``sa_pcac``; defaults as :class:`PCAC`.

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param value_input: Always ``"state_action"`` (any other value raises a ``ValueError``)
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding (``n_probes``, ``embedding_dim``, ...)
    :param learning_rate: Actor learning rate (float or schedule; by default decayed linearly from 1e-3
        to 0 over the ``learn()`` budget)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule)
    :param buffer_size: Maximum number of replay rows (transitions)
    :param batch_size: Minibatch size
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase every ``train_freq`` env steps (by default 200), or ``(n, "episode")``:
        every ``n`` finished exploration episodes
    :param gamma: Discount factor of the Monte Carlo returns
    :param noise_std: Standard deviation of the parameter noise, or a range ``(low, high)`` to draw
        it from log-uniformly for each exploration policy
    :param epsilon: Probability of exploring with the unperturbed actor
    :param random_policy_prob: Probability of exploring with a freshly initialised network
    :param n_actors: Number of actors sharing the critic (by default 4; ``predict`` uses the one whose recent
        exploration episodes earned most)
    :param normalize_obs: Standardise the observations the policies see, with statistics of the warm-up
        episodes, frozen from then on
    :param warmup_episodes: Episodes of freshly initialised networks collected before the first update
        (at least 1 with ``normalize_obs``)
    :param normalize_targets: Standardise the Monte Carlo targets with running statistics of all
        targets stored so far (SB3's ``RunningMeanStd``): the critic predicts standardised returns; the
        actor's objective only changes by a positive scale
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
        value_input: str = "state_action",
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = DEFAULT_LEARNING_RATE,
        critic_learning_rate: Union[float, Schedule] = 1e-3,
        buffer_size: int = 200_000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 0.99,
        noise_std: NoiseStd = 0.1,
        epsilon: float = 0.0,
        random_policy_prob: float = 0.0,
        n_actors: int = DEFAULT_N_ACTORS,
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
        if value_input != "state_action":
            raise ValueError(
                f"StateActionPCAC fixes value_input='state_action', got value_input={value_input!r}; "
                "use PCAC to choose value_input"
            )
        super().__init__(
            policy,
            env,
            value_input=value_input,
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
