"""
Batched policy forward passes: ``FunctionalPolicy.forward`` (one fused matrix product per layer)
against ``torch.func.vmap`` over ``functional_call`` of the same ``nn.Module``, forward and
forward + backward, on the shapes of a Table 1 critic step (a fingerprint of 32 Pendulum policies
3-64-1 at 512 probe states, gradient to the probes) and of a HalfCheetah one (32 policies
17-128-128-6 at 200 probes). Medians over ``--repeats``, one torch thread, the package's CPU
settings. Writes ``benchmarks/results/functional_forward.json`` and prints it::

    python -m benchmarks.functional_forward --repeats 5
"""

import argparse
import datetime
import json
import time
from pathlib import Path
from typing import Callable

import numpy as np
import torch as th
from torch.func import functional_call, vmap

from sb3_pcvf.common.cpu import configure_cpu_for_training
from sb3_pcvf.common.functional_policy import FunctionalPolicy

RESULTS = Path(__file__).parent / "results" / "functional_forward.json"
CASES = {
    "pendulum_32x512": dict(obs_dim=3, action_dim=1, hidden_sizes=[64], n_policies=32, n_probes=512),
    "halfcheetah_32x200": dict(obs_dim=17, action_dim=6, hidden_sizes=[128, 128], n_policies=32, n_probes=200),
}


def time_ms(function: Callable[[], None], repeats: int, calls: int = 50) -> float:
    """
    :param function: What to time
    :param repeats: Number of timed blocks
    :param calls: Calls per block
    :return: Median milliseconds per call
    """
    for _ in range(5):
        function()
    blocks = []
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            function()
        blocks.append(1e3 * (time.perf_counter() - start) / calls)
    return float(np.median(blocks))


def measure(case: dict, repeats: int) -> dict[str, float]:
    """
    :param case: Policy architecture, number of policies and of probe states
    :param repeats: Number of timed blocks
    :return: Milliseconds per call of each implementation, forward and forward + backward
    """
    policy = FunctionalPolicy(case["obs_dim"], case["action_dim"], case["hidden_sizes"])
    module = policy.make_module()
    params = policy.init_params(case["n_policies"])
    probes = th.randn(case["n_probes"], case["obs_dim"], requires_grad=True)
    # The same parameters as the module's named tensors, batched
    names = [name for name, _ in module.named_parameters()]
    shapes = [param.shape for _, param in module.named_parameters()]
    pieces = th.split(params, [int(np.prod(shape)) for shape in shapes], dim=1)
    batched = {name: piece.reshape(len(params), *shape) for name, piece, shape in zip(names, pieces, shapes)}

    def ours() -> th.Tensor:
        return policy.forward(params, probes)

    def with_vmap() -> th.Tensor:
        return vmap(lambda named: functional_call(module, named, (probes,)))(batched)

    th.testing.assert_close(ours(), with_vmap(), rtol=1e-4, atol=1e-5)
    results = {}
    for name, function in (("batched_matmul", ours), ("vmap_functional_call", with_vmap)):
        with th.no_grad():
            results[f"{name}_forward_ms"] = time_ms(function, repeats)
        results[f"{name}_forward_backward_ms"] = time_ms(lambda function=function: function().sum().backward(), repeats)
    results["vmap_over_batched_forward_backward"] = (
        results["vmap_functional_call_forward_backward_ms"] / results["batched_matmul_forward_backward_ms"]
    )
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()
    th.set_num_threads(1)
    configure_cpu_for_training()
    results = {
        "command": f"python -m benchmarks.functional_forward --repeats {args.repeats}",
        "date": datetime.date.today().isoformat(),
        "torch": th.__version__,
        **{name: measure(case, args.repeats) for name, case in CASES.items()},
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
