"""Appending rows to the result CSVs of the benchmark scripts."""

import csv
from pathlib import Path
from typing import Any, Callable


def append_rows(path: Path, columns: list[str], rows: list[dict[str, Any]]) -> None:
    """
    Append ``rows`` to the CSV at ``path``, writing the header first if the file is new.

    :param path: The CSV file (its folder is created if missing)
    :param columns: Column names, in file order
    :param rows: Rows with exactly these columns
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    is_new = not path.exists()
    with open(path, "a", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=columns)
        if is_new:
            writer.writeheader()
        writer.writerows(rows)


def finished_keys(path: Path, key: Callable[[dict[str, str]], tuple]) -> set[tuple]:
    """
    :param path: A result CSV (it may not exist yet)
    :param key: Maps a row to the key of its run, e.g. ``(variant, seed, env_steps)``
    :return: The keys of the runs the CSV has rows of
    """
    if not path.exists():
        return set()
    with open(path) as file:
        return {key(row) for row in csv.DictReader(file)}
