"""Saving that survives a killed process, and loading that says what is wrong with a file."""

import io
import os
import pathlib
import zipfile
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Optional, Union

from stable_baselines3.common.save_util import json_to_data


def final_path(path: Union[str, pathlib.Path], suffix: str) -> pathlib.Path:
    """
    :param path: Destination as given to ``save``
    :param suffix: Suffix SB3 appends when the path has none (``"zip"``, ``"pkl"``)
    :return: The path SB3 would write to
    """
    path = pathlib.Path(path)
    return path.with_name(f"{path.name}.{suffix}") if path.suffix == "" else path


@contextmanager
def atomic_write(path: Union[str, pathlib.Path], suffix: str) -> Iterator[pathlib.Path]:
    """
    Yield a temporary path beside the destination; once the block has written it, it replaces the
    destination in one step (``os.replace``). If the block fails or the process dies, the destination
    is left as it was.

    :param path: Destination (missing folders are created)
    :param suffix: Suffix appended to a destination without one, as SB3 does
    :return: The temporary path to write
    """
    destination = final_path(path, suffix)
    destination.parent.mkdir(parents=True, exist_ok=True)
    # A suffix of its own, so that SB3 appends nothing to the temporary name
    tmp_path = destination.with_name(f".{destination.name}.{os.getpid()}.tmp")
    try:
        yield tmp_path
        with open(tmp_path, "rb") as file:
            os.fsync(file.fileno())
        os.replace(tmp_path, destination)
    finally:
        tmp_path.unlink(missing_ok=True)


def check_saved_class(
    path: Union[str, pathlib.Path, io.BufferedIOBase], algorithm_class: type, accepted: set[str]
) -> Optional[dict[str, Any]]:
    """
    Check, before loading, that ``path`` is a complete model zip saved by one of the ``accepted``
    classes: the algorithms derive from one another (Comparing PCAC from PCAC, say) but their models
    are not all interchangeable.

    :param path: The saved model (``.zip`` is tried when the path does not exist, as SB3 does)
    :param algorithm_class: The class asked to load it
    :param accepted: Names of the classes whose models it can load
    :return: The saved attributes (None for a stream, which is not checked)
    :raises ValueError: If the file is not a readable model zip, or holds a model of another class
    """
    if isinstance(path, io.BufferedIOBase):
        return None
    file_path = pathlib.Path(path)
    if not file_path.exists():
        file_path = final_path(file_path, "zip")
    try:
        with zipfile.ZipFile(file_path) as archive:
            data = json_to_data(archive.read("data").decode())
    except (zipfile.BadZipFile, KeyError, EOFError, ValueError) as error:
        raise ValueError(f"{path} is not a complete model zip saved by save() (truncated or damaged?): {error}") from error
    saved = data.get("_algorithm_name")
    if saved is None and "policy_class" in data:
        # Saved before the algorithm name was stored: the policy class must at least fit
        policy_class = data["policy_class"]
        expected = algorithm_class.policy_aliases["MlpPolicy"]
        if isinstance(policy_class, type) and issubclass(policy_class, expected):
            return data
        saved = f"another algorithm (policy class {getattr(policy_class, '__name__', policy_class)})"
    if saved not in accepted:
        raise ValueError(
            f"{path} holds a model saved by {saved}, not by {algorithm_class.__name__}: load it with the class that saved it"
        )
    return data
