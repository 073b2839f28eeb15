from sb3_pcvf.pbvf.pssvf import PSSVF
from sb3_pcvf.pbvf.psvf import PAVF, PSVF
from sb3_pcvf.pcac import BootstrappedPCAC, BootstrappedPolicy

__all__ = ["PAVF", "PSSVF", "PSVF", "BootstrappedPCAC", "BootstrappedPolicy"]
