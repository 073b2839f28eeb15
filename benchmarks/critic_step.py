"""
One critic step and one actor step of State PCAC at thesis Table 1 settings on Pendulum-v1 (actor
3-64-1, critic [512, 512, 512] over [state, fingerprint of 512 probe states], batch 32, Adam), timed
as ``PCAC._train_critic`` and ``PCAC._train_actor`` run them, on one torch thread, after warm-up:
medians over ``--repeats`` blocks of 10 steps, of wall-clock time and of the process's CPU time
(which leaves out the time other processes hold the core).

The replay buffer is first filled with ``--episodes`` exploration episodes (rollouts only), so that a
batch of 32 rows holds about as many distinct policies as during training. The previous
implementation (the package files of this speed-up as committed at ``--baseline``, loaded from git
into temporary modules) runs on the same model and buffer, alternating with the current one block by
block; speeds are compared as the median of the per-repeat ratios. With ``--compile``, a copy of the
current implementation whose critic and embedding forwards are compiled by ``torch.compile`` (backward
included, through AOTAutograd) runs alongside in the same way.

The critic step's FLOP count is analytic: the fingerprint of the batch's distinct policies at the
probes (one matrix product per layer and policy) and the critic MLP (the embedding layer on the distinct
policies, the other layers on the 32 rows), forward, times 3 for forward + backward.

Writes ``benchmarks/results/critic_step.json`` and prints it::

    python -m benchmarks.critic_step --repeats 15
"""

import argparse
import copy
import datetime
import inspect
import json
import os
import platform
import subprocess
import sys
import time
import types
from pathlib import Path
from typing import Any, Callable, Optional

import gymnasium
import numpy as np
import stable_baselines3
import torch as th
import torch.nn.functional as F

from benchmarks.thesis_settings import THESIS_PCAC_OPTIONS
from sb3_pcvf import PCAC
from sb3_pcvf.common.policies import PCVFPolicy

RESULTS = Path(__file__).parent / "results" / "critic_step.json"
ENV_ID = "Pendulum-v1"
EPISODE_LENGTH = 200
# The package modules a critic step runs through that the speed-up changed or that import them, in import
# order (each imports only earlier ones of the list)
CHANGED_MODULES = (
    "sb3_pcvf.common.functional_policy",
    "sb3_pcvf.embeddings.base",
    "sb3_pcvf.embeddings.fingerprint",
    "sb3_pcvf.embeddings.flat",
    "sb3_pcvf.embeddings.neuron",
    "sb3_pcvf.embeddings",
    "sb3_pcvf.common.critics",
    "sb3_pcvf.common.policies",
)


def load_modules_at(revision: str, names: tuple[str, ...]) -> Optional[dict[str, types.ModuleType]]:
    """
    Load the given package modules as they are at a git revision, into new module objects that
    import each other (and the current versions of every other module).

    :param revision: Git revision
    :param names: Module names, in import order
    :return: Name -> module, or None if git or the revision is unavailable
    """
    root = Path(__file__).resolve().parent.parent
    loaded: dict[str, types.ModuleType] = {}
    current = {name: sys.modules[name] for name in names if name in sys.modules}
    try:
        for name in names:
            path = name.replace(".", "/") + ("/__init__.py" if (root / name.replace(".", "/")).is_dir() else ".py")
            source = subprocess.run(
                ["git", "show", f"{revision}:{path}"], cwd=root, capture_output=True, text=True, check=True
            ).stdout
            module = types.ModuleType(name)
            module.__file__ = f"{revision}:{path}"
            # Visible under its own name while the later modules of the list import it
            sys.modules[name] = module
            exec(compile(source, module.__file__, "exec"), module.__dict__)
            loaded[name] = module
    except (OSError, subprocess.CalledProcessError):
        return None
    finally:
        sys.modules.update(current)
    return loaded


def git_commit(revision: str) -> str:
    """
    :param revision: Git revision
    :return: Its commit hash
    """
    root = Path(__file__).resolve().parent.parent
    return subprocess.run(["git", "rev-parse", revision], cwd=root, capture_output=True, text=True, check=True).stdout.strip()


def cpu_model() -> str:
    """:return: The CPU's model name (from ``/proc/cpuinfo`` where there is one)"""
    try:
        with open("/proc/cpuinfo") as file:
            for line in file:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def make_model(episodes: int, seed: int) -> PCAC:
    """
    :param episodes: Exploration episodes stored before timing (rollouts only)
    :param seed: Seed
    :return: State PCAC at Table 1 settings with a filled replay buffer
    """
    model = PCAC("MlpPolicy", ENV_ID, critic_steps=0, actor_steps=0, **THESIS_PCAC_OPTIONS, seed=seed)
    model.learn(episodes * EPISODE_LENGTH)
    model.critic_steps, model.actor_steps = 10, 10
    return model


def baseline_policy(model: PCAC, modules: dict[str, types.ModuleType]) -> PCVFPolicy:
    """
    :param model: The model
    :param modules: The previous implementation's modules
    :return: The previous implementation's policy, with the weights of the model's
    """
    policy_class = modules["sb3_pcvf.common.policies"].PCVFPolicy
    # Only the options the previous implementation knows (those added since keep their defaults)
    accepted = inspect.signature(policy_class).parameters
    kwargs = {key: value for key, value in model.policy._get_constructor_parameters().items() if key in accepted}
    policy = policy_class(**kwargs)
    missing, _ = policy.load_state_dict(model.policy.state_dict(), strict=False)
    assert not missing, f"the previous implementation's policy has weights the current one lacks: {missing}"
    return policy.to(model.device)


def compiled_policy(model: PCAC) -> PCVFPolicy:
    """
    :param model: The model
    :return: A copy of its policy (weights and optimizer states) whose critic and embedding forwards are
        compiled by ``torch.compile``, with shapes dynamic in the number of distinct policies of a batch
    """
    policy = copy.deepcopy(model.policy)
    critic = policy.critic
    critic.forward = th.compile(critic.forward, dynamic=True)
    critic.embedding.forward = th.compile(critic.embedding.forward, dynamic=True)
    return policy


def time_phase(run: Callable[[], None], steps: int) -> tuple[float, float]:
    """
    :param run: One training phase
    :param steps: Gradient steps it makes
    :return: Milliseconds per gradient step, of wall-clock time and of this process's CPU time
    """
    wall, cpu = time.perf_counter(), time.process_time()
    run()
    return 1e3 * (time.perf_counter() - wall) / steps, 1e3 * (time.process_time() - cpu) / steps


def critic_step_flops(model: PCAC, n_policies: float) -> float:
    """
    :param model: The model
    :param n_policies: Distinct policies in a batch (mean)
    :return: Floating point operations of one critic step, forward + backward (3x forward)
    """
    sizes = model.functional_policy.layer_sizes
    n_probes = model.policy.critic.embedding.probes.shape[0]
    fingerprint = sum(2 * n_in * n_out for n_in, n_out in zip(sizes[:-1], sizes[1:])) * n_probes * n_policies
    widths = model.policy.net_arch["vf"]
    embedding_layer = 2 * model.policy.critic.embedding.embedding_size * widths[0] * n_policies
    rows = (
        2
        * model.batch_size
        * (model.functional_policy.obs_dim * widths[0] + sum(a * b for a, b in zip(widths[:-1], widths[1:])) + widths[-1])
    )
    return 3 * (fingerprint + embedding_layer + rows)


def critic_step_pieces(model: PCAC, steps: int) -> dict[str, float]:
    """
    :param model: The model
    :param steps: Critic steps timed
    :return: Median milliseconds of each piece of a critic step, as ``PCAC._train_critic`` runs them
    """
    critic = model.policy.critic
    times: dict[str, list[float]] = {}
    for _ in range(steps):
        clock = [time.perf_counter()]
        batch = model.replay_buffer.sample(model.batch_size)
        clock.append(time.perf_counter())
        embeddings = critic.embed(batch.policy_params)
        clock.append(time.perf_counter())
        values = critic(embeddings, embedding_index=batch.policy_index, **model._critic_inputs(batch.data))
        loss = F.mse_loss(values, model._critic_targets(batch))
        clock.append(time.perf_counter())
        critic.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        clock.append(time.perf_counter())
        critic.optimizer.step()
        clock.append(time.perf_counter())
        loss.item()
        clock.append(time.perf_counter())
        names = ("sample", "embedding_forward", "critic_forward_loss", "backward", "adam_step", "item")
        for name, start, end in zip(names, clock[:-1], clock[1:]):
            times.setdefault(name, []).append(1e3 * (end - start))
    return {name: float(np.median(values)) for name, values in times.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=15, help="timed blocks of each implementation")
    parser.add_argument("--episodes", type=int, default=100, help="exploration episodes stored before timing")
    parser.add_argument("--warmup", type=int, default=5, help="untimed training phases of each implementation")
    parser.add_argument("--baseline", default="HEAD", help="git revision of the previous implementation")
    parser.add_argument("--no-baseline", action="store_true", help="time the current implementation only")
    parser.add_argument("--compile", action="store_true", help="also time the current implementation compiled")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()
    th.set_num_threads(1)

    model = make_model(args.episodes, args.seed)
    policies = {"current": model.policy}
    modules = None if args.no_baseline else load_modules_at(args.baseline, CHANGED_MODULES)
    if modules is not None:
        policies["baseline"] = baseline_policy(model, modules)
    elif not args.no_baseline:
        print(f"git revision {args.baseline} unavailable: timing the current implementation only")
    if args.compile:
        policies["compiled"] = compiled_policy(model)

    def phase(name: str, kind: str) -> Callable[[], None]:
        def run() -> None:
            model.policy = policies[name]
            model.policy.set_training_mode(True)
            (model._train_critic if kind == "critic" else model._train_actor)()

        return run

    for name in policies:
        for _ in range(args.warmup):
            phase(name, "critic")()
            phase(name, "actor")()
    clocks = ("wall", "cpu")
    times = {name: {f"{kind}_{clock}": [] for kind in ("critic", "actor") for clock in clocks} for name in policies}
    for repeat in range(args.repeats):
        # Alternate which implementation goes first
        order = list(policies) if repeat % 2 == 0 else list(policies)[::-1]
        for name in order:
            for kind, steps in (("critic", model.critic_steps), ("actor", model.actor_steps)):
                for clock, value in zip(clocks, time_phase(phase(name, kind), steps)):
                    times[name][f"{kind}_{clock}"].append(value)
    pieces = {}
    for name in policies:
        model.policy = policies[name]
        pieces[name] = critic_step_pieces(model, 10 * args.repeats)
    model.policy = policies["current"]

    n_policies = float(np.mean([len(model.replay_buffer.sample(model.batch_size).policy_params) for _ in range(1000)]))
    flops = critic_step_flops(model, n_policies)
    # Flags (store_true) appear only when set
    options = [
        f"--{key.replace('_', '-')}" + ("" if value is True else f" {value}")
        for key, value in vars(args).items()
        if key != "output" and value is not False
    ]
    results: dict[str, Any] = {
        "command": " ".join(["python -m benchmarks.critic_step", *options]),
        "date": datetime.date.today().isoformat(),
        "versions": {
            "python": platform.python_version(),
            "torch": th.__version__,
            "numpy": np.__version__,
            "stable_baselines3": stable_baselines3.__version__,
            "gymnasium": gymnasium.__version__,
        },
        "machine": {"cpu": cpu_model(), "cpus": os.cpu_count(), "torch_threads": th.get_num_threads()},
        "baseline_commit": None if modules is None else git_commit(args.baseline),
        "env": ENV_ID,
        "buffer_policies": model.replay_buffer.n_policies,
        "distinct_policies_per_batch": n_policies,
        "critic_step_mflop": flops / 1e6,
    }
    for name in policies:
        results[name] = {f"{key}_ms": float(np.median(values)) for key, values in times[name].items()}
        for clock in clocks:
            results[name][f"critic_{clock}_gflop_per_s"] = flops / results[name][f"critic_{clock}_ms"] / 1e6
        results[name]["critic_step_pieces_ms"] = pieces[name]
    # Per repeat, the implementations ran back to back: the medians of those ratios
    for slower, faster, name in (
        ("baseline", "current", "speedup_over_baseline"),
        ("current", "compiled", "compiled_speedup"),
    ):
        if slower in policies and faster in policies:
            ratios = {key: np.array(times[slower][key]) / np.array(times[faster][key]) for key in times["current"]}
            results[name] = {key: float(np.median(values)) for key, values in ratios.items()}
    results["raw_ms"] = times
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps({key: value for key, value in results.items() if key != "raw_ms"}, indent=2))


if __name__ == "__main__":
    main()
