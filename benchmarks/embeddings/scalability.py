"""
Scalability of the embeddings (thesis 4.4, Figure 9): learnable parameters of each embedding as
functions of its size hyperparameter (linear: output size; fingerprint: number of probe states;
neuron: size of every neuron's vector; the thesis's "embedding dimensions"), of the number of hidden
layers and of the neurons per hidden layer, for a policy with 8 inputs and 4 outputs. Where one is
not varied it is held at the thesis's reference point: 124, 2 hidden layers, 64 neurons (4,996
policy parameters).

Counts come from the real modules, built on PyTorch's ``meta`` device (no memory, so the largest
linear embeddings can be counted too), and are checked against the closed forms. ``flat`` and
``random_probes`` have no learnable parameters (flat's cost moves to the critic's first layer, of
``policy parameters x width``). Writes ``scalability.csv`` and ``scalability.png``::

    python -m benchmarks.embeddings.scalability
"""

import argparse
import csv
from pathlib import Path

import torch as th

from sb3_pcvf.common.functional_policy import FunctionalPolicy
from sb3_pcvf.embeddings import make_embedding

RESULTS_DIR = Path(__file__).parents[1] / "results" / "embeddings"
OBS_DIM, ACTION_DIM = 8, 4
REFERENCE = dict(size=124, hidden_layers=2, neurons=64)
SWEEPS = {
    "size": [4, 8, 16, 32, 64, 124, 256, 512, 1024],
    "hidden_layers": [1, 2, 3, 4, 5, 6, 7, 8],
    "neurons": [8, 16, 32, 64, 128, 256, 512, 1024],
}
EMBEDDINGS = ("flat", "linear", "fingerprint", "random_probes", "neuron")
SIZE_OPTION = {"linear": "embedding_dim", "fingerprint": "n_probes", "random_probes": "n_probes", "neuron": "embedding_dim"}
COLUMNS = [
    "embedding",
    "varied",
    "size",
    "hidden_layers",
    "neurons",
    "policy_params",
    "embedding_size",
    "learnable_params",
    "closed_form",
]


def policy_params(obs_dim: int, action_dim: int, hidden_layers: int, neurons: int) -> int:
    """
    :param obs_dim: Policy inputs
    :param action_dim: Policy outputs
    :param hidden_layers: Number of hidden layers
    :param neurons: Neurons per hidden layer
    :return: Number of policy parameters (weights and biases)
    """
    sizes = [obs_dim] + [neurons] * hidden_layers + [action_dim]
    return sum(n_in * n_out + n_out for n_in, n_out in zip(sizes[:-1], sizes[1:]))


def closed_form(embedding: str, size: int, obs_dim: int, action_dim: int, hidden_layers: int, neurons: int) -> int:
    """
    Learnable parameters of an embedding, in closed form.

    - linear: ``P * size + size`` (one ``nn.Linear(P, size)``);
    - fingerprint: ``size * obs_dim`` (the probe states);
    - neuron: ``obs_dim * size`` (input neuron vectors) ``+ L * size`` (a bias vector per layer)
      ``+ L * (size ** 2 + size)`` (a ``Linear(size, size)`` translation after every layer), ``L = hidden_layers + 1``;
    - flat, random_probes: 0.

    :param embedding: Embedding name
    :param size: Its size hyperparameter
    :param obs_dim: Policy inputs
    :param action_dim: Policy outputs
    :param hidden_layers: Number of hidden layers
    :param neurons: Neurons per hidden layer
    :return: Number of learnable parameters
    """
    if embedding == "linear":
        return policy_params(obs_dim, action_dim, hidden_layers, neurons) * size + size
    if embedding == "fingerprint":
        return size * obs_dim
    if embedding == "neuron":
        n_layers = hidden_layers + 1
        return obs_dim * size + n_layers * size + n_layers * (size**2 + size)
    return 0


def module_count(
    embedding: str, size: int, obs_dim: int, action_dim: int, hidden_layers: int, neurons: int
) -> tuple[int, int]:
    """
    :param embedding: Embedding name
    :param size: Its size hyperparameter (ignored by ``flat``)
    :param obs_dim: Policy inputs
    :param action_dim: Policy outputs
    :param hidden_layers: Number of hidden layers
    :param neurons: Neurons per hidden layer
    :return: Learnable parameters of the real module and its embedding size
    """
    with th.device("meta"):
        policy = FunctionalPolicy(obs_dim, action_dim, [neurons] * hidden_layers)
        kwargs = {SIZE_OPTION[embedding]: size} if embedding in SIZE_OPTION else {}
        module = make_embedding(embedding, policy, kwargs)
    return sum(param.numel() for param in module.parameters() if param.requires_grad), module.embedding_size


def sweep() -> list[dict[str, int | str]]:
    """
    :return: One row per (embedding, varied hyperparameter, value), with module and closed-form counts
    """
    rows = []
    for varied, values in SWEEPS.items():
        for value in values:
            setting = {**REFERENCE, varied: value}
            for embedding in EMBEDDINGS:
                shape = (OBS_DIM, ACTION_DIM, setting["hidden_layers"], setting["neurons"])
                learnable, embedding_size = module_count(embedding, setting["size"], *shape)
                rows.append(
                    dict(
                        embedding=embedding,
                        varied=varied,
                        **setting,
                        policy_params=policy_params(*shape),
                        embedding_size=embedding_size,
                        learnable_params=learnable,
                        closed_form=closed_form(embedding, setting["size"], *shape),
                    )
                )
    return rows


def plot(rows: list[dict[str, int | str]], path: Path) -> None:
    """
    :param rows: Output of :func:`sweep`
    :param path: PNG file
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = {
        "size": "embedding dimensions (in states)",
        "hidden_layers": "hidden layers",
        "neurons": "neurons per hidden layer",
    }
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    for ax, varied in zip(axes, SWEEPS):
        for embedding in ("linear", "neuron", "fingerprint"):
            points = [row for row in rows if row["varied"] == varied and row["embedding"] == embedding]
            ax.plot([row[varied] for row in points], [row["learnable_params"] for row in points], "o-", label=embedding)
        ax.axvline(REFERENCE[varied], color="gray", alpha=0.6)
        ax.set_yscale("log")
        if varied != "hidden_layers":
            ax.set_xscale("log", base=2)
        ax.set_xlabel(labels[varied])
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("learnable embedding parameters")
    axes[0].legend()
    fig.suptitle("Policy 8 -> 4 inputs/outputs; reference 124 dims, 2 x 64 hidden (4,996 policy parameters)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--output-dir", type=Path, default=RESULTS_DIR)
    args = parser.parse_args()
    rows = sweep()
    mismatches = [row for row in rows if row["learnable_params"] != row["closed_form"]]
    if mismatches:
        raise RuntimeError(f"module counts differ from the closed forms: {mismatches}")
    args.output_dir.mkdir(parents=True, exist_ok=True)
    with open(args.output_dir / "scalability.csv", "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    plot(rows, args.output_dir / "scalability.png")
    for row in rows:
        if row["varied"] == "size" and row["size"] == REFERENCE["size"]:
            print(f"{row['embedding']:>13}: {row['learnable_params']:>9,} learnable parameters at the reference point")


if __name__ == "__main__":
    main()
