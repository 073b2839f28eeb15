from sb3_pcvf.nstep.nstep import NStepPCAC

__all__ = ["NStepPCAC"]
