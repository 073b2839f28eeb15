"""Comparing Policy-Conditioned Actor Critic: RL as binary classification (thesis 5.2, Algorithms 3 and 6)."""

from typing import Any, ClassVar, Optional, Union

import numpy as np
import torch as th
import torch.nn.functional as F
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv, Schedule
from stable_baselines3.common.utils import LinearSchedule

from sb3_pcvf.common.critics import PairCritic
from sb3_pcvf.common.exploration import NoiseStd
from sb3_pcvf.common.validation import check_choice
from sb3_pcvf.comparing.policies import ComparingPolicy
from sb3_pcvf.pcac import PCAC
from sb3_pcvf.pcac.pcac import DEFAULT_TRAIN_FREQ

COMPARING_VALUE_INPUTS = ("state", "start_state")
ACTOR_LOSSES = ("logit", "bce")


def comparison_targets(first: th.Tensor, second: th.Tensor, margin: float = 0.0) -> th.Tensor:
    """
    Classification targets of pairs of returns.

    - ``margin = 0`` (thesis Algorithms 3 and 6): 1 if ``first > second``, 0 if ``first < second``, 0.5 on ties;
    - ``margin > 0`` (thesis equation 14): 1 if ``first > second + margin``, else 0.

    :param first: Returns of the first members ``(N,)``
    :param second: Returns of the second members ``(N,)``
    :param margin: Lead the first member needs to count as better
    :return: Targets ``(N,)``
    """
    if margin == 0.0:
        return 0.5 * (1.0 + th.sign(first - second))
    return (first > second + margin).float()


# The default learning rates, decayed linearly to 0 over the learn() budget: the actor's from 1e-4
DEFAULT_LEARNING_RATE = LinearSchedule(1e-4, 0.0, 1.0)
# and the critic's from 1e-3
DEFAULT_CRITIC_LEARNING_RATE = LinearSchedule(1e-3, 0.0, 1.0)


class ComparingPCAC(PCAC):
    """
    Comparing Policy-Conditioned Actor Critic (Griesbach 2022, section 5.2).

    The replay buffer holds the rows of State PCAC (``value_input="state"``, Algorithm 3: every state
    with its discounted return-to-go) or Start State PCAC (``"start_state"``, Algorithm 6: one return
    per episode). The critic is a :class:`~sb3_pcvf.common.critics.PairCritic`: given two
    (state, embedding) pairs, or two embeddings, it outputs the logit of the probability that the
    first earned more. Critic step: a batch of ``batch_size`` rows is split in half into pairs,
    labelled by :func:`comparison_targets`, and fitted by binary cross-entropy. Actor step: ``batch_size``
    replay rows ``(s, pi)`` are compared with each actor *on the same state*, ``f(s, phi(pi_theta), s, phi(pi))``
    (start state: ``f(phi(pi_theta), phi(pi))``), and the actor raises its chance of winning:

    - ``actor_loss="logit"``: maximise the mean logit, as the thesis's implementation does;
    - ``actor_loss="bce"``: minimise the cross-entropy of winning, ``-log sigmoid(logit)`` (the
      classification loss suggested in section 5.2), whose gradient fades once the actor is judged
      better, instead of pushing the logit on without bound.

    The improvements proposed in section 5.2 and not tried there:

    - ``symmetric=True``: an antisymmetric critic, ``f(a, b) = 1 - f(b, a)`` exactly by construction;
      with it a pair and its mirror give the same loss, so mirroring the batch adds nothing;
    - ``margin > 0``: equation 14, a win needs a lead of more than ``margin``, else the target is 0
      ("not better"). With ``symmetric=True`` a close pair is labelled 0 in both orders, which the
      antisymmetric critic best fits with 0.5: the margin then acts as a dead zone of ties.

    Defaults: thesis Table 6, Comp State on Pendulum (critic ``[512, 512, 512]``, actor ``[64]``, 512
    fingerprint probes). For Comp Start State the thesis used ``buffer_size=1000`` and 256 probes.

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param value_input: ``"state"`` or ``"start_state"``
    :param symmetric: Whether the critic is antisymmetric
    :param margin: Lead a return needs over the other to count as better (>= 0)
    :param actor_loss: ``"logit"`` or ``"bce"``
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding (``n_probes``, ``embedding_dim``, ...)
    :param learning_rate: Actor learning rate (float or schedule; by default decayed linearly from 1e-4
        to 0 over the ``learn()`` budget)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule; by default
        decayed linearly from 1e-3 to 0)
    :param buffer_size: Maximum number of replay rows (transitions; episodes for ``"start_state"``)
    :param batch_size: Rows per gradient step (``batch_size // 2`` pairs per critic step; >= 2)
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase every ``train_freq`` env steps (by default 200), or ``(n, "episode")``:
        every ``n`` finished exploration episodes
    :param gamma: Discount factor of the Monte Carlo returns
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

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": ComparingPolicy}
    # The value inputs this class accepts (checked once, in PCAC.__init__)
    value_inputs: ClassVar[tuple[str, ...]] = COMPARING_VALUE_INPUTS
    policy: ComparingPolicy

    def __init__(
        self,
        policy: Union[str, type[ComparingPolicy]],
        env: Union[GymEnv, str],
        value_input: str = "state",
        symmetric: bool = False,
        margin: float = 0.0,
        actor_loss: str = "logit",
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = DEFAULT_LEARNING_RATE,
        critic_learning_rate: Union[float, Schedule] = DEFAULT_CRITIC_LEARNING_RATE,
        buffer_size: int = 200_000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 0.99,
        noise_std: NoiseStd = 0.2,
        epsilon: float = 0.1,
        random_policy_prob: float = 0.1,
        n_actors: int = 1,
        train_freq: Union[int, tuple[int, str]] = DEFAULT_TRAIN_FREQ,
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
        if margin < 0:
            raise ValueError(f"margin must be >= 0, got {margin!r}")
        check_choice("actor_loss", actor_loss, ACTOR_LOSSES)
        if batch_size < 2:
            raise ValueError(f"batch_size must be >= 2 (a critic batch is split into pairs), got {batch_size!r}")
        self.symmetric = symmetric
        self.margin = margin
        self.actor_loss = actor_loss
        # The comparisons' labels do not depend on the returns' scale
        super().__init__(
            policy,
            env,
            value_input=value_input,
            normalize_targets=False,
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

    def _policy_options(self) -> dict[str, Any]:
        return {**super()._policy_options(), "symmetric": self.symmetric}

    def _train_critic(self) -> None:
        """``critic_steps`` binary cross-entropy steps of the pair critic on pairs of replay rows."""
        critic: PairCritic = self.policy.critic
        half = self.batch_size // 2
        first, second = slice(0, half), slice(half, 2 * half)
        losses = []
        for _ in range(self.critic_steps):
            batch = self.replay_buffer.sample(self.batch_size)
            inputs: dict[str, th.Tensor] = {}
            if self.value_input == "state":
                inputs = dict(obs_1=batch.data["obs"][first], obs_2=batch.data["obs"][second])
            logits = critic(
                critic.embed(batch.policy_params),
                embedding_index_1=batch.policy_index[first],
                embedding_index_2=batch.policy_index[second],
                **inputs,
            )
            returns = batch.data["target"]
            targets = comparison_targets(returns[first], returns[second], self.margin)
            loss = F.binary_cross_entropy_with_logits(logits, targets)
            self._critic_gradient_step(loss)
            losses.append(loss.item())
        if losses:
            self.logger.record("train/critic_loss", float(np.mean(losses)))

    def _actor_logits(self) -> th.Tensor:
        """
        :return: Logits that each actor beats replay policies, each on the replay policy's own state,
            ``(n_actors, batch_size)``; differentiable in the actors' parameters
        """
        critic: PairCritic = self.policy.critic
        batch = self.replay_buffer.sample(self.batch_size)
        with th.no_grad():
            others = critic.embed(batch.policy_params)
        # The actors' embeddings first, then the replay policies'; every actor meets every row
        embeddings = th.cat([critic.embed(self.policy.actor_params()), others])
        n_rows = len(batch.policy_index)
        actor_index = th.arange(self.n_actors, device=self.device).repeat_interleave(n_rows)
        other_index = (self.n_actors + batch.policy_index).repeat(self.n_actors)
        inputs: dict[str, th.Tensor] = {}
        if self.value_input == "state":
            obs = batch.data["obs"].repeat(self.n_actors, 1)
            inputs = dict(obs_1=obs, obs_2=obs)
        logits = critic(embeddings, embedding_index_1=actor_index, embedding_index_2=other_index, **inputs)
        return logits.reshape(self.n_actors, n_rows)

    def _train_actor(self) -> None:
        """``actor_steps`` steps of every actor towards winning its comparisons with replay policies."""
        losses = []
        for _ in range(self.actor_steps):
            logits = self._actor_logits()
            per_pair = -logits if self.actor_loss == "logit" else F.softplus(-logits)
            # Summed over actors: each actor gets the gradient of its own mean loss
            loss = per_pair.mean(dim=1).sum()
            self._actor_gradient_step(loss)
            losses.append(loss.item() / self.n_actors)
        if losses:
            self.logger.record("train/actor_loss", float(np.mean(losses)))


class ComparingStartStatePCAC(ComparingPCAC):
    """
    Comparing Start State PCAC (thesis Algorithm 6): :class:`ComparingPCAC` whose pair critic
    compares two policies by the returns of their episodes, one replay row per episode. The rl-zoo3
    key ``cmp_ss_pcac``; defaults as :class:`ComparingPCAC`, but ``buffer_size`` counts episodes
    (1000, thesis Table 6's Comp Start State).

    :param policy: The policy model (``"MlpPolicy"``)
    :param env: The environment (``Box`` observations and actions)
    :param value_input: Always ``"start_state"`` (any other value raises a ``ValueError``)
    :param symmetric: Whether the critic is antisymmetric
    :param margin: Lead a return needs over the other to count as better (>= 0)
    :param actor_loss: ``"logit"`` or ``"bce"``
    :param embedding: Policy embedding: ``"flat"``, ``"linear"``, ``"fingerprint"``, ``"random_probes"`` or ``"neuron"``
    :param embedding_kwargs: Options of the embedding (``n_probes``, ``embedding_dim``, ...)
    :param learning_rate: Actor learning rate (float or schedule; by default decayed linearly from 1e-4
        to 0 over the ``learn()`` budget)
    :param critic_learning_rate: Critic learning rate, embedding included (float or schedule; by default
        decayed linearly from 1e-3 to 0)
    :param buffer_size: Maximum number of replay rows (episodes)
    :param batch_size: Rows per gradient step (``batch_size // 2`` pairs per critic step; >= 2)
    :param critic_steps: Critic gradient steps per training phase
    :param actor_steps: Actor gradient steps per training phase
    :param train_freq: A training phase every ``train_freq`` env steps (by default 200), or ``(n, "episode")``:
        every ``n`` finished exploration episodes
    :param gamma: Discount factor of the Monte Carlo returns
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
        policy: Union[str, type[ComparingPolicy]],
        env: Union[GymEnv, str],
        value_input: str = "start_state",
        symmetric: bool = False,
        margin: float = 0.0,
        actor_loss: str = "logit",
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        learning_rate: Union[float, Schedule] = DEFAULT_LEARNING_RATE,
        critic_learning_rate: Union[float, Schedule] = DEFAULT_CRITIC_LEARNING_RATE,
        buffer_size: int = 1000,
        batch_size: int = 32,
        critic_steps: int = 10,
        actor_steps: int = 10,
        gamma: float = 0.99,
        noise_std: NoiseStd = 0.2,
        epsilon: float = 0.1,
        random_policy_prob: float = 0.1,
        n_actors: int = 1,
        train_freq: Union[int, tuple[int, str]] = DEFAULT_TRAIN_FREQ,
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
        if value_input != "start_state":
            raise ValueError(
                f"ComparingStartStatePCAC fixes value_input='start_state', got value_input={value_input!r}; "
                "use ComparingPCAC to choose value_input"
            )
        super().__init__(
            policy,
            env,
            value_input=value_input,
            symmetric=symmetric,
            margin=margin,
            actor_loss=actor_loss,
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
