from sb3_pcvf.pbvf.bootstrapped import BootstrappedPCAC
from sb3_pcvf.pbvf.policies import BootstrappedPolicy
from sb3_pcvf.pbvf.pssvf import PSSVF
from sb3_pcvf.pbvf.psvf import PAVF, PSVF

__all__ = ["PAVF", "PSSVF", "PSVF", "BootstrappedPCAC", "BootstrappedPolicy"]
