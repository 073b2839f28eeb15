"""
The sb3-pcvf algorithms as rl-zoo3 algorithm keys.

:func:`register` adds every key to the zoo's ``ALGOS``, ``HYPERPARAMS_SAMPLER`` and
``HYPERPARAMS_CONVERTER``, so that the zoo's ``ExperimentManager``, ``enjoy``, Optuna search and
plots handle them like the zoo's own keys (which keep working).

A key that stands for one ``value_input`` of a more general class (``ss_pcac``, ``sa_pcac``,
``cmp_ss_pcac``) maps to a subclass that fixes it: the zoo builds models as
``ALGOS[key](env=..., **hyperparams)`` and loads them as ``ALGOS[key].load(path)``, and both see the
variant. The general keys ``pcac`` and ``cmp_pcac`` are the classes themselves (``value_input``
defaults to ``"state"`` and may be set in the yml).
"""

import inspect
from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Any

from stable_baselines3.common.base_class import BaseAlgorithm

from sb3_pcvf import PAVF, PCAC, PSSVF, PSVF, ComparingPCAC, NStepPCAC, hyperparams_opt


def fix_value_input(algo_class: type[BaseAlgorithm], fixed: str, name: str, key: str) -> type[BaseAlgorithm]:
    """
    :param algo_class: A class with a ``value_input`` argument
    :param fixed: The ``value_input`` the subclass fixes
    :param name: Name of the subclass
    :param key: Its zoo key, for docs and error messages
    :return: A subclass of ``algo_class`` whose ``value_input`` is always ``fixed``
    """

    def __init__(self: BaseAlgorithm, policy: Any, env: Any, value_input: str = fixed, **kwargs: Any) -> None:
        if value_input != fixed:
            raise ValueError(
                f"The algorithm key {key!r} fixes value_input={fixed!r}, got value_input={value_input!r}; "
                f"use the general class {algo_class.__name__} to choose value_input"
            )
        algo_class.__init__(self, policy, env, value_input=value_input, **kwargs)  # type: ignore[call-arg]

    # help() and the samplers see the options of algo_class
    signature = inspect.signature(algo_class.__init__)
    __init__.__signature__ = signature.replace(  # type: ignore[attr-defined]
        parameters=[
            param.replace(default=fixed) if param.name == "value_input" else param for param in signature.parameters.values()
        ]
    )
    doc = f"{algo_class.__name__} with ``value_input={fixed!r}`` (rl-zoo3 key ``{key}``)."
    return type(name, (algo_class,), {"__init__": __init__, "__doc__": doc, "__module__": __name__})


StartStatePCAC = fix_value_input(PCAC, "start_state", "StartStatePCAC", "ss_pcac")
StateActionPCAC = fix_value_input(PCAC, "state_action", "StateActionPCAC", "sa_pcac")
ComparingStartStatePCAC = fix_value_input(ComparingPCAC, "start_state", "ComparingStartStatePCAC", "cmp_ss_pcac")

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
