"""Policy of policy-conditioned algorithms with bootstrapped targets: a target critic on top of :class:`PCVFPolicy`."""

from typing import Any, Optional

from stable_baselines3.common.type_aliases import Schedule

from sb3_pcvf.common.critics import PolicyCritic
from sb3_pcvf.common.policies import PCVFPolicy
from sb3_pcvf.embeddings import make_embedding


class BootstrappedPolicy(PCVFPolicy):
    """
    :class:`~sb3_pcvf.common.policies.PCVFPolicy` with, optionally, a target critic: a copy of the
    critic, policy embedding included, that the algorithm moves towards the critic by Polyak
    averaging and that computes bootstrapped targets. It is part of the policy, so it is saved with it.

    :param args: Positional arguments of :class:`~sb3_pcvf.common.policies.PCVFPolicy`
    :param target_critic: Whether to keep a target critic (``critic_target``; None if not)
    :param kwargs: Keyword arguments of :class:`~sb3_pcvf.common.policies.PCVFPolicy`
    """

    def __init__(self, *args: Any, target_critic: bool = False, **kwargs: Any) -> None:
        # Read by _build, which the parent constructor calls
        self.target_critic = target_critic
        super().__init__(*args, **kwargs)

    def _build(self, lr_schedule: Schedule) -> None:
        super()._build(lr_schedule)
        self.critic_target: Optional[PolicyCritic] = None
        if self.target_critic:
            embedding = make_embedding(self.embedding_name, self.functional_policy, self.embedding_kwargs)
            critic_target = self.make_critic(embedding)
            critic_target.load_state_dict(self.critic.state_dict())
            self.critic_target = critic_target.requires_grad_(False)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(target_critic=self.target_critic)
        return data
