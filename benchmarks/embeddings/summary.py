"""
Markdown tables of the embedding studies' CSVs (the numbers quoted in ``benchmarks/RESULTS_embeddings.md``)::

    python -m benchmarks.embeddings.summary
"""

import argparse
from pathlib import Path

import pandas as pd

RESULTS_DIR = Path(__file__).parents[1] / "results" / "embeddings"


def _mean_std(values: pd.Series, digits: int = 4) -> str:
    return f"{values.mean():.{digits}f} ± {values.std(ddof=0):.{digits}f}"


def reconstruction_table(path: Path) -> str:
    """
    :param path: ``reconstruction.csv``
    :return: Per dataset, embedding and split: loss with true and with mean embeddings (mean ± std
        over runs), their ratio, and in how many runs the true embedding is better
    """
    frame = pd.read_csv(path)
    frame["ratio"] = frame["mean_embedding_loss"] / frame["final_loss"]
    lines = [
        "| dataset | embedding | split | runs | loss, true embedding | loss, mean embedding | mean / true | runs true < mean |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (dataset, embedding, split), group in frame.groupby(["dataset", "embedding", "split"], sort=False):
        better = int((group["final_loss"] < group["mean_embedding_loss"]).sum())
        lines.append(
            f"| {dataset} | {embedding} | {split} | {len(group)} | {_mean_std(group['final_loss'])} | "
            f"{_mean_std(group['mean_embedding_loss'])} | {group['ratio'].mean():.2f} | {better}/{len(group)} |"
        )
    return "\n".join(lines)


def probes_table(path: Path) -> str:
    """
    :param path: ``probes.csv``
    :return: One line per run, then per config and budget the mean return over seeds
    """
    frame = pd.read_csv(path)
    lines = [
        "| config | seed | env steps | eval return | near circle before | near circle after | reachable after | mean shift | wall s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for row in frame.sort_values(["env_steps", "config", "seed"]).itertuples():
        lines.append(
            f"| {row.config} | {row.seed} | {row.env_steps} | {row.eval_mean:.1f} ± {row.eval_std:.1f} | "
            f"{row.frac_circle_before:.3f} | {row.frac_circle_after:.3f} | {row.frac_reachable_after:.3f} | "
            f"{row.mean_shift:.3f} | {'-' if pd.isna(row.wall_s) else f'{row.wall_s:.0f}'} |"
        )
    lines += ["", "| config | env steps | seeds | mean eval return over seeds (± std) |", "|---|---|---|---|"]
    for (config, steps), group in frame.groupby(["config", "env_steps"]):
        lines.append(f"| {config} | {steps} | {len(group)} | {_mean_std(group['eval_mean'], 1)} |")
    return "\n".join(lines)


def zero_shot_table(path: Path) -> str:
    """
    :param path: ``zero_shot.csv``
    :return: Per critic seed: best buffer policy, trained actor, and zero-shot policies by ascent steps
    """
    frame = pd.read_csv(path)
    lines = ["| critic seed | policy | ascent steps | inits | eval return | critic value |", "|---|---|---|---|---|---|"]
    for seed, mine in frame.groupby("seed"):
        for name in ("best_buffer", "actor"):
            row = mine[mine["policy"] == name].iloc[0]
            lines.append(f"| {seed} | {name} | - | - | {row.eval_mean:.1f} ± {row.eval_std:.1f} | {row.critic_value:.1f} |")
        zero = mine[mine["policy"] == "zero_shot"]
        for steps, group in zero.groupby("ascent_steps"):
            lines.append(
                f"| {seed} | zero_shot | {steps} | {len(group)} | {_mean_std(group['eval_mean'], 1)} "
                f"(best {group['eval_mean'].max():.1f}) | {_mean_std(group['critic_value'], 1)} |"
            )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results-dir", type=Path, default=RESULTS_DIR)
    args = parser.parse_args()
    for title, name, table in (
        ("Action reconstruction", "reconstruction.csv", reconstruction_table),
        ("Probe states", "probes.csv", probes_table),
        ("Zero-shot improvement", "zero_shot.csv", zero_shot_table),
    ):
        path = args.results_dir / name
        if path.exists():
            print(f"### {title}\n\n{table(path)}\n")


if __name__ == "__main__":
    main()
