"""Deprecated location of :class:`~sb3_pcvf.pcac.BootstrappedPCAC`, kept so that older imports and saved models resolve."""

import warnings

from sb3_pcvf.pcac.bootstrapped import BootstrappedPCAC

warnings.warn(
    "sb3_pcvf.pbvf.bootstrapped is deprecated: import BootstrappedPCAC from sb3_pcvf.pcac",
    DeprecationWarning,
    stacklevel=2,
)

__all__ = ["BootstrappedPCAC"]
