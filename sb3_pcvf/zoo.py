"""
The sb3-pcvf algorithms as rl-zoo3 algorithm keys.

:func:`register` adds every key to the zoo's ``ALGOS``, ``HYPERPARAMS_SAMPLER`` and
``HYPERPARAMS_CONVERTER``, so that the zoo's ``ExperimentManager``, ``enjoy``, Optuna search and
plots handle them like the zoo's own keys (which keep working).

Keys that stand for one ``value_input`` of a more general class (``ss_pcac``, ``sa_pcac``,
``cmp_ss_pcac``) are the named presets that fix it (:class:`~sb3_pcvf.StartStatePCAC`, ...).
"""

from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Any

from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_pcvf import (
    PAVF,
    PCAC,
    PSSVF,
    PSVF,
    ComparingPCAC,
    ComparingStartStatePCAC,
    NStepPCAC,
    StartStatePCAC,
    StateActionPCAC,
    hyperparams_opt,
)

PCVF_ALGOS: dict[str, type[BaseAlgorithm]] = {
    "pcac": PCAC,
    "ss_pcac": StartStatePCAC,
    "sa_pcac": StateActionPCAC,
    "nstep_pcac": NStepPCAC,
    "cmp_pcac": ComparingPCAC,
    "cmp_ss_pcac": ComparingStartStatePCAC,
    "pssvf": PSSVF,
    "psvf": PSVF,
    "pavf": PAVF,
}


def register() -> dict[str, type[BaseAlgorithm]]:
    """
    Add the available keys to rl-zoo3's ``ALGOS``, ``HYPERPARAMS_SAMPLER`` and ``HYPERPARAMS_CONVERTER``
    (idempotent).

    :return: The registered keys and their classes
    """
    from rl_zoo3 import hyperparams_opt as zoo_opt
    from rl_zoo3.utils import ALGOS

    ALGOS.update(PCVF_ALGOS)
    for key, algo_class in PCVF_ALGOS.items():
        zoo_opt.HYPERPARAMS_SAMPLER[key] = hyperparams_opt.sampler_for(algo_class)
        zoo_opt.HYPERPARAMS_CONVERTER[key] = hyperparams_opt.convert_pcvf_params
    return PCVF_ALGOS


@contextmanager
def override(module: ModuleType, name: str, value: Any) -> Iterator[None]:
    """
    Replace a global of a zoo module for the duration of the context (how the front ends hand the
    zoo's scripts their experiment manager or env factory without copying them).

    :param module: The module
    :param name: Name of the global
    :param value: Its value within the context
    """
    previous = getattr(module, name)
    setattr(module, name, value)
    try:
        yield
    finally:
        setattr(module, name, previous)
