"""Deprecated location of :class:`~sb3_pcvf.pcac.BootstrappedPolicy`, kept so that older imports and saved models resolve."""

import warnings

from sb3_pcvf.pcac.policies import BootstrappedPolicy

warnings.warn(
    "sb3_pcvf.pbvf.policies is deprecated: import BootstrappedPolicy from sb3_pcvf.pcac",
    DeprecationWarning,
    stacklevel=2,
)

__all__ = ["BootstrappedPolicy"]
