"""
Recency-weighted replay sampling: the steady-state cost of what one training phase does to a full
``PolicyReplayBuffer`` (one ``add`` of a policy's rows, then 10 ``sample(32)``), for the current
implementation (ages drawn from cached cumulative weights, then a row uniformly within the policy)
against the previous implementation (a CDF over all rows rebuilt with ``np.unique`` after each add),
side by side. Buffers of ``--sizes`` rows are filled with policies of 200 rows, and buffers of
``--start-state-sizes`` rows with policies of 1 row (start-state methods such as PSSVF); the timed add
has the rows of one policy of that layout. Medians over ``--repeats`` timed phases, one thread.
Writes ``benchmarks/results/recency_sampling.json`` and prints it::

    python -m benchmarks.recency_sampling

A quick check: ``python -m benchmarks.recency_sampling --sizes 1000 --start-state-sizes 1000 --repeats 3
--output /tmp/recency_sampling.json``.
"""

import argparse
import datetime
import json
import sys
import time
from pathlib import Path
from typing import Optional

import numpy as np
import torch as th

from sb3_pcvf.common.buffers import PolicyReplayBuffer

RESULTS = Path(__file__).parent / "results" / "recency_sampling.json"
# A Pendulum-like row: a 3-dimensional observation and a target; policies of 3-64-1 MLPs
FIELDS = {"obs": ((3,), np.float32), "target": ((), np.float32)}
N_PARAMS = 321
RECENCY_EXPONENT = 1.1
BATCH_SIZE = 32
SAMPLES_PER_ADD = 10


class PreviousRecencyBuffer(PolicyReplayBuffer):
    """
    Reference: the previous implementation of recency sampling, which rebuilds a CDF over all rows
    with ``np.unique`` on the first sample after each add (its adds include the current O(1) bookkeeping).
    """

    _row_cdf: Optional[np.ndarray] = None

    def add(self, policy_params: np.ndarray, rows: dict[str, np.ndarray]) -> int:
        """
        :param policy_params: Flat parameters of the policy ``(n_params,)``
        :param rows: Name -> array ``(n_rows, *shape)`` for every field
        :return: The policy id
        """
        self._row_cdf = None
        return super().add(policy_params, rows)

    def sample_indices(self, batch_size: int) -> np.ndarray:
        """
        :param batch_size: Number of rows
        :return: Row indices drawn by policy recency
        """
        size = self.size()
        if self._row_cdf is None:
            row_births = self.bank.births[self.policy_ids[:size]]
            births, inverse, counts = np.unique(row_births, return_inverse=True, return_counts=True)
            policy_weight = (1.0 / (self.bank.n_added - births)) ** self.recency_exponent
            cdf = np.cumsum((policy_weight / counts)[inverse])
            self._row_cdf = cdf / cdf[-1]
        indices = np.searchsorted(self._row_cdf, np.random.random_sample(batch_size), side="right")
        return np.minimum(indices, size - 1)


def policy(n_rows: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """
    :param n_rows: Number of rows
    :return: Random policy parameters and rows
    """
    rng = np.random.default_rng(0)
    rows = {name: rng.standard_normal((n_rows, *shape)).astype(dtype) for name, (shape, dtype) in FIELDS.items()}
    return rng.standard_normal(N_PARAMS).astype(np.float32), rows


def filled_buffer(buffer_class: type[PolicyReplayBuffer], size: int, rows_per_policy: int) -> PolicyReplayBuffer:
    """
    :param buffer_class: The implementation
    :param size: Buffer size in rows
    :param rows_per_policy: Rows of each added policy
    :return: A full buffer that has wrapped around once
    """
    buffer = buffer_class(size, FIELDS, N_PARAMS, recency_exponent=RECENCY_EXPONENT)
    params, rows = policy(rows_per_policy)
    for _ in range(size // rows_per_policy + 1):
        buffer.add(params, rows)
    return buffer


def phase_ms(buffer: PolicyReplayBuffer, rows_per_policy: int, repeats: int) -> float:
    """
    :param buffer: A full buffer
    :param rows_per_policy: Rows of the added policy
    :param repeats: Number of timed phases
    :return: Median milliseconds of one add followed by ``SAMPLES_PER_ADD`` samples
    """
    params, rows = policy(rows_per_policy)
    times = []
    for repeat in range(repeats + 2):
        start = time.perf_counter()
        buffer.add(params, rows)
        for _ in range(SAMPLES_PER_ADD):
            buffer.sample(BATCH_SIZE)
        if repeat >= 2:
            times.append(1e3 * (time.perf_counter() - start))
    return float(np.median(times))


def measure(size: int, rows_per_policy: int, repeats: int) -> dict[str, float]:
    """
    :param size: Buffer size in rows
    :param rows_per_policy: Rows of each policy
    :param repeats: Number of timed phases
    :return: Median milliseconds per phase of both implementations and their ratio
    """
    results: dict[str, float] = {"rows": size, "rows_per_policy": rows_per_policy}
    for name, buffer_class in (("current", PolicyReplayBuffer), ("previous", PreviousRecencyBuffer)):
        np.random.seed(0)
        results[f"{name}_ms"] = phase_ms(filled_buffer(buffer_class, size, rows_per_policy), rows_per_policy, repeats)
    results["previous_over_current"] = results["previous_ms"] / results["current_ms"]
    return results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    parser.add_argument("--start-state-sizes", type=int, nargs="*", default=[10_000, 100_000])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--output", type=Path, default=RESULTS)
    args = parser.parse_args()
    th.set_num_threads(1)
    cases = [(size, 200) for size in args.sizes] + [(size, 1) for size in args.start_state_sizes]
    results = {
        "command": " ".join(["python -m benchmarks.recency_sampling", *sys.argv[1:]]),
        "date": datetime.date.today().isoformat(),
        "torch": th.__version__,
        "numpy": np.__version__,
        "phase": f"1 add + {SAMPLES_PER_ADD} sample({BATCH_SIZE}), recency exponent {RECENCY_EXPONENT}",
        "repeats": args.repeats,
        **{f"rows_{size}_policy_rows_{n_rows}": measure(size, n_rows, args.repeats) for size, n_rows in cases},
    }
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
