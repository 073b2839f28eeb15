"""
The speed and option tables (Markdown) from the committed results of ``benchmarks.throughput``,
``benchmarks.critic_step``, ``benchmarks.functional_forward`` and ``benchmarks.pcac_options``, each
target beside its figure as the benchmark recorded it. :mod:`benchmarks.report` puts the speed tables
in ``benchmarks/RESULTS.md``; this prints them all::

    python -m benchmarks.core_tables
"""

import csv
import json
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"


def throughput_table(results: dict) -> str:
    """
    :param results: Contents of ``throughput.json``
    :return: The Markdown table with its provenance line
    """
    episode, buffer = results["pcac_episode_ms"], results["buffer"]
    seeds = ", ".join(map(str, results["seeds"]))
    rows = [
        (
            "TD3 (zoo Pendulum-v1 hyperparameters) env steps/s while training (CPU time)",
            f"{results['td3_cpu_steps_per_s']:.1f}",
            "",
        ),
        (
            "TD3 env steps/s over the zoo's 20k budget (its first 10k steps do not train)",
            f"{results['td3_zoo_budget_steps_per_s']:.1f}",
            "",
        ),
        (
            "State PCAC (Table 1) env steps/s while training (CPU time)",
            f"{results['pcac_cpu_steps_per_s']:.0f}",
            f">= {results['pcac_cpu_steps_per_s_target']:,.0f}",
        ),
        (
            "PCAC / TD3, training rates in CPU time (paired by repeat)",
            f"{results['speed_ratio_pcac_over_td3_cpu']:.1f}x",
            f">= {results['speed_ratio_target']:.0f}x",
        ),
        ("PCAC / TD3 over TD3's whole zoo budget", f"{results['speed_ratio_pcac_over_td3_zoo_budget']:.1f}x", ""),
        (
            "PCAC episode in the loop: rollout / critic steps / actor steps (ms)",
            f"{episode['loop_rollout_ms']:.0f} / {episode['loop_critic_ms']:.0f} / {episode['loop_actor_ms']:.0f}",
            "",
        ),
        (
            "the same pieces timed alone (ms)",
            f"{episode['alone_rollout_ms']:.0f} / {episode['alone_critic_ms']:.0f} / {episode['alone_actor_ms']:.0f}",
            "",
        ),
        (
            "episode / sum of the pieces alone",
            f"{results['episode_over_pieces_alone']:.2f}",
            f"<= {results['episode_over_pieces_target']:.2f}",
        ),
        (
            f"buffer bytes per transition, full 200k buffer ({buffer['policies']} policies)",
            f"{buffer['bytes_per_transition']:.1f} (ideal {buffer['ideal_bytes_per_transition']:.1f}: {results['buffer_over_ideal']:.2f}x)",
            f"<= {results['buffer_over_ideal_target']:.1f}x ideal",
        ),
        (
            "the same with the policy stored in every row",
            f"{buffer['policy_per_row_bytes_per_transition']:.0f} ({results['buffer_saving_over_policy_per_row']:.0f}x more)",
            "",
        ),
    ]
    lines = [
        f"`{results['command']}`, {results['date']}, seeds {seeds}, medians over the repeats:",
        "",
        "| figure | measured | target |",
        "|---|---|---|",
        *[f"| {name} | {value} | {target} |" for name, value, target in rows],
    ]
    return "\n".join(lines)


def critic_step_line(results: dict) -> str:
    """
    :param results: Contents of ``critic_step.json``
    :return: One Markdown paragraph: the critic step's time against its FLOP count, and its pieces
    """
    current = results["current"]
    pieces = ", ".join(f"{name.replace('_', ' ')} {ms:.1f}" for name, ms in current["critic_step_pieces_ms"].items())
    return (
        f"`{results['command']}`, {results['date']}, torch threads: {results['machine']['torch_threads']}; "
        f"a State PCAC critic step at thesis Table 1 ({results['distinct_policies_per_batch']:.1f} distinct policies "
        f"per batch of 32 on average) computes {results['critic_step_mflop']:.0f} MFLOP (forward and backward, "
        f"counted analytically) in {current['critic_cpu_ms']:.1f} ms of CPU time, "
        f"{current['critic_cpu_gflop_per_s']:.1f} GFLOP/s ({current['critic_wall_ms']:.1f} ms of wall-clock on a "
        f"shared machine); the actor step takes {current['actor_cpu_ms']:.1f} ms. "
        f"The critic step's pieces (wall-clock ms): {pieces}. "
        f"Against the implementation before the speed-up: {results['speedup_over_baseline']['critic_cpu']:.2f}x faster "
        f"in CPU time."
    )


def speed_tables(results: Path) -> str:
    """
    :param results: Results folder holding ``throughput.json`` and ``critic_step.json``
    :return: The throughput table and the critic step's paragraph, of those files that exist ("" if neither)
    """
    parts = []
    if (results / "throughput.json").exists():
        parts.append(throughput_table(json.loads((results / "throughput.json").read_text())))
    if (results / "critic_step.json").exists():
        parts.append(critic_step_line(json.loads((results / "critic_step.json").read_text())))
    return "\n\n".join(parts)


def functional_forward_line(results: dict) -> str:
    """
    :param results: Contents of ``functional_forward.json``
    :return: One Markdown paragraph
    """
    pendulum, cheetah = results["pendulum_32x512"], results["halfcheetah_32x200"]
    return (
        f"`{results['command']}`, {results['date']}: a batched fingerprint forward + backward takes "
        f"{pendulum['batched_matmul_forward_backward_ms']:.1f} ms with `FunctionalPolicy.forward` and "
        f"{pendulum['vmap_functional_call_forward_backward_ms']:.1f} ms with `torch.func.vmap(functional_call)` "
        f"for 32 Pendulum policies at 512 probes ({pendulum['vmap_over_batched_forward_backward']:.1f}x), "
        f"{cheetah['batched_matmul_forward_backward_ms']:.1f} ms against {cheetah['vmap_functional_call_forward_backward_ms']:.1f} ms "
        f"for 32 HalfCheetah policies 17-128-128-6 at 200 probes ({cheetah['vmap_over_batched_forward_backward']:.1f}x)."
    )


def options_table(rows: list[dict]) -> str:
    """
    :param rows: Rows of ``pcac_options.csv``
    :return: Evaluation return per variant and budget, mean +/- sample std over seeds
    """
    lines = ["| variant | env steps | seeds | evaluation return (10 episodes each) | date |", "|---|---|---|---|---|"]
    for variant, steps in sorted({(row["variant"], int(row["env_steps"])) for row in rows}, key=lambda key: (key[1], key[0])):
        runs = [row for row in rows if row["variant"] == variant and int(row["env_steps"]) == steps]
        returns = np.array([float(row["eval_mean"]) for row in runs])
        seeds = ", ".join(sorted(row["seed"] for row in runs))
        dates = ", ".join(sorted({row["date"] for row in runs}))
        spread = f" +/- {returns.std(ddof=1):.0f}" if len(returns) > 1 else " (one seed)"
        lines.append(f"| {variant} | {steps} | {seeds} | {returns.mean():.0f}{spread} | {dates} |")
    return "\n".join(lines)


def main() -> None:
    print(speed_tables(RESULTS))
    print()
    print(functional_forward_line(json.loads((RESULTS / "functional_forward.json").read_text())))
    print()
    with open(RESULTS / "pcac_options.csv") as file:
        print(options_table(list(csv.DictReader(file))))


if __name__ == "__main__":
    main()
