"""The benchmark runner, its evaluation callback and the report generator, on tiny runs and fake CSVs."""

import argparse
import csv
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable

import numpy as np
import pandas as pd
import pytest

pytest.importorskip("rl_zoo3", reason="the zoo extra is not installed: pip install -e .[zoo]")
pytest.importorskip("rliable", reason="the bench extra is not installed: pip install -e .[bench]")

from rl_zoo3.utils import StoreDict  # noqa: E402
from sb3_contrib import ARS  # noqa: E402
from stable_baselines3.common.save_util import load_from_pkl  # noqa: E402

from benchmarks import figures, final_policies, report  # noqa: E402
from benchmarks.checkpoint import latest_checkpoint, save_checkpoint  # noqa: E402
from benchmarks.evaluation import CURVE_COLUMNS, TimedEvalCallback  # noqa: E402
from benchmarks.results_csv import append_rows  # noqa: E402
from benchmarks.run import SUMMARY_COLUMNS, Run, append_summary, matched_wall, plan, read_csv, without_threads  # noqa: E402
from benchmarks.suites import SUITES, Spec  # noqa: E402
from sb3_pcvf import PCAC  # noqa: E402
from sb3_pcvf.exp_manager import PCVFExperimentManager  # noqa: E402
from sb3_pcvf.zoo import register  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
# Tiny networks and few gradient steps: the runner, not the learning, is under test
TINY = [
    "normalize_obs:False",
    "warmup_episodes:0",
    "policy_kwargs:dict(net_arch=dict(pi=[8],vf=[16]))",
    "embedding_kwargs:dict(n_probes=4)",
    "critic_steps:1",
    "actor_steps:1",
]


def runner_command(tmp_path: Path, timesteps: int, *extra: str) -> list[str]:
    return [
        sys.executable, "-m", "benchmarks.run", "--suite", "pendulum-pcvf", "--algos", "pcac", "--seeds", "0",
        "--timesteps", str(timesteps), "--n-evals", "2", "--eval-episodes", "2",
        "--results", str(tmp_path / "results"), "--logs", str(tmp_path / "logs"), *extra, "--params", *TINY,
    ]  # fmt: skip


def run_runner(tmp_path: Path, timesteps: int = 400) -> str:
    result = subprocess.run(runner_command(tmp_path, timesteps), cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    return result.stdout


def test_tiny_run_writes_curve_and_summary_then_is_skipped(tmp_path):
    out = run_runner(tmp_path)
    assert "0 of 1 runs already finished" in out
    summary = read_csv(tmp_path / "results" / "summary.csv")
    assert len(summary) == 1 and list(summary[0]) == SUMMARY_COLUMNS
    row = summary[0]
    assert (row["env"], row["algo"], row["seed"], row["env_steps"], row["eval_episodes"]) == (
        "Pendulum-v1",
        "pcac",
        "0",
        "400",
        "2",
    )
    assert float(row["wall_s"]) >= 0 and float(row["eval_mean"]) < 0
    curve = read_csv(tmp_path / "results" / "Pendulum-v1" / "pcac" / "seed0.csv")
    assert list(curve[0]) == CURVE_COLUMNS
    # step 0, then every 400 // 2 = 200 steps; the last row is the summary's
    assert [int(r["env_steps"]) for r in curve] == [0, 200, 400]
    assert [float(r["wall_s"]) for r in curve] == sorted(float(r["wall_s"]) for r in curve)
    assert curve[-1]["eval_mean"] == row["eval_mean"]

    out = run_runner(tmp_path)
    assert "1 of 1 runs already finished, 0 to train" in out
    assert len(read_csv(tmp_path / "results" / "summary.csv")) == 1
    # A longer budget is not finished yet: it trains again and adds a row
    run_runner(tmp_path, timesteps=600)
    assert [r["env_steps"] for r in read_csv(tmp_path / "results" / "summary.csv")] == ["400", "600"]


def stop_runner_after(process: subprocess.Popen, done: Callable[[], bool]) -> None:
    """SIGTERM the runner ``process`` once ``done()`` holds (the test fails if it exits or takes too long first)."""
    try:
        deadline = time.time() + 240
        while not done():
            assert time.time() < deadline and process.poll() is None, "the run did not get there"
            time.sleep(0.1)
    finally:
        process.send_signal(signal.SIGTERM)
        process.wait(timeout=60)


def test_stopped_runner_stops_its_run_and_records_nothing(tmp_path):
    command = runner_command(tmp_path, 10_000_000, "--eval-freq", "200", "--checkpoint-interval", "0")
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    curve = tmp_path / "logs" / "Pendulum-v1" / "pcac" / "seed0" / "curve.csv"
    stop_runner_after(process, lambda: latest_checkpoint(curve.parent / "checkpoints") is not None)
    time.sleep(2)
    size = curve.stat().st_size
    time.sleep(3)
    assert curve.stat().st_size == size, "the training process kept running"
    assert not (tmp_path / "results" / "summary.csv").exists()
    assert not (tmp_path / "results" / "Pendulum-v1" / "pcac" / "seed0.csv").exists()
    # Another budget is another run: the next start wipes the stale logs and checkpoints, trains from scratch
    out = run_runner(tmp_path)
    assert "resuming" not in out
    assert [int(r["env_steps"]) for r in read_csv(curve)] == [0, 200, 400]
    assert not (curve.parent / "checkpoints").exists()


def test_stopped_run_resumes_from_its_checkpoint(tmp_path):
    command = runner_command(tmp_path, 60_000, "--eval-freq", "3000", "--checkpoint-interval", "0")
    checkpoints = tmp_path / "logs" / "Pendulum-v1" / "pcac" / "seed0" / "checkpoints"
    process = subprocess.Popen(command, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    stop_runner_after(process, lambda: latest_checkpoint(checkpoints) is not None)
    checkpoint = latest_checkpoint(checkpoints)
    assert checkpoint is not None and 0 < checkpoint.env_steps < 60_000
    assert not (tmp_path / "results" / "summary.csv").exists()

    # The thread count changes the speed, not the run: it resumes at another one
    threads = "2" if (os.cpu_count() or 1) >= 2 else "1"
    result = subprocess.run([*command, "--threads", threads], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert f"resuming at {checkpoint.env_steps} env steps" in result.stdout
    curve = read_csv(tmp_path / "results" / "Pendulum-v1" / "pcac" / "seed0.csv")
    # The schedule once over, rows of the stopped process after its checkpoint dropped, training time continued
    assert [int(row["env_steps"]) for row in curve] == list(range(0, 60_001, 3000))
    walls = [float(row["wall_s"]) for row in curve]
    assert walls == sorted(walls) and walls[-1] >= checkpoint.wall_s
    summary = read_csv(tmp_path / "results" / "summary.csv")
    assert [row["env_steps"] for row in summary] == ["60000"]
    assert not checkpoints.exists()
    # The zoo's final model (where final_policies looks for it) counts every step, the stopped run's too
    model = PCAC.load(tmp_path / "logs" / "Pendulum-v1" / "pcac" / "seed0" / "pcac" / "Pendulum-v1_1" / "Pendulum-v1.zip")
    assert model.num_timesteps == 60_000


def test_threads_reach_the_training_command_but_not_what_a_checkpoint_must_match(tmp_path):
    spec = SUITES["pendulum-pcvf"][0]
    one, two = (Run(spec, 0, 400, 200, 2, threads=threads).command(tmp_path / "curve.csv", tmp_path) for threads in (1, 2))
    assert one[one.index("--num-threads") + 1] == "1" and two[two.index("--num-threads") + 1] == "2"
    assert without_threads(" ".join(one)) == without_threads(" ".join(two))
    other_seed = Run(spec, 1, 400, 200, 2).command(tmp_path / "curve.csv", tmp_path)
    assert without_threads(" ".join(other_seed)) != without_threads(" ".join(one))


def test_bad_thread_count_is_refused(tmp_path):
    result = subprocess.run(
        [*runner_command(tmp_path, 400, "--threads", "0"), "--dry-run"], cwd=ROOT, capture_output=True, text=True
    )
    assert result.returncode == 2 and "--threads must be in [1, " in result.stderr


def test_latest_checkpoint_is_the_complete_one_the_pointer_names(tmp_path):
    assert latest_checkpoint(tmp_path) is None
    model = PCAC(
        "MlpPolicy", "Pendulum-v1", embedding_kwargs=dict(n_probes=4), policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16]))
    )
    model.learn(400)
    first = save_checkpoint(tmp_path, model, "Pendulum-v1", wall_s=1.5, cpu_s=1.0)
    assert latest_checkpoint(tmp_path) == first and first.env_steps == 400
    model.learn(200, reset_num_timesteps=False)
    second = save_checkpoint(tmp_path, model, "Pendulum-v1", wall_s=2.5, cpu_s=2.0)
    # The new one replaces the old one, which is deleted
    assert latest_checkpoint(tmp_path) == second and not first.folder.exists()
    assert PCAC.load(second.model_path).num_timesteps == 600
    # A pointer to a checkpoint whose model is missing (a save cut short) names none
    second.model_path.unlink()
    assert latest_checkpoint(tmp_path) is None


@pytest.mark.parametrize(
    "algo, params",
    [("td3", ["policy_kwargs:dict(net_arch=[8])", "learning_starts:100"]), ("pcac", [*TINY, "normalize:True"])],
    ids=["td3-replay_buffer", "pcac-vecnormalize"],
)
def test_checkpoint_carries_replay_buffer_and_normalization(tmp_path, algo, params):
    checkpoints = tmp_path / "checkpoints"

    def train(budget: int) -> str:
        command = [
            sys.executable, "-m", "benchmarks.zoo_train", "--curve", str(tmp_path / "curve.csv"), "--checkpoints", str(checkpoints),
            "--checkpoint-interval", "0", "--algo", algo, "--env", "Pendulum-v1", "-n", str(budget), "--seed", "0",
            "--eval-freq", "300", "--eval-episodes", "1", "-f", str(tmp_path / "logs"), "--num-threads", "1", "-params", *params,
        ]  # fmt: skip
        result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert result.returncode == 0, result.stdout + result.stderr
        return result.stdout

    assert "Loading pretrained agent" not in train(600)
    # The checkpoint at 600 steps, continued to 1200 (as a stopped run resumes)
    out = train(1200)
    assert "Loading pretrained agent" in out
    checkpoint = latest_checkpoint(checkpoints)
    assert checkpoint is not None and checkpoint.env_steps == 1200
    assert [int(row["env_steps"]) for row in read_csv(tmp_path / "curve.csv")] == [0, 300, 600, 900, 1200]
    if algo == "td3":
        assert "Loading replay buffer" in out
        replay_buffer = load_from_pkl(checkpoint.folder / "replay_buffer.pkl")
        # Both halves' transitions (SB3 stores a step's transition after its callback: one per checkpoint is in flight)
        assert 1200 - 2 <= replay_buffer.size() <= 1200
    else:
        assert "Loading saved VecNormalize stats" in out
        statistics = load_from_pkl(checkpoint.folder / "Pendulum-v1" / "vecnormalize.pkl")
        assert statistics.obs_rms.count > 1200


ABLATION_SPECS = [spec for specs in SUITES.values() for spec in specs if spec.params]


@pytest.mark.parametrize("spec", ABLATION_SPECS, ids=[spec.name for spec in ABLATION_SPECS])
def test_every_ablation_change_reaches_the_model(tmp_path, monkeypatch, spec):
    monkeypatch.chdir(tmp_path)
    register()
    parser = argparse.ArgumentParser()
    parser.add_argument("-params", nargs="+", action=StoreDict, default={})
    params = parser.parse_args(["-params", *(f"{name}:{value}" for name, value in spec.params.items())]).params
    manager = PCVFExperimentManager(
        argparse.Namespace(),
        spec.key,
        spec.env,
        str(tmp_path),
        hyperparams=params,
        eval_freq=-1,
        n_timesteps=1000,
        seed=0,
        verbose=0,
        device="cpu",
    )
    model, _ = manager.setup_experiment()
    for name, value in params.items():
        if name == "embedding_kwargs":
            assert model.embedding_kwargs == value
        elif isinstance(value, str) and value.startswith("lin_"):
            initial = float(value.removeprefix("lin_"))
            assert getattr(model, name)(1.0) == initial and getattr(model, name)(0.5) == initial / 2, name
        elif name == "learning_rate":
            # SB3 keeps a constant learning rate as a constant schedule
            assert model.learning_rate(1.0) == model.learning_rate(0.0) == value, name
        elif name == "env_kwargs":
            # Training on the registered episode length instead of the yml's cut
            assert manager.env_kwargs == value == {} and manager.eval_env_kwargs == {}
            assert model.get_env().envs[0].spec.max_episode_steps == 1000
        elif name == "train_env_wrapper":
            # Around the training env only, with its keyword arguments where the zoo's dict form gives them
            wrapper_path, wrapper_kwargs = next(iter(value.items())) if isinstance(value, dict) else (value, {})
            wrapped = model.get_env().envs[0]
            assert type(wrapped).__name__ == wrapper_path.rsplit(".", 1)[-1]
            assert all(getattr(wrapped, keyword) == argument for keyword, argument in wrapper_kwargs.items())
            assert type(manager.create_envs(1, eval_env=True).envs[0]).__name__ != wrapper_path.rsplit(".", 1)[-1]
        elif name in ("normalize", "env_wrapper"):
            assert manager.normalize if name == "normalize" else manager.env_wrapper is not None
        else:
            assert getattr(model, name) == value, name


@pytest.mark.parametrize(
    "suite, algos, expected",
    [
        ("ablation-probes", ["cmp_ss_pcac-thesis"], ["cmp_ss_pcac-thesis"]),
        ("ablation-probes", ["cmp_ss_pcac-probes10", "cmp_ss_pcac-thesis"], ["cmp_ss_pcac-thesis", "cmp_ss_pcac-probes10"]),
        ("ablation-embeddings", ["pcac"], ["pcac-flat-2M", "pcac-neuron-2M", "pcac-fingerprint-2M"]),
        # n = 50 is the thesis's entry
        ("ablation-nstep", ["nstep_pcac-thesis"], ["nstep_pcac-thesis"]),
        ("ablation-nstep", ["nstep_pcac-n25", "nstep_pcac-thesis"], ["nstep_pcac-n25", "nstep_pcac-thesis"]),
        # A key without a label of its own in the suite: all its entries
        ("pendulum-thesis", ["cmp_ss_pcac"], ["cmp_ss_pcac-thesis", "cmp_ss_pcac-thesis-2M"]),
        ("ablation-comparing-2M", ["cmp_ss_pcac-lin_lr-2M"], ["cmp_ss_pcac-lin_lr-2M"]),
    ],
)
def test_algos_select_labels_and_keys_without_a_label(suite, algos, expected):
    args = argparse.Namespace(
        suite=suite, algos=algos, seeds=[0], timesteps=None, eval_freq=None, n_evals=20, max_wall=None, eval_episodes=10,
        params=[], checkpoint_interval=600.0, threads=1,
    )  # fmt: skip
    assert [run.spec.name for run in plan(args, [])] == expected


def test_summary_append_keeps_whole_rows(tmp_path):
    path = tmp_path / "summary.csv"
    row = dict(
        env="Pendulum-v1",
        algo="td3",
        seed=0,
        env_steps=20000,
        wall_s=1.5,
        eval_mean=-150.0,
        eval_std=80.0,
        eval_episodes=10,
        date="2026-01-01",
    )
    append_summary(path, row)
    append_summary(path, {**row, "seed": 1})
    lines = path.read_text().splitlines()
    assert lines[0] == ",".join(SUMMARY_COLUMNS) and len(lines) == 3
    assert not list(tmp_path.glob(".*.tmp"))


def test_is_done_and_matched_wall():
    spec = Spec("Pendulum-v1", "td3", 20_000)
    run = Run(spec, seed=0, budget=20_000, eval_freq=1000, eval_episodes=10)
    row = dict(env="Pendulum-v1", algo="td3", seed="0", env_steps="20000", wall_s="100")
    assert run.is_done([row]) and not run.is_done([{**row, "env_steps": "5000"}]) and not run.is_done([{**row, "seed": "1"}])
    walled = Run(spec, seed=0, budget=20_000, eval_freq=1000, eval_episodes=10, max_wall_s=100.0)
    assert walled.is_done([{**row, "env_steps": "5000"}])
    td3 = next(spec for spec in SUITES["halfcheetah"] if spec.key == "td3")
    rows = [
        dict(env="HalfCheetah-v5", algo=algo, seed="100", wall_s=wall)
        for algo, wall in (("cmp_pcac", "100"), ("nstep_pcac", "300"), ("cmp_ss_pcac-norm_obs", "9"))
    ]
    rows.append(dict(env="Pendulum-v1", algo="td3", seed="100", wall_s="7"))
    # A baseline at its own fixed budget (ARS at the zoo's 12.5M) is no PCVF run to match
    rows.append(dict(env="HalfCheetah-v5", algo="ars-12M", seed="100", wall_s="5"))
    # Nor are development seeds run under the suite's labels
    rows += [dict(env="HalfCheetah-v5", algo=algo, seed="0", wall_s="1") for algo in ("pcac", "td3")]
    assert matched_wall(td3, rows) == 200.0 and matched_wall(td3, []) is None
    # Once a baseline seed has finished, the others (PPO's too) train as long as it did, whatever PCVF runs finish since
    rows.append(dict(env="HalfCheetah-v5", algo="td3", seed="100", wall_s="150"))
    ppo = next(spec for spec in SUITES["halfcheetah"] if spec.key == "ppo")
    assert matched_wall(td3, rows) == 150.0 and matched_wall(ppo, rows) == 150.0
    nstep = Run(
        SUITES["ablation-nstep"][0],
        seed=3,
        budget=1000,
        eval_freq=100,
        eval_episodes=10,
        max_wall_s=5.0,
        extra_params=("tau:1.0",),
    )
    command = nstep.command(Path("c.csv"), Path("logs"))
    assert command[command.index("--algo") + 1] == "nstep_pcac" and command[command.index("--seed") + 1] == "3"
    assert command[command.index("--max-wall") + 1] == "5.0" and command[-3:] == ["-params", "n_steps:25", "tau:1.0"]


@pytest.mark.parametrize("n_actors", [1, 2])
def test_callback_evaluates_on_schedule_and_every_actor(tmp_path, n_actors):
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf import PCAC

    model = PCAC(
        "MlpPolicy", "Pendulum-v1", n_actors=n_actors, embedding_kwargs=dict(n_probes=4),
        policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), critic_steps=1, actor_steps=1, seed=0,
    )  # fmt: skip
    curve = tmp_path / "curve.csv"
    callback = TimedEvalCallback(make_vec_env("Pendulum-v1", seed=1), eval_freq=300, n_eval_episodes=2, curve_path=curve)
    model.learn(1000, callback=callback)
    rows = read_csv(curve)
    # Step 0, every 300 env steps, and the end
    assert [int(row["env_steps"]) for row in rows] == [0, 300, 600, 900, 1000]
    for row in rows:
        if n_actors == 1:
            assert row["actors_mean"] == row["eval_mean"]


def test_callback_scores_the_deployed_actor_not_the_best(tmp_path):
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf import PCAC

    model = PCAC(
        "MlpPolicy", "Pendulum-v1", n_actors=2, embedding_kwargs=dict(n_probes=4),
        policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])), critic_steps=1, actor_steps=1, seed=0,
    )  # fmt: skip
    # Actor 1 scores best on the evaluation episodes, but the model deploys actor 0
    model.evaluate_actors = lambda env, n_eval_episodes, select_best: [(-500.0, 5.0), (-100.0, 1.0)]
    model.select_actor(0)
    curve = tmp_path / "curve.csv"
    callback = TimedEvalCallback(make_vec_env("Pendulum-v1", seed=1), eval_freq=300, n_eval_episodes=2, curve_path=curve)
    model.learn(600, callback=callback)
    for row in read_csv(curve):
        assert (float(row["eval_mean"]), float(row["eval_std"]), float(row["actors_mean"])) == (-500.0, 5.0, -300.0)


def test_wall_limit_stops_training(tmp_path):
    from stable_baselines3.common.env_util import make_vec_env

    from sb3_pcvf import PCAC

    model = PCAC(
        "MlpPolicy",
        "Pendulum-v1",
        embedding_kwargs=dict(n_probes=4),
        policy_kwargs=dict(net_arch=dict(pi=[8], vf=[16])),
        seed=0,
    )
    callback = TimedEvalCallback(make_vec_env("Pendulum-v1"), 1000, 1, tmp_path / "curve.csv", max_wall_s=0.0)
    model.learn(100_000, callback=callback)
    assert model.num_timesteps < 100_000
    assert int(read_csv(tmp_path / "curve.csv")[-1]["env_steps"]) == model.num_timesteps


def test_wall_limit_stops_an_algorithm_that_ignores_the_callback(tmp_path):
    # ARS's loop ignores the callback's False: without the stop it would train the whole 10M-step budget
    curve = tmp_path / "curve.csv"
    command = [
        sys.executable, "-m", "benchmarks.zoo_train", "--curve", str(curve), "--max-wall", "3", "--algo", "ars",
        "--env", "Pendulum-v1", "-n", "10000000", "--seed", "0", "--eval-freq", "2000", "--eval-episodes", "1",
        "-f", str(tmp_path / "logs"), "--num-threads", "1",
    ]  # fmt: skip
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    last = read_csv(curve)[-1]
    # Stopped one env step after the limit, evaluated there and saved as at a normal end
    assert 3.0 <= float(last["wall_s"]) < 4.0
    (saved,) = (tmp_path / "logs" / "ars").glob("Pendulum-v1_*/Pendulum-v1.zip")
    assert ARS.load(saved).num_timesteps == int(last["env_steps"]) < 10_000_000


def write_fake_run(results: Path, env: str, algo: str, seed: int, steps: list[int], final: float) -> dict:
    rng = np.random.default_rng(seed)
    curve = results / env / algo / f"seed{seed}.csv"
    curve.parent.mkdir(parents=True, exist_ok=True)
    returns = np.linspace(-1500, final, len(steps)) + rng.normal(0, 10, len(steps))
    returns[-1] = final
    with open(curve, "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(CURVE_COLUMNS)
        for index, (step, value) in enumerate(zip(steps, returns)):
            writer.writerow([step, 2.0 * index, round(value, 1), 50.0, 10, round(value - 20, 1), 1.5 * index])
    return dict(env=env, algo=algo, seed=seed, env_steps=steps[-1], wall_s=2.0 * (len(steps) - 1), eval_mean=final,
                eval_std=50.0, eval_episodes=10, date="2026-12-13")  # fmt: skip


def test_first_reaching_and_the_evaluation_before():
    curve = pd.DataFrame(dict(env_steps=[0, 10, 20, 30], eval_mean=[-300.0, -250.0, -190.0, -210.0], cpu_s=[0, 1, 2, 3]))
    assert figures.first_reaching(curve, -200.0).env_steps == 20
    before, first = figures.crossing(curve, -200.0)
    assert (before.env_steps, first.env_steps) == (10, 20)
    # reached at the first evaluation: nothing before it
    before, first = figures.crossing(curve, -400.0)
    assert (before.env_steps, first.env_steps) == (0, 0)
    assert figures.first_reaching(curve, -100.0) is None and figures.crossing(curve, -100.0) is None


def test_report_headline_takes_the_test_seeds_only(tmp_path):
    results = tmp_path / "results"
    rows = []
    for seed in (0, 1, 100, 101, 102):
        # The fake curves rise linearly from -1500 to the final return: -200 is first reached at step 950k of 1M
        rows.append(write_fake_run(results, "Pendulum-v1", "pcac", seed, list(range(0, 1_000_001, 50_000)), -150.0))
        rows.append(write_fake_run(results, "Pendulum-v1", "td3", seed, list(range(0, 20_001, 1000)), -140.0 - seed % 10))
    rows.append(write_fake_run(results, "Pendulum-v1", "pcac-thesis", 0, list(range(0, 1_000_001, 50_000)), -1300.0))
    for key, final in (("pcac", 2500.0), ("cmp_ss_pcac", 900.0)):
        rows.append(write_fake_run(results, "HalfCheetah-v5", key, 100, list(range(0, 3_000_001, 150_000)), final))
    for row in rows:
        append_summary(results / "summary.csv", row)
    for name in ("throughput.json", "critic_step.json"):
        shutil.copy(report.RESULTS / name, results)
    reevaluated = [("Pendulum-v1", 100, -150.0), ("Pendulum-v1", 101, -170.0), ("HalfCheetah-v5", 100, 2400.0)]
    final_rows = [
        dict(env=env, algo="pcac", seed=seed, env_steps=1, episodes=100, eval_seed=1000, eval_mean=mean, eval_std=1.0,
             eval_p10=mean, eval_min=mean, date="2026-12-24")
        for env, seed, mean in reevaluated
    ]  # fmt: skip
    append_rows(results / "final_policies.csv", final_policies.COLUMNS, final_rows)
    text = report.report(results, tmp_path / "RESULTS.md", tmp_path / "none.md")

    speed = text.split("## Training speed")[1].split("\n## ")[0]
    assert "| PCAC / TD3, training rates in CPU time (paired by repeat) |" in speed and "MFLOP" in speed
    headline = text.split("## Pendulum-v1: the defaults on test seeds")[1].split("\n## ")[0]
    pcac = next(line for line in headline.splitlines() if line.startswith("| `pcac` | 100-102"))
    # three test seeds, the target, and the configurations of pcac run on the development seeds (pcac, pcac-thesis)
    assert "**-150.0** +/- 0.0" in pcac and ">= -200, no seed < -400" in pcac and pcac.endswith("| 2 |")
    assert "| -160.0 +/- 14.1 (2 seeds) |" in pcac
    # HalfCheetah: State PCAC's own target and the best key's; one seed re-evaluated says so once
    halfcheetah = text.split("## HalfCheetah-v5: the defaults on test seeds")[1].split("\n## ")[0]
    lines = {line.split(" | ")[0]: line for line in halfcheetah.splitlines() if line.startswith("| `") and "**" in line}
    assert "**2500.0** (1 seed) | - | 2500.0 | 2400.0 (1 seed) | >= 2000; best key >= 3000 |" in lines["| `pcac`"]
    assert "| - | best key >= 3000 |" in lines["| `cmp_ss_pcac`"]
    td3 = next(line for line in headline.splitlines() if line.startswith("| `td3` | 100-102"))
    assert "**-141.0** +/- 1.0" in td3
    # Time to -200 from the test seeds' curves only, as a ratio of medians to TD3's
    cpu, before, line = {}, {}, {}
    for algo in ("pcac", "td3"):
        curves = report.load_curves(results, "Pendulum-v1", algo, [100, 101, 102])
        cpu[algo] = float(np.median([figures.first_reaching(curve, -200.0).cpu_s for curve in curves]))
        # the evaluation before the first at -200 is the one before it in each curve
        before[algo] = float(np.median([figures.crossing(curve, -200.0)[0].cpu_s for curve in curves]))
        assert before[algo] == cpu[algo] - 1.5
        line[algo] = next(line for line in headline.splitlines() if line.startswith(f"| `{algo}` | -200 |"))
        assert "| 3 of 3 |" in line[algo] and f"| {cpu[algo]:.0f} [" in line[algo]
    assert headline.count("| `pcac` | -200 |") == 1 and f"| {cpu['pcac'] / cpu['td3']:.2f} |" in line["pcac"]
    assert line["pcac"].endswith(f"| 50k | {before['pcac']:.0f} ({before['pcac'] / cpu['td3']:.2f}) |")
    assert line["td3"].endswith(f"| 1k | {before['td3']:.0f} ({before['td3'] / cpu['td3']:.2f}) |")
    dev = text.split("thesis settings and baselines, development seeds")[1]
    assert "| `pcac-thesis` | 0 |" in dev and "| `pcac` | 0,1 |" in dev


def test_report_from_fake_csvs(tmp_path):
    results = tmp_path / "results"
    rows = []
    for seed in range(5):
        rows.append(write_fake_run(results, "Pendulum-v1", "td3", seed, list(range(0, 20_001, 1000)), -150.0 - 10 * seed))
        rows.append(write_fake_run(results, "Pendulum-v1", "pcac", seed, list(range(0, 200_001, 10_000)), -400.0 + 20 * seed))
        two_actors = "cmp_ss_pcac-norm_obs-lin_lr_both-actors2-2M"
        rows.append(write_fake_run(results, "Pendulum-v1", two_actors, seed, list(range(0, 2_000_001, 100_000)), -200.0))
    for seed in range(3):
        rows.append(write_fake_run(results, "HalfCheetah-v5", "cmp_pcac", seed, list(range(0, 3_000_001, 150_000)), 3000.0))
        rows.append(write_fake_run(results, "HalfCheetah-v5", "td3", seed, list(range(0, 300_001, 25_000)), 6000.0))
    rows.append(
        write_fake_run(results, "HalfCheetah-v5", "cmp_ss_pcac-norm_obs", 0, list(range(0, 3_000_001, 150_000)), 4500.0)
    )
    # Trained through a task-specific wrapper: best, but never compared with TD3, which trained without it
    wrapped = "cmp_ss_pcac-norm_obs-linear-turnover_penalty"
    rows.append(write_fake_run(results, "HalfCheetah-v5", wrapped, 0, list(range(0, 3_000_001, 150_000)), 9000.0))
    for row in rows:
        append_summary(results / "summary.csv", row)
    embeddings = tmp_path / "RESULTS_embeddings.md"
    embeddings.write_text("## Embeddings\n\nverbatim | text\n")
    output = tmp_path / "RESULTS.md"
    text = report.report(results, output, embeddings)

    assert output.read_text() == text
    ablations = (tmp_path / report.ABLATIONS_PAGE).read_text()
    assert "## Pendulum-v1" in text and "## HalfCheetah-v5" in text and "## Ablation `ablation-actors`" in ablations
    assert f"[{report.ABLATIONS_PAGE}]({report.ABLATIONS_PAGE})" in text and "[RESULTS_embeddings.md]" in text
    text = text + ablations
    assert "-170.0 +/- 15.8" in text  # td3: mean and sample std (ddof=1) over the 5 seeds
    assert "| 200k | 1M (**shorter run**) |" in text  # pcac ran 200k of its 1M
    assert "20k |" in text and "(**shorter run**)" not in text.split("`td3`")[1].split("\n")[0]
    assert "--suite pendulum-pcvf --algos pcac --seeds 0 1 2 3 4 --timesteps 200000" in text
    assert "rl-zoo3 benchmark.md" in text and "thesis" in text
    # TD3 trains 24 s (12 evaluations 2 s apart), cmp_pcac 40 s: compared at 24 s, and at its end
    by_wall = np.mean(
        [curve.eval_mean.iloc[12] for curve in report.load_curves(results, "HalfCheetah-v5", "cmp_pcac", [0, 1, 2])]
    )
    summary = report.load_summary(results)
    halfcheetah_only = report.wall_ratio(results, summary, "HalfCheetah-v5", ("halfcheetah",))
    assert (
        f"best PCVF run of `halfcheetah` by then (`cmp_pcac`, {by_wall:.1f}, 3 seeds: each seed's last evaluation at or before 24 s"
        in halfcheetah_only
    )
    assert f"over TD3 (6000.0, 3 seeds, final evaluations): **{by_wall / 6000:.2f}**" in halfcheetah_only
    assert (
        "(40 s, 1.7x TD3's time), best PCVF run of `halfcheetah` (`cmp_pcac`, 3000.0, 3 seeds) over TD3: **0.50**"
        in halfcheetah_only
    )
    # The headline takes the best of both HalfCheetah sets: the ablation's norm_obs run
    headline, ablations = text.split("## Ablation", 1)
    norm_obs_by_wall = report.load_curves(results, "HalfCheetah-v5", "cmp_ss_pcac-norm_obs", [0])[0].eval_mean.iloc[12]
    both = "best PCVF run of `halfcheetah`, `ablation-halfcheetah`"
    assert f"{both} by then (`cmp_ss_pcac-norm_obs`, {norm_obs_by_wall:.1f}, 1 seed:" in headline
    assert f"{both} (`cmp_ss_pcac-norm_obs`, 4500.0, 1 seed) over TD3: **0.75**" in headline
    assert headline.count("At equal training wall-clock") == 1  # none for Pendulum-v1
    # The HalfCheetah ablation's own runs against the same TD3; the Pendulum ablations get no ratio
    norm_obs = ablations.split("## Ablation `ablation-halfcheetah`")[1]
    assert (
        f"best PCVF run of `ablation-halfcheetah` by then (`cmp_ss_pcac-norm_obs`, {norm_obs_by_wall:.1f}, 1 seed:" in norm_obs
    )
    assert "best PCVF run of `ablation-halfcheetah` (`cmp_ss_pcac-norm_obs`, 4500.0, 1 seed) over TD3: **0.75**" in norm_obs
    assert ablations.count("At equal training wall-clock") == 1
    assert f"`{wrapped}`" in ablations and f"`{wrapped}`" not in norm_obs.split("At equal training wall-clock")[1]
    assert "-220.0 +/- 0.0" in text  # mean over actors of the 2-actor run
    # Last quarter of td3 seed 0: the evaluations at 15k..20k steps
    td3_curve = report.load_curves(results, "Pendulum-v1", "td3", [0])[0]
    assert report.last_quarter_mean(td3_curve) == pytest.approx(td3_curve.eval_mean.iloc[-6:].mean())
    assert "verbatim" not in text  # linked, not appended
    iqm_line = next(line for line in text.splitlines() if line.startswith("| `td3`") and "20k" in line)
    assert "IQM" not in iqm_line and "[" in iqm_line
    for name in ("Pendulum-v1", "HalfCheetah-v5", "ablation-actors"):
        for x in ("env_steps", "wall_s"):
            png = results / "plots" / f"{name}_{x}.png"
            assert png.stat().st_size > 10_000
            assert f"]({os.path.relpath(png, tmp_path)})" in text


def test_crowded_figure_splits_into_family_panels_each_with_the_references(tmp_path, monkeypatch):
    results = tmp_path / "results"
    labels = [spec.name for suite in ("pendulum-thesis", "pendulum-baselines") for spec in SUITES[suite]]
    for algo in labels:
        append_summary(results / "summary.csv", write_fake_run(results, "Pendulum-v1", algo, 0, [0, 1000, 2000], -300.0))
    summary = report.load_summary(results)
    drawn = []
    monkeypatch.setattr(report.plt, "close", drawn.append)
    report.plot(results, summary, "Pendulum-v1", labels, "env_steps", tmp_path / "crowded.png", "crowded")

    panels = [axis for axis in drawn[0].axes if axis.get_visible()]
    assert len(labels) > report.PANEL_CURVES and len(panels) > 1
    shown = []
    for axis in panels:
        names = [line.get_label().split(" (")[0] for line in axis.get_lines()]
        colors = [line.get_color() for line in axis.get_lines()]
        assert len(set(colors)) == len(colors)  # no colour twice in a panel
        assert names[-2:] == list(report.REFERENCE_CURVES)  # TD3 and PPO on every panel
        assert len({report.curve_family("Pendulum-v1", name) for name in names[:-2]}) <= 1
        shown += names[:-2]
    assert sorted(shown) == sorted(set(labels) - set(report.REFERENCE_CURVES))
    # Few curves: one panel, as before
    assert report.plot_panels("Pendulum-v1", ["pcac", "ss_pcac", "ddpg"]) == [("", ["pcac", "ss_pcac", "ddpg"])]


def test_thresholds_are_the_benchmarks_own_or_the_registered_solved_return():
    assert report.thresholds("Pendulum-v1") == (-200.0,)
    assert report.thresholds("HalfCheetah-v5") == (1000.0, 2000.0, 3000.0)
    # gymnasium registers MountainCarContinuous-v0 as solved at 90, Pendulum-v1 at none
    assert report.thresholds("MountainCarContinuous-v0") == (90.0,)
    assert report.thresholds("InvertedPendulum-v5") == (950.0,)


def test_iqm_interval_brackets_the_point():
    iqm, low, high = report.iqm_interval(np.array([-150.0, -160.0, -170.0, -900.0, -155.0]))
    assert low <= iqm <= high and -170.0 <= iqm <= -150.0


def _append_rows(path: Path, worker: int) -> None:
    for index in range(25):
        append_summary(path, dict(env="Pendulum-v1", algo=f"w{worker}", seed=index, env_steps=1, wall_s=1.0,
                                  eval_mean=-1.0, eval_std=0.0, eval_episodes=1, date="2026-12-13"))  # fmt: skip


def test_parallel_runners_keep_each_others_summary_rows(tmp_path):
    import multiprocessing

    path = tmp_path / "summary.csv"
    context = multiprocessing.get_context("spawn")
    workers = [context.Process(target=_append_rows, args=(path, worker)) for worker in range(2)]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join()
    rows = read_csv(path)
    assert sorted((row["algo"], int(row["seed"])) for row in rows) == sorted((f"w{w}", i) for w in range(2) for i in range(25))
