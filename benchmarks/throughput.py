"""
Throughput of State PCAC (thesis Table 1 settings) against SB3's TD3 (rl-zoo3 hyperparameters) on
Pendulum-v1, measured side by side in one run, each measurement in a fresh process, alternating.

Reports, as medians over ``--repeats``:

- env steps per second while training (TD3 after its ``learning_starts``; PCAC after a warm-up), and
  TD3's rate over the zoo's whole 20k-step budget, whose first 10k steps do not train; the training
  rates also per second of the process's CPU time (``cpu_``), which leave out the time other
  processes hold the core: on a shared machine the wall-clock rates, and their ratio, move with its load;
- the time split of a PCAC episode (rollout / critic steps / actor steps) and the same pieces timed
  alone (rollout without gradient steps, critic steps alone, actor steps alone);
- replay-buffer bytes per transition once the 200k buffer is full, against the ideal (row fields plus
  the policy's parameters divided by the episode length) and against storing the policy in every row.

Writes ``benchmarks/results/throughput.json`` and prints it::

    python -m benchmarks.throughput --repeats 3
"""

import argparse
import datetime
import json
import multiprocessing
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.thesis_settings import THESIS_PCAC_OPTIONS

RESULTS = Path(__file__).parent / "results" / "throughput.json"
ENV_ID = "Pendulum-v1"
EPISODE_LENGTH = 200


def _td3_zoo_hyperparams() -> dict[str, Any]:
    import rl_zoo3
    import yaml

    with open(Path(rl_zoo3.__file__).parent / "hyperparams" / "td3.yml") as file:
        return dict(yaml.safe_load(file)[ENV_ID])


def measure_td3(train_steps: int, threads: int, seed: int) -> dict[str, float]:
    """
    :param train_steps: Env steps timed after ``learning_starts``
    :param threads: Torch threads
    :param seed: Seed
    :return: Env steps per second while training (after ``learning_starts``), of wall-clock and of CPU
        time, and over the zoo's whole budget (``n_timesteps``, warm-up included) computed from the two
        measured phases
    """
    import torch as th
    from stable_baselines3 import TD3
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.noise import NormalActionNoise

    th.set_num_threads(threads)
    hyperparams = _td3_zoo_hyperparams()
    learning_starts = hyperparams["learning_starts"]

    class StartClock(BaseCallback):
        start = 0.0
        cpu_start = 0.0

        def _on_step(self) -> bool:
            if self.num_timesteps == learning_starts:
                StartClock.start, StartClock.cpu_start = time.perf_counter(), time.process_time()
            return True

    model = TD3(
        "MlpPolicy",
        ENV_ID,
        gamma=hyperparams["gamma"],
        buffer_size=hyperparams["buffer_size"],
        learning_starts=learning_starts,
        gradient_steps=hyperparams["gradient_steps"],
        train_freq=hyperparams["train_freq"],
        learning_rate=float(hyperparams["learning_rate"]),
        policy_kwargs=eval(hyperparams["policy_kwargs"]),
        action_noise=NormalActionNoise(np.zeros(1), hyperparams["noise_std"] * np.ones(1)),
        seed=seed,
    )
    start = time.perf_counter()
    model.learn(learning_starts + train_steps, callback=StartClock())
    warm_up = StartClock.start - start
    steps_per_s = train_steps / (time.perf_counter() - StartClock.start)
    cpu_steps_per_s = train_steps / (time.process_time() - StartClock.cpu_start)
    budget = hyperparams["n_timesteps"]
    return {
        "steps_per_s": steps_per_s,
        "cpu_steps_per_s": cpu_steps_per_s,
        "zoo_budget_steps_per_s": budget / (warm_up + (budget - learning_starts) / steps_per_s),
    }


def measure_pcac(timed_steps: int, threads: int, seed: int) -> dict[str, float]:
    """
    :param timed_steps: Env steps timed after a warm-up of 10 episodes
    :param threads: Torch threads
    :param seed: Seed
    :return: Training env steps per second (of wall-clock and of CPU time), and milliseconds per
        episode of every piece, in the training loop and alone
    """
    import torch as th

    from sb3_pcvf import PCAC

    th.set_num_threads(threads)
    model = PCAC("MlpPolicy", ENV_ID, **THESIS_PCAC_OPTIONS, seed=seed)
    model.learn(10 * EPISODE_LENGTH)
    spent = {"critic": 0.0, "actor": 0.0}

    def timed(name: str, method):
        def run() -> None:
            start = time.perf_counter()
            method()
            spent[name] += time.perf_counter() - start

        return run

    train_critic, train_actor = model._train_critic, model._train_actor
    model._train_critic, model._train_actor = timed("critic", train_critic), timed("actor", train_actor)
    start, cpu_start = time.perf_counter(), time.process_time()
    model.learn(timed_steps, reset_num_timesteps=False)
    total, cpu_total = time.perf_counter() - start, time.process_time() - cpu_start
    episodes = timed_steps / EPISODE_LENGTH
    in_loop = {
        "episode_ms": 1e3 * total / episodes,
        "critic_ms": 1e3 * spent["critic"] / episodes,
        "actor_ms": 1e3 * spent["actor"] / episodes,
    }
    in_loop["rollout_ms"] = in_loop["episode_ms"] - in_loop["critic_ms"] - in_loop["actor_ms"]

    # The same pieces alone: the env loop without gradient steps, then critic and actor steps only
    model._train_critic, model._train_actor = lambda: None, lambda: None
    start = time.perf_counter()
    model.learn(timed_steps // 4, reset_num_timesteps=False)
    rollout_alone = 1e3 * (time.perf_counter() - start) / (timed_steps // 4 / EPISODE_LENGTH)
    alone = {"rollout_ms": rollout_alone}
    for name, method in (("critic_ms", train_critic), ("actor_ms", train_actor)):
        start = time.perf_counter()
        for _ in range(20):
            method()
        alone[name] = 1e3 * (time.perf_counter() - start) / 20
    return {
        "steps_per_s": timed_steps / total,
        "cpu_steps_per_s": timed_steps / cpu_total,
        **{f"loop_{key}": value for key, value in in_loop.items()},
        **{f"alone_{key}": value for key, value in alone.items()},
    }


def measure_buffer(threads: int, seed: int) -> dict[str, float]:
    """
    Fill the Table 1 buffer (200k rows) past wrap-around with rollouts only (no gradient steps: the
    layout does not depend on learning).

    :param threads: Torch threads
    :param seed: Seed
    :return: Bytes per transition held, ideal and with the policy stored in every row
    """
    import torch as th

    from sb3_pcvf import PCAC

    th.set_num_threads(threads)
    model = PCAC("MlpPolicy", ENV_ID, critic_steps=0, actor_steps=0, **THESIS_PCAC_OPTIONS, seed=seed)
    model.learn(int(1.25 * model.buffer_size))
    buffer = model.replay_buffer
    row_bytes = sum(array.itemsize * int(np.prod(array.shape[1:])) for array in buffer.data.values())
    row_bytes += buffer.policy_ids.itemsize
    policy_bytes = model.functional_policy.n_params * 4
    return {
        "rows": buffer.size(),
        "policies": buffer.n_policies,
        "bytes_per_transition": buffer.nbytes / buffer.size(),
        "ideal_bytes_per_transition": row_bytes + policy_bytes / EPISODE_LENGTH,
        "policy_per_row_bytes_per_transition": row_bytes + policy_bytes,
    }


def in_fresh_process(function, *args):
    """Run ``function(*args)`` in a new interpreter, so process-wide settings do not leak between runs."""
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        return pool.apply(function, args)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=1, help="torch threads of both algorithms")
    parser.add_argument("--pcac-steps", type=int, default=20_000, help="timed PCAC env steps per repeat")
    parser.add_argument("--td3-steps", type=int, default=2_000, help="timed TD3 training env steps per repeat")
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()

    runs: dict[str, list[dict[str, float]]] = {"td3": [], "pcac": []}
    for repeat in range(args.repeats):
        runs["td3"].append(in_fresh_process(measure_td3, args.td3_steps, args.threads, repeat))
        runs["pcac"].append(in_fresh_process(measure_pcac, args.pcac_steps, args.threads, repeat))
        print(
            f"repeat {repeat}: TD3 {runs['td3'][-1]['steps_per_s']:.0f} steps/s, PCAC {runs['pcac'][-1]['steps_per_s']:.0f} steps/s"
        )
    buffer = in_fresh_process(measure_buffer, args.threads, 0)

    def median(name: str, key: str) -> float:
        return float(np.median([run[key] for run in runs[name]]))

    pcac = {key: median("pcac", key) for key in runs["pcac"][0] if key != "cpu_steps_per_s"}
    loop_ms = pcac["loop_episode_ms"]
    alone_ms = pcac["alone_rollout_ms"] + pcac["alone_critic_ms"] + pcac["alone_actor_ms"]
    paired = [p["steps_per_s"] / t["steps_per_s"] for p, t in zip(runs["pcac"], runs["td3"])]
    paired_cpu = [p["cpu_steps_per_s"] / t["cpu_steps_per_s"] for p, t in zip(runs["pcac"], runs["td3"])]
    results = {
        "command": "python -m benchmarks.throughput "
        + " ".join(f"--{key.replace('_', '-')} {value}" for key, value in vars(args).items() if key != "output"),
        "date": datetime.date.today().isoformat(),
        "machine": {"cpus": os.cpu_count(), "processor": platform.processor(), "python": platform.python_version()},
        "env": ENV_ID,
        "seeds": list(range(args.repeats)),
        "td3_steps_per_s": median("td3", "steps_per_s"),
        "td3_zoo_budget_steps_per_s": median("td3", "zoo_budget_steps_per_s"),
        "pcac_steps_per_s": pcac["steps_per_s"],
        "speed_ratio_pcac_over_td3": float(np.median(paired)),
        "td3_cpu_steps_per_s": median("td3", "cpu_steps_per_s"),
        "pcac_cpu_steps_per_s": median("pcac", "cpu_steps_per_s"),
        "speed_ratio_pcac_over_td3_cpu": float(np.median(paired_cpu)),
        "speed_ratio_target": 45.0,
        "pcac_cpu_steps_per_s_target": 2500.0,
        "speed_ratio_pcac_over_td3_zoo_budget": pcac["steps_per_s"] / median("td3", "zoo_budget_steps_per_s"),
        "pcac_episode_ms": {key: value for key, value in pcac.items() if key != "steps_per_s"},
        "episode_over_pieces_alone": loop_ms / alone_ms,
        "episode_over_pieces_target": 1.25,
        "buffer": buffer,
        "buffer_over_ideal": buffer["bytes_per_transition"] / buffer["ideal_bytes_per_transition"],
        "buffer_over_ideal_target": 1.2,
        "buffer_saving_over_policy_per_row": buffer["policy_per_row_bytes_per_transition"] / buffer["bytes_per_transition"],
        "raw": runs,
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps({key: value for key, value in results.items() if key != "raw"}, indent=2))


if __name__ == "__main__":
    main()
