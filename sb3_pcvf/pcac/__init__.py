from sb3_pcvf.pcac.pcac import PCAC, StartStatePCAC, StateActionPCAC

__all__ = ["PCAC", "StartStatePCAC", "StateActionPCAC"]
