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

Keys whose class is not importable from ``sb3_pcvf`` (a family still being written) are left out.
"""

import inspect
from collections.abc import Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import Any, Optional

from stable_baselines3.common.base_class import BaseAlgorithm

import sb3_pcvf
from sb3_pcvf import hyperparams_opt


def fix_value_input(algo_class: type[BaseAlgorithm], value_input: str, name: str, key: str) -> type[BaseAlgorithm]:
    """
    :param algo_class: A class with a ``value_input`` argument
    :param value_input: The value the subclass fixes
    :param name: Name of the subclass
    :param key: Its zoo key, for docs and error messages
    :return: A subclass of ``algo_class`` whose ``value_input`` is always ``value_input``
    """

    def __init__(self: BaseAlgorithm, policy: Any, env: Any, value_input: str = value_input, **kwargs: Any) -> None:
        if value_input != fixed:
            raise ValueError(
                f"The algorithm key {key!r} fixes value_input={fixed!r}, got value_input={value_input!r}; "
                f"use the general class {algo_class.__name__} to choose value_input"
            )
        algo_class.__init__(self, policy, env, value_input=value_input, **kwargs)  # type: ignore[call-arg]

    fixed = value_input
    signature = inspect.signature(algo_class.__init__)
    __init__.__signature__ = signature.replace(  # type: ignore[attr-defined]
        parameters=[
            param.replace(default=fixed) if param.name == "value_input" else param for param in signature.parameters.values()
        ]
    )
    doc = f"{algo_class.__name__} with ``value_input={value_input!r}`` (rl-zoo3 key ``{key}``)."
    return type(name, (algo_class,), {"__init__": __init__, "__doc__": doc, "__module__": __name__})


# Each key: (class exported by sb3_pcvf, value_input its subclass fixes or None, name of that subclass)
KEYS: dict[str, tuple[str, Optional[str], Optional[str]]] = {
    "pcac": ("PCAC", None, None),
    "ss_pcac": ("PCAC", "start_state", "StartStatePCAC"),
    "sa_pcac": ("PCAC", "state_action", "StateActionPCAC"),
    "nstep_pcac": ("NStepPCAC", None, None),
    "cmp_pcac": ("ComparingPCAC", None, None),
    "cmp_ss_pcac": ("ComparingPCAC", "start_state", "ComparingStartStatePCAC"),
    "pssvf": ("PSSVF", None, None),
    "psvf": ("PSVF", None, None),
    "pavf": ("PAVF", None, None),
}


def _make_algos() -> dict[str, type[BaseAlgorithm]]:
    """:return: Zoo key -> algorithm class, for every key whose class is importable from ``sb3_pcvf``"""
    algos = {}
    for key, (class_name, value_input, subclass_name) in KEYS.items():
        algo_class = getattr(sb3_pcvf, class_name, None)
        if algo_class is None:
            continue
        if value_input is not None and subclass_name is not None:
            algo_class = fix_value_input(algo_class, value_input, subclass_name, key)
        algos[key] = algo_class
    return algos


PCVF_ALGOS = _make_algos()
MISSING_KEYS = [key for key in KEYS if key not in PCVF_ALGOS]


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
