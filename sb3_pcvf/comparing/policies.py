"""Policy of Comparing PCAC (thesis 5.2): the pair critic over the shared actors."""

from typing import Any

from sb3_pcvf.common.critics import PairCritic
from sb3_pcvf.common.policies import PCVFPolicy
from sb3_pcvf.embeddings import PolicyEmbedding


class ComparingPolicy(PCVFPolicy):
    """
    :class:`~sb3_pcvf.common.policies.PCVFPolicy` whose critic is a :class:`~sb3_pcvf.common.critics.PairCritic`.

    :param args: Positional arguments of :class:`~sb3_pcvf.common.policies.PCVFPolicy`
    :param symmetric: Whether the pair critic is antisymmetric
    :param kwargs: Keyword arguments of :class:`~sb3_pcvf.common.policies.PCVFPolicy`
        (``value_input``: ``"state"`` or ``"start_state"``)
    """

    def __init__(self, *args: Any, symmetric: bool = False, **kwargs: Any) -> None:
        # Read by make_critic, which the parent constructor calls
        self.symmetric = symmetric
        super().__init__(*args, **kwargs)

    def make_critic(self, embedding: PolicyEmbedding) -> PairCritic:
        state_dim = 0 if self.value_input == "start_state" else self.functional_policy.obs_dim
        return PairCritic(embedding, state_dim=state_dim, hidden_sizes=self.net_arch["vf"], antisymmetric=self.symmetric)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(symmetric=self.symmetric)
        return data
