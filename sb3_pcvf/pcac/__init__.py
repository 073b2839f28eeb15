from sb3_pcvf.pcac.pcac import PCAC

__all__ = ["PCAC"]
