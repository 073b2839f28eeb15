"""The run sets declared in ``benchmarks/suites/*.yml``: every file loads, and a malformed one is refused by name."""

import re
import shutil
from pathlib import Path

import pytest

from benchmarks.suites import (
    ABLATIONS,
    DESCRIPTIONS,
    FOLDER,
    ORDER,
    PCVF_KEYS,
    SUITES,
    TEST_SEED,
    Spec,
    SuiteError,
    load_suite,
    load_suites,
    shown,
)

ROOT = Path(__file__).resolve().parents[2]
VALID_RUN = """\
  - label: pcac-margin
    env: Pendulum-v1
    key: pcac
    budget: 1000
    params:
      margin: "10.0"
"""


def write_suite(folder: Path, runs: str, name: str = "broken", description: str = "A test suite") -> Path:
    path = folder / f"{name}.yml"
    path.write_text(f"description: {description}\nruns:\n{runs}")
    return path


def test_every_suite_file_loads_in_order():
    assert sorted(path.stem for path in FOLDER.glob("*.yml")) == sorted(ORDER)
    loaded = load_suites(FOLDER, ORDER)
    assert list(loaded) == list(ORDER) == list(SUITES)
    for name, (description, specs) in loaded.items():
        assert description == DESCRIPTIONS[name] and description
        assert specs == SUITES[name] and all(isinstance(spec, Spec) for spec in specs)
    assert set(ABLATIONS) <= set(ORDER)


def test_suite_files_keep_the_conventions_of_the_seeds_and_settings():
    for name, specs in SUITES.items():
        for spec in specs:
            if spec.conf is not None:
                assert (ROOT / "hyperparams" / spec.conf).is_file(), (name, spec.name)
            if name in ABLATIONS and spec.key in PCVF_KEYS:
                # Every ablation changes the thesis's settings, on the development seeds
                assert spec.conf == f"thesis/{spec.key}.yml" and spec.first_seed == 0, (name, spec.name)
            # A run of the thesis's settings on a plain key is labelled <key>-thesis
            if spec.conf is not None and not spec.params:
                assert spec.name.startswith(f"{spec.key}-thesis"), (name, spec.name)
    # The headline suites run on test seeds; one that starts past the first test seed says why
    for spec in SUITES["pendulum-pcvf"] + SUITES["halfcheetah"]:
        assert spec.first_seed >= TEST_SEED, spec.name
        if spec.first_seed != TEST_SEED:
            assert spec.why, spec.name


def test_a_run_loads_with_its_defaults_and_params(tmp_path):
    description, (spec,) = load_suite(write_suite(tmp_path, VALID_RUN))
    assert description == "A test suite"
    assert spec == Spec("Pendulum-v1", "pcac", 1000, label="pcac-margin", params={"margin": "10.0"})
    assert spec.seeds == 5 and spec.first_seed == 0 and spec.conf is None and not spec.match_wall


@pytest.mark.parametrize(
    "runs, message",
    [
        (VALID_RUN + "    budgt: 1000\n", r"run 1 \(pcac-margin\): unknown field 'budgt'"),
        (VALID_RUN.replace("    budget: 1000\n", ""), r"run 1 \(pcac-margin\): missing field 'budget'"),
        (
            VALID_RUN.replace("budget: 1000", "budget: '1000'"),
            r"run 1 \(pcac-margin\): field 'budget' must be of type int, got '1000'",
        ),
        (VALID_RUN.replace("budget: 1000", "budget: 0"), r"run 1 \(pcac-margin\): field 'budget' must be > 0, got 0"),
        (VALID_RUN + "    match_wall: 1\n", r"run 1 \(pcac-margin\): field 'match_wall' must be of type bool, got 1"),
        (VALID_RUN + "    seeds: true\n", r"run 1 \(pcac-margin\): field 'seeds' must be of type int, got True"),
        (VALID_RUN.replace('"10.0"', "10.0"), r"run 1 \(pcac-margin\): field 'params' entry 'margin' must be a quoted string"),
        (VALID_RUN + VALID_RUN, r"run 2: label 'pcac-margin' on Pendulum-v1 is already a run of this suite"),
        ("  - Pendulum-v1\n", r"run 1: expected a mapping"),
    ],
    ids=["unknown", "missing", "str-budget", "zero-budget", "int-bool", "bool-int", "unquoted-param", "duplicate", "list"],
)
def test_a_malformed_run_is_refused_naming_the_file_the_run_and_the_field(tmp_path, runs, message):
    path = write_suite(tmp_path, runs)
    with pytest.raises(SuiteError, match=rf"^{re.escape(str(path))}, {message}"):
        load_suite(path)


def test_a_malformed_file_is_refused_naming_it(tmp_path):
    path = tmp_path / "broken.yml"
    for text, message in (
        ("runs:\n" + VALID_RUN, "missing field 'description'"),
        ("description: A test suite\n", "missing field 'runs'"),
        ("description: A test suite\nbudget: 1000\nruns:\n" + VALID_RUN, "unknown field 'budget'"),
        ("description: [unclosed\n", "not valid YAML"),
        ("- a list\n", "expected a mapping"),
    ):
        path.write_text(text)
        with pytest.raises(SuiteError, match=f"^{re.escape(str(path))}: {message}"):
            load_suite(path)


def test_a_suite_file_of_the_checkout_is_named_from_the_checkout(tmp_path):
    assert shown(FOLDER / ".." / "suites" / "pendulum-pcvf.yml") == "benchmarks/suites/pendulum-pcvf.yml"
    assert shown(tmp_path / "broken.yml") == str(tmp_path / "broken.yml")


def test_every_suite_file_must_be_listed_and_every_listed_one_must_exist(tmp_path):
    folder = tmp_path / "suites"
    shutil.copytree(FOLDER, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    write_suite(folder, VALID_RUN, name="unlisted")
    with pytest.raises(SuiteError, match=r"not in it: \['unlisted'\], without a file: \[\]"):
        load_suites(folder, ORDER)
    (folder / "unlisted.yml").unlink()
    (folder / "ablation-nstep.yml").unlink()
    with pytest.raises(SuiteError, match=r"not in it: \[\], without a file: \['ablation-nstep'\]"):
        load_suites(folder, ORDER)
