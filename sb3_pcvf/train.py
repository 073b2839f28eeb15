"""
``python -m sb3_pcvf.train``: rl-zoo3's train script (every flag of ``python -m rl_zoo3.train``)
with the sb3-pcvf algorithm keys registered and the defaults of
:class:`~sb3_pcvf.exp_manager.PCVFExperimentManager`.
"""

import rl_zoo3.train as zoo_train

from sb3_pcvf.exp_manager import PCVFExperimentManager
from sb3_pcvf.zoo import override, register


def train() -> None:
    """Train (or optimise hyperparameters) as ``python -m rl_zoo3.train`` does, with the sb3-pcvf keys."""
    register()
    with override(zoo_train, "ExperimentManager", PCVFExperimentManager):
        zoo_train.train()


if __name__ == "__main__":
    train()
