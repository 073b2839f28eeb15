import re
import subprocess
import sys

import pytest


def test_quickstart_trains_and_prints_evaluation(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", "--timesteps", "400", "--eval-episodes", "1", "--save", str(tmp_path / "m")],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    )
    assert result.stdout.startswith("Comparing Start State PCAC on Pendulum-v1 after 400 steps (seed 0)")
    assert re.search(r"evaluation return -?\d+\.\d \+/- \d+\.\d over 1 episodes", result.stdout)
    assert (tmp_path / "m.zip").exists()


def test_quickstart_rejects_bad_budget(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", "--timesteps", "0"], capture_output=True, text=True, cwd=tmp_path
    )
    assert result.returncode != 0 and "--timesteps must be > 0" in result.stderr


def test_quickstart_runs_state_pcac_too(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", "--algo", "pcac", "--timesteps", "400", "--eval-episodes", "1"],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    )
    assert result.stdout.startswith("State PCAC on Pendulum-v1 after 400 steps")


def test_quickstart_settings_are_the_zoo_entries():
    """The quick start's models have the hyperparameters of the shipped zoo files (thesis Tables 1 and 6)."""
    yaml = pytest.importorskip("yaml")
    from importlib.resources import files

    from sb3_pcvf.__main__ import ALGORITHMS

    for key, (_, make_model) in ALGORITHMS.items():
        path = files("sb3_pcvf.hyperparams") / f"{key}.yml"
        entry = yaml.safe_load(path.read_text())["Pendulum-v1"]
        model = make_model("Pendulum-v1", 0, 0)
        for name in (
            "noise_std",
            "epsilon",
            "random_policy_prob",
            "buffer_size",
            "batch_size",
            "critic_steps",
            "actor_steps",
            "gamma",
        ):
            assert getattr(model, name) == entry[name], (key, name)
        assert model.learning_rate == entry["learning_rate"] and model.critic_learning_rate == entry["critic_learning_rate"]
        assert (
            model.embedding == entry["embedding"]
            and model.critic.embedding.probes.shape[0] == entry["embedding_kwargs"]["n_probes"]
        )
        assert model.value_input == entry.get("value_input", "start_state" if key == "cmp_ss_pcac" else "state")
        assert (
            model.policy_kwargs.get("net_arch", dict(pi=[64], vf=[512, 512, 512])) == eval(entry["policy_kwargs"])["net_arch"]
        )
