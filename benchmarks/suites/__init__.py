"""
The named run sets of the benchmark, one file ``benchmarks/suites/<name>.yml`` each: a ``description`` of what the
set measures (the ablation page prints it above the set's table) and its ``runs``, each a :class:`Spec` at its
budget::

    description: >-
      State PCAC at the thesis's settings against one change each ...
    runs:
      - label: pcac-normalized
        env: Pendulum-v1
        key: pcac
        budget: 1000000
        seeds: 3
        conf: thesis/pcac.yml
        params:
          normalize: "dict(norm_obs=True, norm_reward=False)"
          normalize_targets: "True"
        why: >-
          The hypothesis the run tests

``env``, ``key`` and ``budget`` are required, the other fields default as in :class:`Spec`; ``params`` values are
the zoo's ``-params`` expressions, quoted. A run's label names the result folder ``benchmarks/results/<env>/<label>/``
and the row's ``algo`` column in ``summary.csv``.
"""

from dataclasses import MISSING, dataclass, field, fields
from pathlib import Path
from typing import Any, Optional

import yaml

FOLDER = Path(__file__).parent
PENDULUM = "Pendulum-v1"
HALFCHEETAH = "HalfCheetah-v5"
PCVF_KEYS = ("pcac", "ss_pcac", "sa_pcac", "nstep_pcac", "cmp_pcac", "cmp_ss_pcac", "pssvf", "psvf", "pavf")
# Headline runs use seeds from here on, never used to choose a setting; development seeds are 0-4
TEST_SEED = 100
# Every suite file, in the order of the report's tables; a label in several suites belongs to the first (its
# commands name that suite)
ORDER = (
    "pendulum-pcvf",
    "pendulum-best",
    "pendulum-baselines",
    "pendulum-actors",
    "halfcheetah",
    "untuned",
    "pendulum-thesis",
    "pendulum-baselines-dev",
    "halfcheetah-thesis",
    "ablation-nstep",
    "ablation-actors",
    "defaults-pendulum",
    "ablation-pcac",
    "ablation-comparing",
    "ablation-comparing-2M",
    "ablation-halfcheetah",
    "ablation-embeddings",
    "ablation-probes",
)
# The suites of the ablation page, in its order: each changes the thesis's settings, on the development seeds
ABLATIONS = (
    "defaults-pendulum",
    "ablation-nstep",
    "ablation-actors",
    "ablation-pcac",
    "ablation-comparing",
    "ablation-comparing-2M",
    "ablation-probes",
    "ablation-embeddings",
    "ablation-halfcheetah",
)


@dataclass(frozen=True)
class Spec:
    """
    :param env: Environment id
    :param key: Algorithm key of the zoo front end
    :param budget: Env steps (the suite's budget)
    :param label: Name of the run in the results (default: ``key``)
    :param params: Hyperparameters overriding the yml entry (the zoo's ``-params``), as ``name: value`` strings
    :param seeds: Number of seeds (``first_seed .. first_seed + seeds - 1``)
    :param eval_freq: Evaluation period in env steps (default: ``budget // n_evals`` of the runner)
    :param match_wall: Limit the training time to that of the PCVF runs on the same env
    :param conf: Hyperparameter file instead of the shipped ``<key>.yml`` (the zoo's ``-conf``), e.g.
        ``thesis/pcac.yml``
    :param first_seed: First seed: 0 for the development seeds that choices are made on, ``TEST_SEED`` for the
        headline runs of a frozen choice
    :param why: The hypothesis the run tests (not part of its identity)
    """

    env: str
    key: str
    budget: int
    label: str = ""
    params: dict[str, str] = field(default_factory=dict)
    seeds: int = 5
    eval_freq: Optional[int] = None
    match_wall: bool = False
    conf: Optional[str] = None
    first_seed: int = 0
    why: str = field(default="", compare=False)

    @property
    def name(self) -> str:
        """:return: The label, or the key when there is none"""
        return self.label or self.key

    @property
    def seed_range(self) -> range:
        """:return: The suite's seeds, ``first_seed .. first_seed + seeds - 1``"""
        return range(self.first_seed, self.first_seed + self.seeds)


class SuiteError(ValueError):
    """A suite file that does not declare its runs as :class:`Spec` fields."""


# The type of each field of a run in a suite file
FIELD_TYPES: dict[str, type] = {
    "env": str,
    "key": str,
    "budget": int,
    "label": str,
    "params": dict,
    "seeds": int,
    "eval_freq": int,
    "match_wall": bool,
    "conf": str,
    "first_seed": int,
    "why": str,
}
REQUIRED = tuple(
    spec_field.name for spec_field in fields(Spec) if spec_field.default is MISSING and spec_field.default_factory is MISSING
)
# Fields whose value must be positive (the first seed may be 0)
POSITIVE = ("budget", "seeds", "eval_freq")


def shown(path: Path) -> str:
    """
    :param path: A suite file or folder
    :return: The path relative to the checkout where it lies in it, else as given
    """
    resolved = path.resolve()
    root = FOLDER.parents[1]
    return str(resolved.relative_to(root)) if resolved.is_relative_to(root) else str(path)


def spec_from(run: Any, where: str) -> Spec:
    """
    :param run: One entry of a suite file's ``runs``
    :param where: The file and run, for the error messages
    :return: Its spec
    :raises SuiteError: For an unknown or missing field, or a value of the wrong type
    """
    if not isinstance(run, dict):
        raise SuiteError(f"{where}: expected a mapping of {', '.join(FIELD_TYPES)}, got {run!r}")
    unknown = [name for name in run if name not in FIELD_TYPES]
    if unknown:
        raise SuiteError(f"{where}: unknown field {unknown[0]!r} (fields: {', '.join(FIELD_TYPES)})")
    missing = [name for name in REQUIRED if name not in run]
    if missing:
        raise SuiteError(f"{where}: missing field {missing[0]!r}")
    for name, value in run.items():
        expected = FIELD_TYPES[name]
        # bool is a subclass of int: true is no seed count, 1 no flag
        if not isinstance(value, expected) or (expected is int and isinstance(value, bool)):
            raise SuiteError(f"{where}: field {name!r} must be of type {expected.__name__}, got {value!r}")
        if (name in POSITIVE and value < 1) or (name == "first_seed" and value < 0):
            raise SuiteError(f"{where}: field {name!r} must be {'>= 0' if name == 'first_seed' else '> 0'}, got {value}")
    for name, value in run.get("params", {}).items():
        if not isinstance(name, str) or not isinstance(value, str):
            raise SuiteError(
                f"{where}: field 'params' entry {name!r} must be a quoted string (a -params expression), got {value!r}"
            )
    return Spec(**run)


def load_suite(path: Path) -> tuple[str, list[Spec]]:
    """
    :param path: A suite file
    :return: Its description and its runs
    :raises SuiteError: Naming the file, the run and the field: for a file that is no mapping of ``description``
        and ``runs``, a run with an unknown or missing field or a value of the wrong type, or two runs of one label
        on one env
    """
    where = shown(path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise SuiteError(f"{where}: not valid YAML: {error}") from error
    if not isinstance(data, dict):
        raise SuiteError(f"{where}: expected a mapping with the fields 'description' and 'runs'")
    unknown = [name for name in data if name not in ("description", "runs")]
    if unknown:
        raise SuiteError(f"{where}: unknown field {unknown[0]!r} (fields: description, runs)")
    description, runs = data.get("description"), data.get("runs")
    if not isinstance(description, str) or not description.strip():
        raise SuiteError(f"{where}: missing field 'description' (the text of what the suite measures)")
    if not isinstance(runs, list) or not runs:
        raise SuiteError(f"{where}: missing field 'runs' (a list of runs)")
    specs = []
    for index, run in enumerate(runs, start=1):
        name = (run.get("label") or run.get("key")) if isinstance(run, dict) else None
        spec = spec_from(run, f"{where}, run {index}" + (f" ({name})" if name else ""))
        if any(other.env == spec.env and other.name == spec.name for other in specs):
            raise SuiteError(f"{where}, run {index}: label {spec.name!r} on {spec.env} is already a run of this suite")
        specs.append(spec)
    return description.strip(), specs


def load_suites(folder: Path, order: tuple[str, ...]) -> dict[str, tuple[str, list[Spec]]]:
    """
    :param folder: The folder of the suite files
    :param order: The name of every suite file in it (without ``.yml``), in the order to keep
    :return: Per suite name, its description and runs
    :raises SuiteError: For a suite file not in ``order``, a name in ``order`` without a file, or an invalid file
    """
    names = {path.stem for path in folder.glob("*.yml")}
    if names != set(order):
        raise SuiteError(
            f"{shown(folder)}: the suite files must be those of ORDER in {__name__}; "
            f"not in it: {sorted(names - set(order))}, without a file: {sorted(set(order) - names)}"
        )
    return {name: load_suite(folder / f"{name}.yml") for name in order}


_LOADED = load_suites(FOLDER, ORDER)
SUITES: dict[str, list[Spec]] = {name: specs for name, (_, specs) in _LOADED.items()}
DESCRIPTIONS: dict[str, str] = {name: description for name, (description, _) in _LOADED.items()}
# The three best keys of the 1M Pendulum table, continued to 2M (`pendulum-best.yml` tells why)
PENDULUM_BEST = tuple(spec.key for spec in SUITES["pendulum-best"])
# The thesis's best HalfCheetah variants (Figures 14, 17)
HALFCHEETAH_BEST = tuple(spec.key for spec in SUITES["halfcheetah"] if spec.key in PCVF_KEYS)


def find_spec(env: str, label: str) -> Optional[Spec]:
    """
    :param env: Environment id
    :param label: Run label
    :return: The spec of that run, or None if no suite has it
    """
    return next((spec for specs in SUITES.values() for spec in specs if spec.env == env and spec.name == label), None)


def suite_budget(env: str, label: str) -> Optional[int]:
    """
    :param env: Environment id
    :param label: Run label
    :return: The suite budget in env steps for that run, or None if no suite has it
    """
    spec = find_spec(env, label)
    return None if spec is None else spec.budget


def suite_of(env: str, label: str) -> Optional[str]:
    """
    :param env: Environment id
    :param label: Run label
    :return: The name of the suite that holds the run, or None
    """
    for suite, specs in SUITES.items():
        if any(spec.env == env and spec.name == label for spec in specs):
            return suite
    return None
