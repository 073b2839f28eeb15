"""
Action reconstruction and embedding information advantage (thesis 4.2, Figure 7, A.2.2 Tables 2-4).

A decoder ``(state, embedding) -> action`` is trained jointly with a policy embedding (``linear``,
``fingerprint`` or ``neuron``) on a policy dataset (:mod:`benchmarks.embeddings.datasets`), at the
thesis's matched embedding sizes (128 Pendulum, 132 HalfCheetah, 130 random networks) with the
decoder widths, learning rates and batch sizes of Tables 2-4. The train / validation split is by
policy (20 % of the policies held out, split seed 0, the same for every run).

After training, the loss on every row of each split is computed twice: with the true embeddings
(``final_loss``) and with the mean embedding over all the dataset's policies (``mean_embedding_loss``);
their gap is the embedding information advantage. One CSV row per (embedding, dataset, run, split)
goes to ``reconstruction.csv`` and the loss curves to ``reconstruction_curves.csv`` as each run
finishes; finished runs are skipped, so the script resumes::

    python -m benchmarks.embeddings.reconstruction --runs 0 1 2 3 4 --steps 2000
"""

import argparse
import csv
import datetime
import time
from pathlib import Path
from typing import Any

import numpy as np
import torch as th
import torch.nn.functional as F

from benchmarks.embeddings.datasets import DATA_DIR, DATASETS, PolicyDataset, load_dataset, split_by_policy
from benchmarks.results_csv import append_rows, finished_keys
from sb3_pcvf.common.critics import make_mlp
from sb3_pcvf.embeddings import PolicyEmbedding, make_embedding

RESULTS_DIR = Path(__file__).parents[1] / "results" / "embeddings"
EMBEDDINGS = ("linear", "fingerprint", "neuron")
EMBEDDING_SIZES = {"pendulum": 128, "halfcheetah": 132, "random": 130}
# (dataset, embedding): decoder hidden layers, learning rate, batch size (thesis Tables 2-4)
HYPERPARAMS: dict[tuple[str, str], tuple[list[int], float, int]] = {
    ("halfcheetah", "linear"): ([66, 66], 1e-3, 64),
    ("halfcheetah", "neuron"): ([132, 132], 1e-3, 128),
    ("halfcheetah", "fingerprint"): ([66, 66], 1e-3, 64),
    ("pendulum", "linear"): ([128, 128, 128], 1e-3, 64),
    ("pendulum", "neuron"): ([128, 128, 128], 1e-3, 64),
    ("pendulum", "fingerprint"): ([128, 128, 128], 1e-3, 256),
    ("random", "linear"): ([65, 65, 65], 1e-5, 64),
    ("random", "neuron"): ([130, 130, 130], 1e-3, 256),
    ("random", "fingerprint"): ([130, 130], 1e-3, 256),
}
VAL_FRACTION = 0.2
SPLIT_SEED = 0
EVAL_ROWS = 4096
COLUMNS = ["embedding", "dataset", "run", "split", "final_loss", "mean_embedding_loss", "steps", "date"]
CURVE_COLUMNS = ["embedding", "dataset", "run", "step", "split", "loss"]


def embedding_kwargs(name: str, embedding_size: int, action_dim: int) -> dict[str, Any]:
    """
    :param name: ``"linear"``, ``"fingerprint"`` or ``"neuron"``
    :param embedding_size: Length of the embedding
    :param action_dim: Number of policy outputs (fingerprint and neuron sizes are multiples of it)
    :return: The embedding's options giving that size
    """
    if name == "linear":
        return dict(embedding_dim=embedding_size)
    if embedding_size % action_dim:
        raise ValueError(f"embedding size {embedding_size} is not a multiple of action_dim {action_dim}")
    key = "n_probes" if name == "fingerprint" else "embedding_dim"
    return {key: embedding_size // action_dim}


class Reconstructor(th.nn.Module):
    """
    An embedding and a decoder ``(state, embedding) -> action``, trained together.

    :param embedding: The policy embedding
    :param obs_dim: Size of the states
    :param action_dim: Size of the actions
    :param hidden_sizes: Decoder hidden layers
    """

    def __init__(self, embedding: PolicyEmbedding, obs_dim: int, action_dim: int, hidden_sizes: list[int]) -> None:
        super().__init__()
        self.embedding = embedding
        self.decoder = make_mlp(obs_dim + embedding.embedding_size, hidden_sizes, action_dim)

    def decode(self, obs: th.Tensor, embeddings: th.Tensor) -> th.Tensor:
        """
        :param obs: States ``(N, obs_dim)``
        :param embeddings: The embedding of each row's policy ``(N, D)``
        :return: Predicted actions ``(N, action_dim)``
        """
        return self.decoder(th.cat([obs, embeddings], dim=1))


def _loss(model: Reconstructor, obs: th.Tensor, actions: th.Tensor, embeddings: th.Tensor, chunk: int = 8192) -> float:
    """Mean squared error over many rows, in chunks."""
    total = 0.0
    for start in range(0, len(obs), chunk):
        end = start + chunk
        total += F.mse_loss(model.decode(obs[start:end], embeddings[start:end]), actions[start:end], reduction="sum").item()
    return total / actions.numel()


def train_reconstruction(
    dataset: PolicyDataset,
    is_val: np.ndarray,
    embedding: str,
    embedding_size: int,
    hidden_sizes: list[int],
    learning_rate: float,
    batch_size: int,
    n_steps: int,
    eval_every: int,
    seed: int,
) -> tuple[list[dict[str, Any]], dict[str, tuple[float, float]]]:
    """
    :param dataset: The policy dataset
    :param is_val: Validation mask over the dataset's policies
    :param embedding: Embedding name
    :param embedding_size: Embedding length
    :param hidden_sizes: Decoder hidden layers
    :param learning_rate: Adam learning rate (embedding and decoder)
    :param batch_size: Rows per gradient step
    :param n_steps: Gradient steps
    :param eval_every: Steps between two points of the loss curves
    :param seed: Seed of initialisation and sampling
    :return: The loss curves (rows of step, split, loss) and, per split, (loss with the true
        embeddings, loss with the mean embedding) over all its rows
    """
    th.manual_seed(seed)
    rng = np.random.default_rng(seed)
    policy = dataset.functional_policy
    model = Reconstructor(
        make_embedding(embedding, policy, embedding_kwargs(embedding, embedding_size, dataset.action_dim)),
        dataset.obs_dim,
        dataset.action_dim,
        hidden_sizes,
    )
    optimizer = th.optim.Adam(model.parameters(), lr=learning_rate)
    params, obs, actions = (th.as_tensor(array) for array in (dataset.params, dataset.obs, dataset.actions))
    row_policy = th.as_tensor(dataset.policy, dtype=th.long)
    rows = {split: np.flatnonzero(is_val[dataset.policy] == (split == "val")) for split in ("train", "val")}
    eval_rows = {split: th.as_tensor(rng.permutation(index)[:EVAL_ROWS]) for split, index in rows.items()}

    curves = []
    for step in range(n_steps + 1):
        if step % eval_every == 0 or step == n_steps:
            with th.no_grad():
                all_embeddings = model.embedding(params)
                for split, index in eval_rows.items():
                    loss = _loss(model, obs[index], actions[index], all_embeddings[row_policy[index]])
                    curves.append(dict(step=step, split=split, loss=loss))
        if step == n_steps:
            break
        index = th.as_tensor(rng.choice(rows["train"], batch_size))
        policies, inverse = th.unique(row_policy[index], return_inverse=True)
        predicted = model.decode(obs[index], model.embedding(params[policies])[inverse])
        loss = F.mse_loss(predicted, actions[index])
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()

    final = {}
    with th.no_grad():
        all_embeddings = model.embedding(params)
        mean_embedding = all_embeddings.mean(dim=0, keepdim=True)
        for split, index_np in rows.items():
            index = th.as_tensor(index_np)
            true_loss = _loss(model, obs[index], actions[index], all_embeddings[row_policy[index]])
            mean_loss = _loss(model, obs[index], actions[index], mean_embedding.expand(len(index), -1))
            final[split] = (true_loss, mean_loss)
    return curves, final


def plot(output_dir: Path) -> None:
    """
    Figure 7: loss curves (mean and one std over runs; train solid, validation dashed) and, per run,
    the final loss with the true embeddings against the loss with the mean embedding
    (``reconstruction.png``).

    :param output_dir: Folder of ``reconstruction.csv`` and ``reconstruction_curves.csv``
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(output_dir / "reconstruction_curves.csv") as file:
        curves = list(csv.DictReader(file))
    with open(output_dir / "reconstruction.csv") as file:
        finals = list(csv.DictReader(file))
    datasets = [name for name in DATASETS if any(row["dataset"] == name for row in finals)]
    fig, axes = plt.subplots(len(datasets), 2, figsize=(12, 3.6 * len(datasets)), squeeze=False)
    for (left, right), dataset in zip(axes, datasets):
        for index, embedding in enumerate(EMBEDDINGS):
            color = f"C{index}"
            for split, style in (("train", "-"), ("val", "--")):
                rows = [
                    row
                    for row in curves
                    if row["dataset"] == dataset and row["embedding"] == embedding and row["split"] == split
                ]
                runs = sorted({row["run"] for row in rows})
                if not runs:
                    continue
                steps = sorted({int(row["step"]) for row in rows})
                losses = np.array([[float(row["loss"]) for row in rows if row["run"] == run] for run in runs])
                mean, std = losses.mean(0), losses.std(0)
                left.plot(steps, mean, style, color=color, label=f"{embedding} {split}")
                left.fill_between(steps, np.maximum(mean - std, 1e-6), mean + std, color=color, alpha=0.15)
            for offset, split in enumerate(("train", "val")):
                rows = [
                    row
                    for row in finals
                    if row["dataset"] == dataset and row["embedding"] == embedding and row["split"] == split
                ]
                for row in rows:
                    x = index * 2 + offset
                    true_loss, mean_loss = float(row["final_loss"]), float(row["mean_embedding_loss"])
                    right.plot([x, x], [true_loss, mean_loss], color=color, alpha=0.5)
                    right.scatter([x], [true_loss], color=color, marker="o", s=18)
                    right.scatter([x], [mean_loss], color=color, marker="x", s=22)
        left.set_yscale("log")
        left.set_title(f"{dataset}: action reconstruction loss")
        left.set_xlabel("gradient steps")
        left.set_ylabel("MSE")
        left.legend(fontsize=7, ncol=3)
        right.set_yscale("log")
        right.set_xticks([i * 2 + j for i in range(len(EMBEDDINGS)) for j in (0, 1)])
        right.set_xticklabels([f"{name}\n{split}" for name in EMBEDDINGS for split in ("train", "val")], fontsize=8)
        right.set_title(f"{dataset}: final loss, true (o) vs mean (x) embedding")
        for ax in (left, right):
            ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(output_dir / "reconstruction.png", dpi=100)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--datasets", nargs="+", choices=DATASETS, default=list(DATASETS))
    parser.add_argument("--embeddings", nargs="+", choices=EMBEDDINGS, default=list(EMBEDDINGS))
    parser.add_argument("--runs", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--eval-every", type=int, default=100)
    parser.add_argument("--data-dir", type=Path, default=DATA_DIR)
    parser.add_argument("--output-dir", type=Path, default=RESULTS_DIR)
    parser.add_argument("--plot", action="store_true", help="only redraw reconstruction.png")
    args = parser.parse_args()
    if args.plot:
        plot(args.output_dir)
        return
    th.set_num_threads(1)
    results, curves_path = args.output_dir / "reconstruction.csv", args.output_dir / "reconstruction_curves.csv"
    args.output_dir.mkdir(parents=True, exist_ok=True)
    done = finished_keys(results, lambda row: (row["embedding"], row["dataset"], int(row["run"]), int(row["steps"])))
    for dataset_name in args.datasets:
        dataset = load_dataset(args.data_dir / f"{dataset_name}.npz")
        is_val = split_by_policy(len(dataset.params), VAL_FRACTION, SPLIT_SEED)
        for run in args.runs:
            for embedding in args.embeddings:
                if (embedding, dataset_name, run, args.steps) in done:
                    continue
                hidden_sizes, learning_rate, batch_size = HYPERPARAMS[(dataset_name, embedding)]
                start = time.perf_counter()
                curves, final = train_reconstruction(
                    dataset, is_val, embedding, EMBEDDING_SIZES[dataset_name], hidden_sizes,
                    learning_rate, batch_size, args.steps, args.eval_every, seed=run,
                )  # fmt: skip
                key = dict(embedding=embedding, dataset=dataset_name, run=run)
                append_rows(curves_path, CURVE_COLUMNS, [{**key, **row} for row in curves])
                date = datetime.date.today().isoformat()
                rows = [
                    {**key, "split": split, "final_loss": f"{true_loss:.6g}", "mean_embedding_loss": f"{mean_loss:.6g}",
                     "steps": args.steps, "date": date}
                    for split, (true_loss, mean_loss) in final.items()
                ]  # fmt: skip
                append_rows(results, COLUMNS, rows)
                print(f"{dataset_name} {embedding} run {run}: {final} ({time.perf_counter() - start:.0f} s)", flush=True)
    plot(args.output_dir)


if __name__ == "__main__":
    main()
