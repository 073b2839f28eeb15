"""Policy-Conditioned Value Functions for Stable-Baselines3."""

import os

from sb3_pcvf.comparing import ComparingPCAC, ComparingStartStatePCAC
from sb3_pcvf.nstep import NStepPCAC
from sb3_pcvf.pbvf import PAVF, PSSVF, PSVF
from sb3_pcvf.pcac import PCAC, StartStatePCAC, StateActionPCAC

# Read version from file
version_file = os.path.join(os.path.dirname(__file__), "version.txt")
with open(version_file) as file_handler:
    __version__ = file_handler.read().strip()

__all__ = [
    "PAVF",
    "PCAC",
    "PSSVF",
    "PSVF",
    "ComparingPCAC",
    "ComparingStartStatePCAC",
    "NStepPCAC",
    "StartStatePCAC",
    "StateActionPCAC",
]
