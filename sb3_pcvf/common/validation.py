"""Checks of the options a user passes: each raises a ``ValueError`` that names the option and what it accepts."""

from collections.abc import Collection
from typing import Any, Union

from stable_baselines3.common.type_aliases import TrainFreq, TrainFrequencyUnit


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


def as_train_freq(train_freq: Union[int, tuple[int, str], TrainFreq]) -> TrainFreq:
    """
    :param train_freq: How often a training phase runs, as SB3's off-policy algorithms take it: an ``int``
        (env steps), or ``(frequency, unit)`` with unit ``"step"`` or ``"episode"`` (a list from a yml file too)
    :return: It as SB3's ``TrainFreq``
    """
    accepted = 'an int (env steps) or (frequency, "step" | "episode")'
    if isinstance(train_freq, TrainFreq):
        return train_freq
    if isinstance(train_freq, int) and not isinstance(train_freq, bool):
        train_freq = (train_freq, "step")
    if not isinstance(train_freq, (tuple, list)) or len(train_freq) != 2:
        raise ValueError(f"train_freq must be {accepted}, got {train_freq!r}")
    frequency, unit = train_freq
    check_choice("train_freq's unit", unit, [member.value for member in TrainFrequencyUnit])
    check_positive("train_freq's frequency", frequency, integer=True)
    return TrainFreq(frequency, TrainFrequencyUnit(unit))
