"""Checks of the options a user passes: each raises a ``ValueError`` that names the option and what it accepts."""

from collections.abc import Collection
from typing import Any, Union


def check_positive(name: str, value: Union[int, float], integer: bool = False) -> None:
    """
    :param name: Option name, for the error message
    :param value: Its value
    :param integer: Whether the option counts something (then it must be an ``int``)
    """
    if integer and not isinstance(value, int):
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")


def check_non_negative(name: str, value: Union[int, float]) -> None:
    """
    :param name: Option name, for the error message
    :param value: Its value
    """
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")


def check_probability(name: str, value: float) -> None:
    """
    :param name: Option name, for the error message
    :param value: Its value
    """
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"{name} must be a probability in [0, 1], got {value!r}")


def check_choice(name: str, value: Any, choices: Collection[Any]) -> None:
    """
    :param name: Option name, for the error message
    :param value: Its value
    :param choices: The values it accepts
    """
    if value not in choices:
        raise ValueError(f"{name} must be one of {choices}, got {value!r}")
