from sb3_pcvf.pcac.bootstrapped import BootstrappedPCAC
from sb3_pcvf.pcac.pcac import PCAC, StartStatePCAC, StateActionPCAC
from sb3_pcvf.pcac.policies import BootstrappedPolicy

__all__ = ["PCAC", "BootstrappedPCAC", "BootstrappedPolicy", "StartStatePCAC", "StateActionPCAC"]
