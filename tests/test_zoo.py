"""rl-zoo3 integration: the front ends as a user runs them, the yml files, the samplers."""

import argparse
import configparser
import os
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml
from stable_baselines3.common.env_util import is_wrapped

rl_zoo3 = pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
import optuna  # noqa: E402
from rl_zoo3.utils import ALGOS  # noqa: E402

from benchmarks.turnover import EndOnTurnover  # noqa: E402
from sb3_pcvf.enjoy import enjoy  # noqa: E402
from sb3_pcvf.exp_manager import HYPERPARAMS_DIR, PCVFExperimentManager, resolve_config  # noqa: E402
from sb3_pcvf.hyperparams_opt import base_hyperparams, convert_pcvf_params, fold_hyperparams, sampler_for  # noqa: E402
from sb3_pcvf.zoo import PCVF_ALGOS, register  # noqa: E402

register()

ZOO_HYPERPARAMS = Path(rl_zoo3.__file__).parent / "hyperparams"
BASELINES = ("ddpg", "td3", "sac", "ppo", "ars")
# Tiny networks and few gradient steps: the commands, not the learning, are under test
TINY = [
    "-params",
    "normalize_obs:False",
    "warmup_episodes:0",
    "policy_kwargs:dict(net_arch=dict(pi=[8],vf=[16]))",
    "embedding_kwargs:dict(n_probes=4)",
    "critic_steps:2",
    "actor_steps:2",
]
ROOT = Path(__file__).resolve().parent.parent


def run(module: str, *args: str, cwd: Path) -> str:
    """Run ``python -m module args`` in ``cwd`` as a user would; return its output, fail with it."""
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
    result = subprocess.run(
        [sys.executable, "-m", module, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=300
    )
    output = result.stdout + result.stderr
    assert result.returncode == 0, f"python -m {module} {' '.join(args)} failed:\n{output[-4000:]}"
    return output


def run_script(script, *args: str, cwd: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Run a script's entry function in this process, as ``script args`` in ``cwd`` (no interpreter start-up)."""
    monkeypatch.chdir(cwd)
    monkeypatch.setattr(sys, "argv", [script.__name__, *args])
    script()


def run_folder(log_folder: Path, algo: str, env_id: str) -> Path:
    runs = sorted((log_folder / algo).glob(f"{env_id}_[0-9]*"))
    assert len(runs) == 1, runs
    return runs[0]


def make_manager(algo: str, env_id: str, log_folder: Path, **kwargs) -> PCVFExperimentManager:
    """The experiment manager as ``python -m sb3_pcvf.train`` builds it (no evaluation by default)."""
    kwargs = {"eval_freq": -1, "n_timesteps": 1000, "seed": 0, "verbose": 0, "device": "cpu", **kwargs}
    return PCVFExperimentManager(argparse.Namespace(), algo, env_id, str(log_folder), **kwargs)


def yml_entries() -> list[tuple[str, str, str]]:
    """(algorithm key, env id, ``-conf`` argument or "") of every shipped yml entry."""
    entries = []
    for path in sorted(HYPERPARAMS_DIR.rglob("*.yml")):
        conf = str(path.relative_to(HYPERPARAMS_DIR)) if path.parent != HYPERPARAMS_DIR else ""
        # embeddings/<name>.yml are State PCAC's; thesis/<key>.yml and <key>.yml their key's
        algo = "pcac" if path.parent.name == "embeddings" else path.stem
        # The "default" entries (any other env) are checked by test_envs_without_an_entry_get_the_class_defaults
        entries += [(algo, env_id, conf) for env_id in yaml.safe_load(path.read_text()) if env_id != "default"]
    return entries


def train_and_enjoy(algo: str, env_id: str, train_length: int, eval_length: int, cwd: Path) -> Path:
    """
    Train with the shipped hyperparameters (tiny networks, 600 steps, two evaluations) and enjoy the
    result; check that training episodes last ``train_length`` steps and evaluations ``eval_length``.

    :return: The run folder
    """
    out = run(
        "sb3_pcvf.train",
        *("--algo", algo, "--env", env_id, "-n", "600", "--eval-freq", "300", "--eval-episodes", "2"),
        *("--seed", "0", "--num-threads", "1", *TINY),
        cwd=cwd,
    )
    # The true path: the top-level hyperparams/ of the checkout in an editable install
    assert f"Loading hyperparameters from: {HYPERPARAMS_DIR / f'{algo}.yml'}" in out
    run_dir = run_folder(cwd / "logs", algo, env_id)
    assert (run_dir / f"{env_id}.zip").is_file()
    monitor = np.loadtxt(run_dir / "0.monitor.csv", delimiter=",", skiprows=2, ndmin=2)
    assert set(monitor[:, 1]) == {train_length}
    evaluations = np.load(run_dir / "evaluations.npz")
    assert evaluations["timesteps"].tolist() == [300, 600]
    assert set(evaluations["ep_lengths"].ravel()) == {eval_length}

    out = run(
        "sb3_pcvf.enjoy",
        *("--algo", algo, "--env", env_id, "-f", "logs/", "--no-render", "-n", str(eval_length), "--num-threads", "1"),
        cwd=cwd,
    )
    assert f"Loading logs/{algo}/{env_id}_1/{env_id}.zip" in out
    assert f"Episode Length {eval_length}" in out and "Mean reward" in out
    return run_dir


def test_pcac_train_enjoy_and_plot(tmp_path, monkeypatch, capsys):
    run_dir = train_and_enjoy("pcac", "Pendulum-v1", 200, 200, cwd=tmp_path)

    # The zoo's plot scripts read the logs
    run("sb3_pcvf.cli", "plot_train", "-a", "pcac", "-e", "Pendulum-v1", "-f", "logs/", "-w", "1", cwd=tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    from rl_zoo3.plots import all_plots, plot_from_file

    # plot_from_file aggregates several runs: a second seed, as a copy of the first
    shutil.copytree(run_dir, run_dir.with_name("Pendulum-v1_2"))
    run_script(
        all_plots,
        "-a",
        "pcac",
        "-e",
        "Pendulum-v1",
        "-f",
        "logs/",
        "--no-display",
        "-o",
        "results",
        cwd=tmp_path,
        monkeypatch=monkeypatch,
    )
    assert "|Pendulum-v1 |" in capsys.readouterr().out
    run_script(
        plot_from_file, "-i", "results.pkl", "-o", "curves.png", "--format", "png", cwd=tmp_path, monkeypatch=monkeypatch
    )
    assert (tmp_path / "curves.png").is_file()


def test_variant_trains_on_300_steps_and_is_evaluated_on_1000(tmp_path, monkeypatch, capsys):
    # HalfCheetah: training rollouts cut to 300 steps (yml env_kwargs), evaluation and enjoy on 1000
    train_and_enjoy("ss_pcac", "HalfCheetah-v5", 300, 1000, cwd=tmp_path)
    # An episode length given to enjoy is kept
    run_script(
        enjoy,
        *("--algo", "ss_pcac", "--env", "HalfCheetah-v5", "-f", "logs/", "--no-render", "-n", "100"),
        *("--env-kwargs", "max_episode_steps:50"),
        cwd=tmp_path,
        monkeypatch=monkeypatch,
    )
    assert "Episode Length 50" in capsys.readouterr().out


def test_zoo_baseline_gets_tuned_halfcheetah_v5_hyperparameters(tmp_path, monkeypatch, capsys):
    out = run(
        "sb3_pcvf.train",
        *("--algo", "td3", "--env", "HalfCheetah-v5", "-n", "110", "--eval-freq", "-1", "--seed", "0"),
        *("--num-threads", "1", "-params", "learning_starts:100"),
        cwd=tmp_path,
    )
    assert f"Loading hyperparameters from: {HYPERPARAMS_DIR / 'td3.yml'}" in out
    run_dir = run_folder(tmp_path / "logs", "td3", "HalfCheetah-v5")
    config = dict(yaml.load((run_dir / "HalfCheetah-v5" / "config.yml").read_text(), Loader=yaml.UnsafeLoader))
    assert config["policy_kwargs"] == "dict(net_arch=[400, 300])" and config["noise_type"] == "normal"
    run_script(
        enjoy,
        "--algo",
        "td3",
        "--env",
        "HalfCheetah-v5",
        "-f",
        "logs/",
        "--no-render",
        "-n",
        "20",
        cwd=tmp_path,
        monkeypatch=monkeypatch,
    )
    assert "Loading logs/td3/HalfCheetah-v5_1/HalfCheetah-v5.zip" in capsys.readouterr().out


def test_two_workers_share_one_sqlite_study(tmp_path):
    storage = f"sqlite:///{tmp_path / 'study.db'}"
    command = [
        sys.executable,
        *("-m", "sb3_pcvf.train", "--algo", "pcac", "--env", "Pendulum-v1", "-optimize", "--n-trials", "1"),
        *("-n", "400", "--n-evaluations", "1", "--eval-episodes", "1", "--storage", storage, "--study-name", "shared"),
        *("--sampler", "random", "--pruner", "none", "--no-optim-plots", "--num-threads", "1"),
    ]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    workers = [
        subprocess.Popen(
            [*command, "--seed", str(seed)], cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
        )
        for seed in (1, 2)
    ]
    outputs = [worker.communicate(timeout=300)[0] for worker in workers]
    for worker, output in zip(workers, outputs):
        assert worker.returncode == 0, output[-4000:]
    study = optuna.load_study(study_name="shared", storage=storage)
    trials = study.get_trials(states=[optuna.trial.TrialState.COMPLETE])
    assert len(trials) == 2, [trial.state for trial in study.trials] + [output[-3000:] for output in outputs]
    for trial in trials:
        assert {"noise_std", "epsilon", "random_policy_prob", "critic_learning_rate", "learning_rate"} <= set(trial.params)
        assert {"n_probes", "critic_width", "critic_depth", "batch_size_pow", "critic_steps", "actor_steps"} <= set(
            trial.params
        )
    assert list((tmp_path / "logs" / "pcac").glob("report_Pendulum-v1_*.csv"))

    # --trial-id builds the model of a trial: the critic it sampled, the yml's actor
    trial = study.trials[1]
    manager = make_manager("pcac", "Pendulum-v1", tmp_path / "logs", storage=storage, study_name="shared", trial_id=1)
    model, _ = manager.setup_experiment()
    assert model.policy.net_arch == {"pi": [64], "vf": [trial.params["critic_width"]] * trial.params["critic_depth"]}
    assert model.policy.embedding_kwargs == {"n_probes": trial.params["n_probes"]}
    assert model.batch_size == 2 ** trial.params["batch_size_pow"]


@pytest.mark.parametrize("algo", sorted(PCVF_ALGOS))
def test_optimize_runs_a_trial_for_every_key(tmp_path, monkeypatch, algo):
    monkeypatch.chdir(tmp_path)
    manager = make_manager(
        algo,
        "Pendulum-v1",
        tmp_path,
        n_timesteps=200,
        n_evaluations=1,
        n_eval_episodes=1,
        optimize_hyperparameters=True,
        n_trials=1,
        sampler="random",
        pruner="none",
        no_optim_plots=True,
    )
    assert manager.setup_experiment() is None
    manager.hyperparameters_optimization()
    # Default storage: a journal file in the log folder
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(manager.storage))
    study = optuna.load_study(study_name=f"{algo}_Pendulum-v1", storage=storage)
    assert [trial.state for trial in study.trials] == [optuna.trial.TrialState.COMPLETE]


@pytest.mark.parametrize("algo, env_id, conf", yml_entries())
def test_every_yml_entry_builds_a_model(tmp_path, monkeypatch, algo, env_id, conf):
    monkeypatch.chdir(tmp_path)  # MuJoCo may write its log here
    manager = make_manager(algo, env_id, tmp_path, config=conf or None)
    model, _ = manager.setup_experiment()
    assert type(model) is ALGOS[algo]
    if algo not in PCVF_ALGOS:
        return
    # Thesis policies: 3-64-1 on Pendulum, 17-128-128-6 on HalfCheetah (17-64-64-6 for the embedding comparison)
    expected_actor = {"Pendulum-v1": [64], "HalfCheetah-v5": [64, 64] if conf.startswith("embeddings") else [128, 128]}[env_id]
    assert model.policy.net_arch["pi"] == expected_actor
    # The replay buffer is allocated on the first insertion, not when the model is built
    assert model.replay_buffer.nbytes == 0
    # and fits, when full, in a third of a 24 GB machine
    assert model.estimate_buffer_nbytes() < 8e9
    if env_id == "HalfCheetah-v5":
        assert manager.env_kwargs == {"max_episode_steps": 300}
        assert manager.eval_env_kwargs == {"max_episode_steps": None}


def test_linear_schedules_of_both_learning_rates(tmp_path, monkeypatch):
    # What `-params learning_rate:"'lin_1e-4'" critic_learning_rate:"'lin_1e-3'"` passes to the manager
    monkeypatch.chdir(tmp_path)
    manager = make_manager(
        "cmp_ss_pcac", "Pendulum-v1", tmp_path, hyperparams={"learning_rate": "lin_1e-4", "critic_learning_rate": "lin_1e-3"}
    )
    model, _ = manager.setup_experiment()
    assert [model.lr_schedule(progress) for progress in (1.0, 0.5, 0.0)] == pytest.approx([1e-4, 5e-5, 0.0])
    assert [model.critic_lr_schedule(progress) for progress in (1.0, 0.5, 0.0)] == pytest.approx([1e-3, 5e-4, 0.0])


def test_keys_fix_value_input(tmp_path):
    assert set(ALGOS) >= {
        "pcac",
        "ss_pcac",
        "sa_pcac",
        "nstep_pcac",
        "cmp_pcac",
        "cmp_ss_pcac",
        "pssvf",
        "psvf",
        "pavf",
        "td3",
    }
    for key, value_input in [
        ("pcac", "state"),
        ("ss_pcac", "start_state"),
        ("sa_pcac", "state_action"),
        ("cmp_ss_pcac", "start_state"),
    ]:
        model = ALGOS[key]("MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=dict(pi=[4], vf=[4])))
        assert model.value_input == value_input
        model.save(tmp_path / key)
        assert ALGOS[key].load(tmp_path / key).value_input == value_input
    with pytest.raises(ValueError, match="StartStatePCAC fixes value_input='start_state'"):
        ALGOS["ss_pcac"]("MlpPolicy", "Pendulum-v1", value_input="state")


def test_enjoy_loads_without_allocating_the_replay_buffer(tmp_path):
    model = ALGOS["pcac"](
        "MlpPolicy", "Pendulum-v1", policy_kwargs=dict(net_arch=dict(pi=[4], vf=[4])), embedding_kwargs=dict(n_probes=2)
    )
    model.learn(400)
    assert model.replay_buffer.nbytes > 0
    model.save(tmp_path / "model")
    # What rl_zoo3.enjoy passes to load() for an algorithm outside its off-policy list
    custom_objects = {"learning_rate": 0.0, "lr_schedule": lambda _: 0.0, "clip_range": lambda _: 0.0}
    loaded = ALGOS["pcac"].load(tmp_path / "model", custom_objects=custom_objects, device="cpu", seed=0)
    assert loaded.replay_buffer.nbytes == 0


def test_evaluation_env_runs_the_registered_length(tmp_path):
    manager = make_manager("pcac", "Pendulum-v1", tmp_path, env_kwargs={"max_episode_steps": 50}, eval_freq=100)
    manager.setup_experiment()
    assert manager.env_kwargs == {"max_episode_steps": 50}
    assert manager.eval_env_kwargs == {"max_episode_steps": None}
    eval_env = manager.create_envs(1, eval_env=True)
    assert eval_env.envs[0].spec.max_episode_steps == 200
    assert manager.create_envs(1, no_log=True).envs[0].spec.max_episode_steps == 50
    # --eval-env-kwargs wins
    manager = make_manager(
        "pcac", "Pendulum-v1", tmp_path, env_kwargs={"max_episode_steps": 50}, eval_env_kwargs={"max_episode_steps": 70}
    )
    manager.setup_experiment()
    assert manager.eval_env_kwargs == {"max_episode_steps": 70}


def test_config_resolution(tmp_path):
    assert resolve_config("pcac", "Pendulum-v1", None) == str(HYPERPARAMS_DIR / "pcac.yml")
    assert resolve_config("pcac", "Hopper-v5", None) == str(HYPERPARAMS_DIR / "pcac.yml")
    assert resolve_config("td3", "HalfCheetah-v5", None) == str(HYPERPARAMS_DIR / "td3.yml")
    # Zoo keys on other envs: the zoo's own file
    assert resolve_config("td3", "Pendulum-v1", None) is None
    assert make_manager("td3", "Pendulum-v1", tmp_path).config == str(ZOO_HYPERPARAMS / "td3.yml")
    assert resolve_config("pcac", "Pendulum-v1", "embeddings/flat.yml") == str(HYPERPARAMS_DIR / "embeddings" / "flat.yml")
    own = tmp_path / "mine.yml"
    own.write_text("{}")
    assert resolve_config("pcac", "Pendulum-v1", str(own)) == str(own)
    with pytest.raises(ValueError, match="Hyperparameters not found for pcac-Hopper-v5"):
        make_manager("pcac", "Hopper-v5", tmp_path, config=str(own)).setup_experiment()


@pytest.mark.parametrize("algo", sorted(PCVF_ALGOS))
def test_envs_without_an_entry_get_the_class_defaults(tmp_path, monkeypatch, algo):
    """An env the shipped yml does not name trains the class as its constructor's defaults make it."""
    monkeypatch.chdir(tmp_path)
    model, _ = make_manager(algo, "MountainCarContinuous-v0", tmp_path).setup_experiment()
    algo_class = PCVF_ALGOS[algo]
    assert type(model) is algo_class
    reference = algo_class("MlpPolicy", "MountainCarContinuous-v0")
    for name in ("critic_steps", "actor_steps", "train_freq", "n_actors", "noise_std", "buffer_size", "normalize_obs"):
        assert getattr(model, name) == getattr(reference, name), name
    assert model.policy.net_arch == reference.policy.net_arch
    assert model.critic_lr_schedule(1.0) == reference.critic_lr_schedule(1.0)
    assert [model.lr_schedule(progress) for progress in (1.0, 0.0)] == [
        reference.lr_schedule(progress) for progress in (1.0, 0.0)
    ]


def test_default_optuna_storage(tmp_path):
    manager = make_manager("pcac", "Pendulum-v1", tmp_path, optimize_hyperparameters=True)
    assert manager.storage == str(tmp_path / "pcac" / "Pendulum-v1_study.log")
    assert manager.study_name == "pcac_Pendulum-v1"
    manager = make_manager(
        "pcac", "Pendulum-v1", tmp_path, optimize_hyperparameters=True, storage="sqlite:///x.db", study_name="s"
    )
    assert (manager.storage, manager.study_name) == ("sqlite:///x.db", "s")
    assert make_manager("pcac", "Pendulum-v1", tmp_path).storage is None


@pytest.mark.parametrize(
    "algo, embedding, size_option, extra",
    [
        ("pcac", "fingerprint", "n_probes", set()),
        ("pcac", "neuron", "embedding_dim", set()),
        ("nstep_pcac", "fingerprint", "n_probes", {"n_steps"}),
        ("cmp_pcac", "fingerprint", "n_probes", {"margin"}),
        ("pssvf", "flat", None, set()),
    ],
)
def test_samplers_keep_the_actor_and_search_the_thesis_parameters(algo, embedding, size_option, extra):
    base = {
        "embedding": embedding,
        "embedding_kwargs": {"probe_init": "uniform"} if size_option == "n_probes" else {},
        "policy_kwargs": {"net_arch": {"pi": [128, 128], "vf": [8]}, "optimizer_kwargs": {"eps": 1e-5}},
    }
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    trial = study.ask()
    with base_hyperparams(base):
        sampled = sampler_for(ALGOS[algo])(trial, 1, 1, {})
    critic = [trial.params["critic_width"]] * trial.params["critic_depth"]
    assert sampled["policy_kwargs"] == {"net_arch": {"pi": [128, 128], "vf": critic}, "optimizer_kwargs": {"eps": 1e-5}}
    assert sampled["batch_size"] == 2 ** trial.params["batch_size_pow"]
    tuned = {
        "noise_std",
        "epsilon",
        "random_policy_prob",
        "critic_learning_rate",
        "learning_rate",
        "critic_steps",
        "actor_steps",
    }
    assert tuned | extra <= set(sampled) and not {"n_steps", "margin"} - extra & set(sampled)
    if size_option is None:
        assert "embedding_kwargs" not in sampled
    else:
        assert sampled["embedding_kwargs"] == {**base["embedding_kwargs"], size_option: trial.params[size_option]}
    with pytest.raises(RuntimeError, match="sb3_pcvf.train -optimize"):
        sampler_for(ALGOS[algo])(study.ask(), 1, 1, {})


def test_converter_and_folding():
    params = {"critic_width": 256, "critic_depth": 2, "batch_size_pow": 5, "n_probes": 99, "noise_std": 0.1}
    assert convert_pcvf_params(params) == {"critic_net_arch": [256, 256], "batch_size": 32, "n_probes": 99, "noise_std": 0.1}
    with pytest.raises(ValueError, match="critic_net_arch needs the actor architecture"):
        fold_hyperparams({"policy_kwargs": {}}, {"critic_net_arch": [8]})


@pytest.mark.parametrize("algo", BASELINES)
def test_v5_baselines_copy_the_zoo_v4_entries(algo):
    ours = yaml.safe_load((HYPERPARAMS_DIR / f"{algo}.yml").read_text())
    zoo = yaml.safe_load((ZOO_HYPERPARAMS / f"{algo}.yml").read_text())
    assert ours == {"HalfCheetah-v5": zoo["HalfCheetah-v4"]}


def test_the_yml_files_live_in_the_top_level_hyperparams_only():
    """hyperparams/ at the top of the repository is the one copy, and the package (editable, or a checkout) reads it."""
    top = ROOT / "hyperparams"
    assert HYPERPARAMS_DIR.resolve() == top
    ours = {path.relative_to(top) for path in top.rglob("*.yml")}
    assert {Path(f"{key}.yml") for key in PCVF_ALGOS} | {Path(f"{algo}.yml") for algo in BASELINES} <= ours
    assert {Path("embeddings", f"{name}.yml") for name in ("flat", "neuron", "fingerprint")} <= ours
    assert not (ROOT / "sb3_pcvf" / "hyperparams").exists()
    # No copy elsewhere in the repository (tracked or not ignored): no file of the same name, none of the same bytes
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard"], cwd=ROOT, capture_output=True, text=True)
    if listed.returncode != 0:
        pytest.skip(f"not a git checkout: {listed.stderr.strip()}")
    contents = {path.read_bytes() for path in top.rglob("*.yml")}
    others = [ROOT / name for name in listed.stdout.splitlines() if not name.startswith("hyperparams/")]
    names = {path.name for path in ours}
    assert [path for path in others if path.name in names] == []
    assert [
        path for path in others if path.is_file() and path.suffix in (".yml", ".yaml") and path.read_bytes() in contents
    ] == []


def test_every_yml_file_ships_in_the_package():
    """setup.cfg installs the top-level hyperparams/ as sb3_pcvf.hyperparams, every yml file with it."""
    config = configparser.ConfigParser()
    config.read(ROOT / "setup.cfg")
    package_dir = dict(map(str.strip, line.split("=", 1)) for line in config["options"]["package_dir"].strip().splitlines())
    assert package_dir == {"sb3_pcvf.hyperparams": "hyperparams"}
    packages = config["options"]["packages"].split()
    assert {"sb3_pcvf", "sb3_pcvf.hyperparams", "sb3_pcvf.hyperparams.embeddings"} <= set(packages)
    shipped = set()
    for package in packages:
        if package.startswith("sb3_pcvf.hyperparams"):
            folder = ROOT / "hyperparams" / Path(*package.split(".")[2:])
            patterns = config["options.package_data"].get(package, "").split()
            shipped |= {path for pattern in patterns for path in folder.glob(pattern)}
    assert set((ROOT / "hyperparams").rglob("*.yml")) == shipped


TRAIN_ENV_WRAPPER = {"train_env_wrapper": "benchmarks.turnover.EndOnTurnover"}


def test_train_env_wrapper_wraps_the_training_envs_only(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo may write its log here
    hyperparams = {**TRAIN_ENV_WRAPPER, "env_wrapper": "gymnasium.wrappers.RecordEpisodeStatistics"}
    manager = make_manager("cmp_ss_pcac", "HalfCheetah-v5", tmp_path, hyperparams=hyperparams)
    model, _ = manager.setup_experiment()
    # Not handed to the algorithm
    assert "train_env_wrapper" not in manager._hyperparams
    train_env = model.get_env().envs[0]
    assert is_wrapped(train_env, EndOnTurnover) and is_wrapped(train_env, gym.wrappers.RecordEpisodeStatistics)
    # The zoo's env_wrapper inside, the training-only one around it
    assert isinstance(train_env, EndOnTurnover) and train_env.spec.max_episode_steps == 300
    eval_env = manager.create_envs(1, eval_env=True).envs[0]
    assert not is_wrapped(eval_env, EndOnTurnover) and is_wrapped(eval_env, gym.wrappers.RecordEpisodeStatistics)
    assert eval_env.spec.max_episode_steps == 1000
    assert is_wrapped(manager.create_envs(1, no_log=True).envs[0], EndOnTurnover)


def test_train_env_wrapper_on_the_wrong_env_is_a_clear_error(tmp_path):
    manager = make_manager("cmp_ss_pcac", "Pendulum-v1", tmp_path, hyperparams=TRAIN_ENV_WRAPPER)
    with pytest.raises(ValueError, match="HalfCheetah env, got PendulumEnv"):
        manager.setup_experiment()
