"""Policies of policy-conditioned algorithms: flat-parameter actors plus a policy-conditioned critic."""

from typing import Any, Optional

import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from sb3_pcvf.common.critics import PolicyConditionedCritic, PolicyCritic
from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.common.normalization import ObservationNormalizer
from sb3_pcvf.common.validation import check_choice
from sb3_pcvf.embeddings import PolicyEmbedding, make_embedding

VALUE_INPUTS = ("state", "start_state", "state_action")


class FlatActor(nn.Module):
    """
    A deterministic actor whose only parameter is one flat vector, run through a :class:`FunctionalPolicy`.

    :param functional_policy: The architecture
    """

    def __init__(self, functional_policy: FunctionalPolicy) -> None:
        super().__init__()
        self.functional_policy = functional_policy
        self.params = nn.Parameter(functional_policy.init_params(1)[0])
        self.optimizer: Optional[th.optim.Optimizer] = None

    def forward(self, obs: th.Tensor) -> th.Tensor:
        """
        :param obs: Observations ``(N, obs_dim)``
        :return: Actions in [-1, 1] ``(N, action_dim)``
        """
        return self.functional_policy.forward(self.params, obs)


class PCVFPolicy(BasePolicy):
    """
    ``n_actors`` flat-parameter actors (thesis architecture: fully connected, ReLU, tanh) and one
    critic conditioned on a policy embedding. ``predict`` uses the active actor.

    :param observation_space: Observation space (flat ``Box``)
    :param action_space: Action space (``Box``)
    :param lr_schedule: Actor learning rate schedule
    :param critic_learning_rate: Initial critic learning rate (the algorithm updates it)
    :param net_arch: ``dict(pi=[...], vf=[...])``: actor and critic hidden layers
    :param value_input: ``"state"``, ``"start_state"`` or ``"state_action"``: what the critic sees besides the embedding
    :param embedding: Name of the policy embedding (see ``sb3_pcvf.embeddings.EMBEDDINGS``)
    :param embedding_kwargs: Options of the embedding
    :param n_actors: Number of actors
    :param normalize_obs: Whether actors see observations standardised by an
        :class:`~sb3_pcvf.common.normalization.ObservationNormalizer` (``predict`` applies it)
    :param optimizer_class: Optimizer of actors and critic
    :param optimizer_kwargs: Its options; with Adam on CPU, ``fused=True`` unless given
    """

    def __init__(
        self,
        observation_space: spaces.Box,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        critic_learning_rate: float = 1e-3,
        net_arch: Optional[dict[str, list[int]]] = None,
        value_input: str = "state",
        embedding: str = "fingerprint",
        embedding_kwargs: Optional[dict[str, Any]] = None,
        n_actors: int = 1,
        normalize_obs: bool = False,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: Optional[dict[str, Any]] = None,
    ) -> None:
        optimizer_kwargs = dict(optimizer_kwargs or {})
        if optimizer_class is th.optim.Adam:
            # Fused Adam is about 3x faster for these small networks on CPU
            optimizer_kwargs.setdefault("fused", True)
        super().__init__(
            observation_space,
            action_space,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            squash_output=True,
        )
        net_arch = dict(pi=[64], vf=[512, 512, 512]) if net_arch is None else net_arch
        if set(net_arch) != {"pi", "vf"}:
            raise ValueError(f"net_arch must be a dict with keys 'pi' and 'vf', got {net_arch!r}")
        check_choice("value_input", value_input, VALUE_INPUTS)
        self.net_arch = net_arch
        self.value_input = value_input
        self.embedding_name = embedding
        self.embedding_kwargs = embedding_kwargs
        self.n_actors = n_actors
        self.normalize_obs = normalize_obs
        self.critic_learning_rate = critic_learning_rate
        self.functional_policy = FunctionalPolicy(int(observation_space.shape[0]), int(action_space.shape[0]), net_arch["pi"])
        self._build(lr_schedule)

    def _build(self, lr_schedule: Schedule) -> None:
        self.actors = nn.ModuleList(FlatActor(self.functional_policy) for _ in range(self.n_actors))
        for actor in self.actors:
            actor.optimizer = self.optimizer_class(actor.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)
        self.critic = self.make_critic(make_embedding(self.embedding_name, self.functional_policy, self.embedding_kwargs))
        self.critic.optimizer = self.optimizer_class(
            self.critic.parameters(), lr=self.critic_learning_rate, **self.optimizer_kwargs
        )
        # Index of the actor used by predict(); a buffer so that it is saved with the policy
        self.register_buffer("active_actor", th.zeros((), dtype=th.long))
        self.obs_normalizer = ObservationNormalizer(self.functional_policy.obs_dim) if self.normalize_obs else None

    def make_critic(self, embedding: PolicyEmbedding) -> PolicyCritic:
        """
        :param embedding: The policy embedding, owned by the critic
        :return: The critic
        """
        obs_dim, action_dim = self.functional_policy.obs_dim, self.functional_policy.action_dim
        return PolicyConditionedCritic(
            embedding,
            state_dim=0 if self.value_input == "start_state" else obs_dim,
            action_dim=action_dim if self.value_input == "state_action" else 0,
            hidden_sizes=self.net_arch["vf"],
        )

    @property
    def actor(self) -> FlatActor:
        """The active actor."""
        return self.actors[int(self.active_actor)]

    def actor_params(self) -> th.Tensor:
        """:return: The parameters of all actors, stacked ``(n_actors, P)`` (differentiable)"""
        return th.stack([actor.params for actor in self.actors])

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            dict(
                critic_learning_rate=self.critic_learning_rate,
                net_arch=self.net_arch,
                value_input=self.value_input,
                embedding=self.embedding_name,
                embedding_kwargs=self.embedding_kwargs,
                n_actors=self.n_actors,
                normalize_obs=self.normalize_obs,
                optimizer_class=self.optimizer_class,
                optimizer_kwargs=self.optimizer_kwargs,
                lr_schedule=self._dummy_schedule,
            )
        )
        return data

    def forward(self, obs: th.Tensor, deterministic: bool = True) -> th.Tensor:
        return self._predict(obs, deterministic)

    def _predict(self, observation: PyTorchObs, deterministic: bool = True) -> th.Tensor:
        # The actors are deterministic: exploration happens in parameter space during training
        obs = observation.float()  # type: ignore[union-attr]
        if self.obs_normalizer is not None:
            obs = self.obs_normalizer(obs)
        return self.actor(obs)
