import re
import subprocess
import sys

import pytest

TINY_RUN = ["--timesteps", "600", "--eval-freq", "200", "--eval-episodes", "1", "--no-progress-bar"]


def test_quickstart_trains_prints_evaluation_and_draws_the_curve(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", *TINY_RUN, "--save", str(tmp_path / "m"), "--plot", str(tmp_path / "c.png")],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    )
    assert result.stdout.startswith("State PCAC on Pendulum-v1 after 600 steps (seed 0, ")
    assert re.search(
        r"evaluation return -?\d+\.\d \+/- \d+\.\d over 1 other episodes: (not )?solved \(>= -200\)", result.stdout
    )
    assert (tmp_path / "m.zip").exists()
    assert (tmp_path / "c.png").read_bytes().startswith(b"\x89PNG")
    # Run outside the repository: the committed TD3 curves are found next to the package
    assert "no TD3 reference" not in result.stdout


def test_quickstart_shows_a_progress_bar(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", "--timesteps", "400", "--eval-freq", "0", "--eval-episodes", "1", "--plot", ""],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    )
    assert "400/400" in result.stdout + result.stderr


@pytest.mark.parametrize(
    "options, message",
    [
        (["--timesteps", "0"], "--timesteps must be > 0"),
        (["--eval-freq", "-1"], "--eval-freq must be >= 0"),
        (["--stop-when-solved", "--eval-freq", "0"], "--stop-when-solved needs evaluations (--eval-freq > 0)"),
        (["--stop-when-solved", "--env", "MountainCarContinuous-v0"], "on an env with a solved return: ['Pendulum-v1']"),
    ],
)
def test_quickstart_rejects_bad_options(tmp_path, options, message):
    result = subprocess.run([sys.executable, "-m", "sb3_pcvf", *options], capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode != 0 and message in result.stderr


def test_quickstart_runs_comparing_start_state_pcac_too(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "sb3_pcvf", "--algo", "cmp_ss_pcac", *TINY_RUN, "--plot", ""],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    )
    assert result.stdout.startswith("Comparing Start State PCAC on Pendulum-v1 after 600 steps")


def test_quickstart_settings_are_the_zoo_entries():
    """The quick start's models have the hyperparameters of the shipped zoo files."""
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
            "normalize_obs",
            "warmup_episodes",
        ):
            assert getattr(model, name) == entry[name], (key, name)
        for name in ("learning_rate", "critic_learning_rate"):
            value = entry[name]
            initial = float(value[len("lin_") :]) if isinstance(value, str) else value
            schedule = model.lr_schedule if name == "learning_rate" else model.critic_lr_schedule
            assert schedule(1.0) == pytest.approx(initial) and (schedule(0.0) == 0) == isinstance(value, str), (key, name)
        assert (
            model.embedding == entry["embedding"]
            and model.critic.embedding.probes.shape[0] == entry["embedding_kwargs"]["n_probes"]
        )
        assert model.value_input == entry.get("value_input", "start_state" if key == "cmp_ss_pcac" else "state")
        assert (
            model.policy_kwargs.get("net_arch", dict(pi=[64], vf=[512, 512, 512])) == eval(entry["policy_kwargs"])["net_arch"]
        )


def run_in_process(monkeypatch, capsys, tmp_path, *options: str) -> str:
    import sb3_pcvf.__main__ as quickstart

    # Any evaluation counts as solved, so that a tiny run reaches it
    monkeypatch.setitem(quickstart.SOLVED, "Pendulum-v1", -1e9)
    monkeypatch.setattr(sys, "argv", ["sb3_pcvf", *TINY_RUN, "--plot", "", "--save", str(tmp_path / "m"), *options])
    quickstart.main()
    return capsys.readouterr().out


def test_quickstart_stops_at_the_first_solved_evaluation_and_deploys_its_model(monkeypatch, capsys, tmp_path):
    out = run_in_process(monkeypatch, capsys, tmp_path, "--stop-when-solved")
    assert out.startswith("State PCAC on Pendulum-v1 after 200 steps (seed 0, ")
    assert re.search(r"the model of its best evaluation: -?\d+\.\d at 200 steps\): evaluation return .* over 1 other", out)
    from sb3_pcvf import PCAC

    assert PCAC.load(tmp_path / "m").num_timesteps == 200


def test_quickstart_trains_the_whole_budget_and_deploys_its_best_evaluation(monkeypatch, capsys, tmp_path):
    out = run_in_process(monkeypatch, capsys, tmp_path)
    assert out.startswith("State PCAC on Pendulum-v1 after 600 steps (seed 0, ")
    # The deployed model is the one of the best of the evaluations at 200, 400 and 600 steps
    best_steps = int(re.search(r"best evaluation: -?\d+\.\d at (\d+) steps", out).group(1))
    from sb3_pcvf import PCAC

    assert best_steps in (200, 400, 600) and PCAC.load(tmp_path / "m").num_timesteps == best_steps
