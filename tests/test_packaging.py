"""
The wheel: built from the checkout and installed (not editable) in another folder, it ships the top-level
``hyperparams/`` files byte for byte as ``sb3_pcvf.hyperparams``, and the zoo front end reads them there.
"""

import base64
import importlib.util
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
HYPERPARAMS = ROOT / "hyperparams"

# Run with PYTHONPATH=<site> from an empty folder: the package from the wheel, read as a user reads it. The
# editable install's finder (when this environment has one) is dropped: nothing may come from the checkout
ISOLATE = """
import sys
sys.meta_path[:] = [finder for finder in sys.meta_path if not getattr(finder, "__module__", "").startswith("__editable__")]
"""

FROM_CHECKOUT = """
import json, os
print(json.dumps({"from_checkout": sorted(
    name for name, module in sys.modules.items()
    if name.split(".")[0] == "sb3_pcvf" and not os.path.realpath(getattr(module, "__file__", None) or SITE).startswith(SITE)
)}))
"""

LIST_SCRIPT = """
import base64, json
from importlib.resources import files

import sb3_pcvf
import sb3_pcvf.hyperparams

def walk(folder, prefix=""):
    for entry in folder.iterdir():
        if entry.is_dir():
            if entry.name != "__pycache__":
                yield from walk(entry, f"{prefix}{entry.name}/")
        else:
            yield f"{prefix}{entry.name}", entry.read_bytes()

shipped = dict(walk(files("sb3_pcvf.hyperparams")))
print(json.dumps({
    "package": sb3_pcvf.__file__,
    "hyperparams": sb3_pcvf.hyperparams.__file__,
    "files": {name: base64.b64encode(data).decode() for name, data in shipped.items()},
}))
"""

ZOO_SCRIPT = """
import argparse, json

from sb3_pcvf.exp_manager import HYPERPARAMS_DIR, PCVFExperimentManager, resolve_config
from sb3_pcvf.zoo import register

register()
manager = PCVFExperimentManager(argparse.Namespace(), "pcac", "Pendulum-v1", "logs", n_timesteps=1000, seed=0, verbose=0, device="cpu")
hyperparams, _ = manager.read_hyperparameters()
print(json.dumps({
    "dir": str(HYPERPARAMS_DIR),
    "pcac": resolve_config("pcac", "Pendulum-v1", None),
    "td3": resolve_config("td3", "HalfCheetah-v5", None),
    "conf": resolve_config("pcac", "Pendulum-v1", "embeddings/flat.yml"),
    "config": manager.config,
    "entry": hyperparams,
}))
"""


def run_python(script: str, site: Path, cwd: Path) -> tuple[dict, str]:
    """Run ``script`` with only ``site`` on PYTHONPATH, in ``cwd``; return its last output line as JSON, and its output."""
    env = {**os.environ, "PYTHONPATH": str(site), "MPLBACKEND": "Agg"}
    code = ISOLATE + f"SITE = {os.path.realpath(site) + os.sep!r}\n" + textwrap.dedent(script) + FROM_CHECKOUT
    result = subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    *_, output, modules = result.stdout.strip().splitlines()
    assert json.loads(modules) == {"from_checkout": []}
    return json.loads(output), result.stdout


def repository_files() -> dict[str, bytes]:
    """Every file of the top-level hyperparams/ (byte-compiled files left out), by path relative to it."""
    return {
        path.relative_to(HYPERPARAMS).as_posix(): path.read_bytes()
        for path in HYPERPARAMS.rglob("*")
        if path.is_file() and "__pycache__" not in path.parts
    }


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    """The wheel built from the checkout, installed with ``pip install --target`` (not editable)."""
    # Offline, pip cannot fetch the build requirements (pyproject.toml): it builds with those installed here
    # (found without importing setuptools, which would replace distutils in this process)
    specs = {name: importlib.util.find_spec(name) for name in ("pip", "setuptools", "wheel")}
    missing = [name for name in ("pip", "setuptools") if specs[name] is None]
    if specs["setuptools"] and specs["wheel"] is None:
        setuptools_dir = Path(specs["setuptools"].submodule_search_locations[0])
        if not (setuptools_dir / "command" / "bdist_wheel.py").is_file():  # built in since setuptools 70.1
            missing.append("wheel")
    if missing:
        pytest.skip(
            f"cannot build a wheel offline: {', '.join(missing)} not installed (the build runs with --no-build-isolation)"
        )
    tmp = tmp_path_factory.mktemp("wheel")
    # Build outside the checkout: no build/ or egg-info left in the repository, no stale build/lib in the wheel
    extra_config = tmp / "build.cfg"
    extra_config.write_text(f"[build]\nbuild_base = {tmp / 'build'}\n[egg_info]\negg_base = {tmp}\n")
    env = {**os.environ, "DIST_EXTRA_CONFIG": str(extra_config)}
    pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
    build = subprocess.run(
        [*pip, "wheel", "--no-deps", "--no-build-isolation", "-w", str(tmp / "dist"), str(ROOT)],
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert build.returncode == 0, build.stdout + build.stderr
    wheels = list((tmp / "dist").glob("sb3_pcvf-*.whl"))
    assert len(wheels) == 1, wheels
    install = subprocess.run(
        [*pip, "install", "--no-deps", "--no-index", "--target", str(tmp / "site"), str(wheels[0])],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert install.returncode == 0, install.stdout + install.stderr
    return tmp / "site"


def test_wheel_ships_the_top_level_hyperparams_byte_for_byte(site, tmp_path):
    listed, _ = run_python(LIST_SCRIPT, site, tmp_path)
    assert Path(listed["package"]).resolve().is_relative_to(site.resolve())
    assert Path(listed["hyperparams"]).resolve().parent == (site / "sb3_pcvf" / "hyperparams").resolve()
    assert not (site / "hyperparams").exists()  # installed inside the package only
    shipped = {name: base64.b64decode(data) for name, data in listed["files"].items()}
    ours = repository_files()
    assert "pcac.yml" in ours and "embeddings/flat.yml" in ours
    # The same files, the same bytes: the wheel is built from the one copy
    assert sorted(set(ours) - set(shipped)) == [], "in hyperparams/, missing from the wheel"
    assert sorted(set(shipped) - set(ours)) == [], "in the wheel, not in hyperparams/"
    assert [name for name in ours if shipped[name] != ours[name]] == []


def test_wheel_holds_every_module_of_the_package(site):
    """setup.cfg lists the packages (find: cannot add the mapped sb3_pcvf.hyperparams): none left out."""
    ours = {path.relative_to(ROOT).as_posix() for path in (ROOT / "sb3_pcvf").rglob("*.py")}
    installed = {path.relative_to(site).as_posix() for path in (site / "sb3_pcvf").rglob("*.py")}
    assert sorted(ours - installed) == []
    assert (site / "sb3_pcvf" / "version.txt").read_text() == (ROOT / "sb3_pcvf" / "version.txt").read_text()


def test_zoo_front_end_reads_the_installed_files(site, tmp_path):
    pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
    yaml = pytest.importorskip("yaml")
    resolved, out = run_python(ZOO_SCRIPT, site, tmp_path)
    folder = site / "sb3_pcvf" / "hyperparams"
    assert Path(resolved["dir"]).resolve() == folder.resolve()
    assert resolved["pcac"] == resolved["config"] == str(Path(resolved["dir"]) / "pcac.yml")
    assert resolved["td3"] == str(Path(resolved["dir"]) / "td3.yml")
    assert resolved["conf"] == str(Path(resolved["dir"]) / "embeddings" / "flat.yml")
    assert f"Loading hyperparameters from: {resolved['pcac']}" in out
    assert Path(resolved["pcac"]).read_bytes() == (HYPERPARAMS / "pcac.yml").read_bytes()
    assert resolved["entry"] == yaml.safe_load((HYPERPARAMS / "pcac.yml").read_text())["Pendulum-v1"]
