"""Policy-conditioned actor critic whose critic regresses bootstrapped (temporal-difference) targets."""

from typing import Any, ClassVar, Union

import numpy as np
import torch as th
from stable_baselines3.common.policies import BasePolicy
from stable_baselines3.common.type_aliases import GymEnv
from stable_baselines3.common.utils import polyak_update

from sb3_pcvf.common.base_class import Rollout
from sb3_pcvf.common.buffers import FieldSpec, PolicyBatch
from sb3_pcvf.pcac.pcac import PCAC
from sb3_pcvf.pcac.policies import BootstrappedPolicy

BOOTSTRAPPED_VALUE_INPUTS = ("state", "state_action")


class BootstrappedPCAC(PCAC):
    """
    Base of the variants whose critic learns from bootstrapped targets instead of complete Monte Carlo
    returns (PSVF, PAVF, N-step PCAC). A replay row holds ``(obs, [action], next_obs, partial_return,
    discount)``, policy id; the critic regresses

    ``y = partial_return + discount * V'(next_obs, phi'(pi))``

    where ``discount`` is ``gamma^k`` for a row that covers ``k`` steps, or 0 if they ended in a true
    terminal state (a time limit is bootstrapped through), and ``V'`` is the target critic if ``tau < 1``,
    the critic itself if ``tau = 1`` (no target network), both without gradient. With
    ``value_input="state_action"`` the bootstrap action is the stored policy's action at ``next_obs``.

    By default every transition is a row (one-step targets, PSVF / PAVF); subclasses may override
    ``_store_rollout``. The actor update is the one of :class:`~sb3_pcvf.pcac.PCAC` (ascent of
    ``V(s, phi(pi_theta))`` or ``Q(s, pi_theta(s), phi(pi_theta))`` on states from the buffer).

    :param policy: The policy model
    :param env: The environment
    :param value_input: ``"state"`` (``V(s, phi(pi))``) or ``"state_action"`` (``Q(s, a, phi(pi))``)
    :param tau: Polyak coefficient of the target critic, applied after every critic gradient step;
        1 means no target critic
    :param kwargs: Options of :class:`~sb3_pcvf.pcac.PCAC`
    """

    policy_aliases: ClassVar[dict[str, type[BasePolicy]]] = {"MlpPolicy": BootstrappedPolicy}
    # The value inputs this class accepts (checked once, in PCAC.__init__)
    value_inputs: ClassVar[tuple[str, ...]] = BOOTSTRAPPED_VALUE_INPUTS
    policy: BootstrappedPolicy

    def __init__(
        self,
        policy: Union[str, type[BootstrappedPolicy]],
        env: Union[GymEnv, str],
        value_input: str,
        tau: float = 1.0,
        **kwargs: Any,
    ) -> None:
        if not 0.0 < tau <= 1.0:
            raise ValueError(f"tau must be in (0, 1] (1: no target critic), got {tau!r}")
        self.tau = tau
        # Bootstrapped targets are not the stored returns, which normalize_targets standardises
        super().__init__(policy, env, value_input=value_input, normalize_targets=False, **kwargs)

    def _policy_options(self) -> dict[str, Any]:
        return {**super()._policy_options(), "target_critic": self.tau < 1.0}

    def _buffer_fields(self) -> FieldSpec:
        obs_shape = self.observation_space.shape
        action_shape = self.action_space.shape
        assert obs_shape is not None and action_shape is not None
        fields: FieldSpec = {
            "obs": (obs_shape, np.float32),
            "next_obs": (obs_shape, np.float32),
            "partial_return": ((), np.float32),
            "discount": ((), np.float32),
        }
        if self.value_input == "state_action":
            fields["actions"] = (action_shape, np.float32)
        return fields

    def _store_rollout(self, rollout: Rollout) -> None:
        discount = np.full(len(rollout.rewards), self.gamma, dtype=np.float32)
        discount[-1] *= 1.0 - float(rollout.terminated)
        rows = {
            "obs": rollout.obs,
            "next_obs": np.concatenate([rollout.obs[1:], rollout.final_obs[None]]),
            "partial_return": rollout.rewards,
            "discount": discount,
        }
        if self.value_input == "state_action":
            rows["actions"] = rollout.actions
        self.replay_buffer.add(rollout.params, rows)

    def _next_critic_inputs(self, batch: PolicyBatch) -> dict[str, th.Tensor]:
        """
        :param batch: Sampled rows
        :return: The critic's inputs at ``next_obs``: the state, and the action of the row's own policy there
        """
        next_obs = batch.data["next_obs"]
        if self.value_input == "state":
            return {"obs": next_obs}
        params = batch.policy_params[batch.policy_index]
        return {"obs": next_obs, "actions": self.functional_policy.forward(params, next_obs[:, None, :])[:, 0]}

    def _critic_targets(self, batch: PolicyBatch) -> th.Tensor:
        return self.td_targets(batch)

    def td_targets(self, batch: PolicyBatch) -> th.Tensor:
        """
        :param batch: Sampled rows
        :return: ``partial_return + discount * V'(next_obs, phi'(pi))`` of every row, without gradient
        """
        critic = self.policy.critic if self.policy.critic_target is None else self.policy.critic_target
        with th.no_grad():
            embeddings = critic.embed(batch.policy_params)
            next_values = critic(embeddings, embedding_index=batch.policy_index, **self._next_critic_inputs(batch))
        return batch.data["partial_return"] + batch.data["discount"] * next_values

    def _critic_gradient_step(self, loss: th.Tensor) -> None:
        super()._critic_gradient_step(loss)
        if self.policy.critic_target is not None:
            polyak_update(self.policy.critic.parameters(), self.policy.critic_target.parameters(), self.tau)
