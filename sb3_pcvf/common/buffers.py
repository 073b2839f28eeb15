"""Replay buffer whose rows refer to policies stored once in a :class:`PolicyBank`."""

from typing import Any, Callable, NamedTuple, Optional, Union

import numpy as np
import torch as th

from sb3_pcvf.common.policy_bank import PolicyBank
from sb3_pcvf.common.validation import check_positive

FieldSpec = dict[str, tuple[tuple[int, ...], Any]]


class PolicyBatch(NamedTuple):
    """
    A sampled batch. ``policy_params`` holds each distinct policy of the batch once, so embeddings
    are computed once per policy; ``policy_index[i]`` says which of them row ``i`` belongs to.
    """

    data: dict[str, th.Tensor]
    policy_params: th.Tensor
    policy_index: th.Tensor


class PolicyReplayBuffer:
    """
    A ring buffer of rows ``(field_1, ..., field_k, policy id)``. Each exploration policy is stored
    once in the buffer's :class:`PolicyBank`; when the ring overwrites the last row of a policy, the
    policy is freed. Works for any episode length and any number of envs, since rows are added a
    policy at a time (all rows earned by one exploration policy).

    Arrays are allocated on the first insertion, so building a model for inference is cheap.

    :param buffer_size: Maximum number of rows
    :param fields: Name -> (shape of one row, dtype) of every stored field
    :param n_params: Length of a policy parameter vector
    :param device: Device of sampled tensors
    :param recency_exponent: If set, policies are sampled with probability proportional to
        ``(1 / age) ** recency_exponent`` (age 1 = the newest policy) instead of uniformly over rows,
        and rows uniformly within their policy
    """

    # Derived from the rows and the bank: not pickled, rebuilt on loading
    _DERIVED = ("_first_row", "_n_rows_added", "_policy_of_birth", "_age_cumsum")

    def __init__(
        self,
        buffer_size: int,
        fields: FieldSpec,
        n_params: int,
        device: Union[th.device, str] = "cpu",
        recency_exponent: Optional[float] = None,
    ) -> None:
        check_positive("buffer_size", buffer_size)
        self.buffer_size = buffer_size
        self.fields = {name: (tuple(shape), np.dtype(dtype)) for name, (shape, dtype) in fields.items()}
        self.device = th.device(device)
        self.recency_exponent = recency_exponent
        self.bank = PolicyBank(n_params)
        self.data: dict[str, np.ndarray] = {}
        self.policy_ids = np.empty(0, dtype=np.int64)
        self.pos = 0
        self.full = False
        # Ring position of each policy's first row and its number of rows when it was added: its
        # remaining rows (``bank.ref_counts``) are the last ones, since eviction starts at the oldest
        self._first_row = np.zeros(0, dtype=np.int64)
        self._n_rows_added = np.zeros(0, dtype=np.int64)
        # The buffer is FIFO, so it holds the newest ``n_policies`` policies: ids by birth modulo its length
        self._policy_of_birth = np.zeros(0, dtype=np.int64)
        # Cumulative sums of (1 / age) ** recency_exponent for ages 1, 2, ...
        self._age_cumsum = np.zeros(0, dtype=np.float64)

    def size(self) -> int:
        """:return: Number of rows held"""
        return self.buffer_size if self.full else self.pos

    @property
    def n_policies(self) -> int:
        """Number of distinct policies held."""
        return self.bank.n_policies

    @property
    def nbytes(self) -> int:
        """Bytes held by the rows and the policy bank."""
        rows = sum(array.nbytes for array in self.data.values())
        return rows + self.policy_ids.nbytes + self.bank.nbytes

    def _allocate(self) -> None:
        if len(self.policy_ids) == self.buffer_size:
            return
        held = len(self.policy_ids)
        for name, (shape, dtype) in self.fields.items():
            array = np.empty((self.buffer_size, *shape), dtype=dtype)
            if name in self.data:
                array[:held] = self.data[name]
            self.data[name] = array
        policy_ids = np.empty(self.buffer_size, dtype=np.int64)
        policy_ids[:held] = self.policy_ids
        self.policy_ids = policy_ids

    def _index_births(self, length: int) -> None:
        """
        Rebuild the birth -> policy id ring from the bank.

        :param length: Length of the ring (at least the number of held policies)
        """
        held = np.flatnonzero(self.bank.ref_counts)
        self._policy_of_birth = np.zeros(length, dtype=np.int64)
        self._policy_of_birth[self.bank.births[held] % length] = held

    def _index_policy(self, policy_id: int, first_row: int, n_rows: int) -> None:
        """
        Record a policy that was just added.

        :param policy_id: Its id
        :param first_row: Ring position of its first row
        :param n_rows: Its number of rows
        """
        if len(self._first_row) < self.bank.capacity:
            extra = np.zeros(self.bank.capacity - len(self._first_row), dtype=np.int64)
            self._first_row = np.concatenate([self._first_row, extra])
            self._n_rows_added = np.concatenate([self._n_rows_added, extra])
        self._first_row[policy_id] = first_row
        self._n_rows_added[policy_id] = n_rows
        if self.bank.n_policies > len(self._policy_of_birth):
            # Geometric growth: amortised constant cost per policy
            self._index_births(min(self.buffer_size, max(2 * len(self._policy_of_birth), self.bank.n_policies)))
        else:
            self._policy_of_birth[self.bank.births[policy_id] % len(self._policy_of_birth)] = policy_id

    def _rebuild_index(self) -> None:
        """Rebuild the per-policy bookkeeping from ``policy_ids``, ``pos``, ``full`` and the bank."""
        size = self.size()
        self._first_row = np.zeros(self.bank.capacity, dtype=np.int64)
        self._n_rows_added = np.zeros(self.bank.capacity, dtype=np.int64)
        # Rows from the oldest on, where each policy's first remaining row comes first
        oldest = self.pos if self.full else 0
        ids, first = np.unique(np.roll(self.policy_ids[:size], -oldest), return_index=True)
        self._first_row[ids] = (oldest + first) % self.buffer_size
        self._n_rows_added[ids] = self.bank.ref_counts[ids]
        self._index_births(self.bank.n_policies)
        self._age_cumsum = np.zeros(0, dtype=np.float64)

    def _policies_of_age(self, ages: np.ndarray) -> np.ndarray:
        """
        :param ages: Ages of held policies (1 = the newest)
        :return: Their ids
        """
        births = self.bank.n_added - ages
        return self._policy_of_birth[births % len(self._policy_of_birth)]

    def _policy_rows(self, policy_ids: np.ndarray, offsets: np.ndarray) -> np.ndarray:
        """
        :param policy_ids: Ids of held policies
        :param offsets: Index of a row among each policy's remaining rows (0 = the oldest)
        :return: Ring positions of those rows
        """
        evicted = self._n_rows_added[policy_ids] - self.bank.ref_counts[policy_ids]
        return (self._first_row[policy_ids] + evicted + offsets) % self.buffer_size

    def _sample_ages(self, batch_size: int, exponent: float) -> np.ndarray:
        """
        :param batch_size: Number of draws
        :param exponent: The recency exponent (the buffer's, which the cached sums use)
        :return: Ages of held policies drawn with probability proportional to ``(1 / age) ** exponent``
        """
        n_policies = self.bank.n_policies
        if len(self._age_cumsum) < n_policies:
            # Geometric growth: amortised constant cost per policy
            length = min(self.buffer_size, max(2 * len(self._age_cumsum), n_policies))
            self._age_cumsum = np.cumsum((1.0 / np.arange(1, length + 1)) ** exponent)
        cumsum = self._age_cumsum[:n_policies]
        draws = np.random.random_sample(batch_size) * cumsum[-1]
        return np.minimum(np.searchsorted(cumsum, draws, side="right"), n_policies - 1) + 1

    def add(self, policy_params: np.ndarray, rows: dict[str, np.ndarray]) -> int:
        """
        Add the rows earned by one policy. If there are more rows than ``buffer_size``, the last
        ``buffer_size`` are kept.

        :param policy_params: Flat parameters of the policy ``(n_params,)``
        :param rows: Name -> array ``(n_rows, *shape)`` for every field
        :return: The policy id
        """
        if set(rows) != set(self.fields):
            raise ValueError(f"rows must have exactly the fields {sorted(self.fields)}, got {sorted(rows)}")
        n_rows = len(next(iter(rows.values())))
        if n_rows == 0:
            raise ValueError("Cannot add a policy with no rows")
        self._allocate()
        skip = max(0, n_rows - self.buffer_size)
        n_rows -= skip
        positions = (self.pos + np.arange(n_rows)) % self.buffer_size
        held = positions[positions < self.size()]
        self.bank.release(self.policy_ids[held])
        policy_id = self.bank.add(policy_params, n_rows)
        for name, values in rows.items():
            self.data[name][positions] = values[skip:]
        self.policy_ids[positions] = policy_id
        self._index_policy(policy_id, self.pos, n_rows)
        self.full = self.full or self.pos + n_rows >= self.buffer_size
        self.pos = (self.pos + n_rows) % self.buffer_size
        return policy_id

    def rewrite(
        self,
        fields: tuple[str, ...],
        transform_rows: Callable[[np.ndarray], np.ndarray],
        transform_policies: Callable[[np.ndarray], np.ndarray],
    ) -> None:
        """
        Rewrite what the buffer holds in place (for example into another observation space).

        :param fields: Fields of the rows to rewrite (those the buffer does not have are skipped)
        :param transform_rows: Maps an array of field values ``(n_rows, *shape)`` to its new values
        :param transform_policies: Maps parameter vectors ``(n_policies, P)`` to their new values
        """
        size = self.size()
        for name in fields:
            if name in self.data and size > 0:
                self.data[name][:size] = transform_rows(self.data[name][:size])
        held = np.flatnonzero(self.bank.ref_counts)
        if len(held):
            self.bank.params[held] = transform_policies(self.bank.params[held])

    def sample_indices(self, batch_size: int) -> np.ndarray:
        """
        :param batch_size: Number of rows
        :return: Row indices, drawn with replacement (uniformly or by policy recency)
        """
        size = self.size()
        if size == 0:
            raise RuntimeError("Cannot sample from an empty replay buffer")
        if self.recency_exponent is None:
            return np.random.randint(0, size, size=batch_size)
        # A policy of age a (1 = newest) has weight (1 / a)^k, shared evenly by its remaining rows
        policy_ids = self._policies_of_age(self._sample_ages(batch_size, self.recency_exponent))
        n_rows = self.bank.ref_counts[policy_ids]
        offsets = np.minimum((np.random.random_sample(batch_size) * n_rows).astype(np.int64), n_rows - 1)
        return self._policy_rows(policy_ids, offsets)

    def sample_data(self, batch_size: int, names: tuple[str, ...]) -> dict[str, th.Tensor]:
        """
        Sample some fields only, without the policies (for example states for an actor update).

        :param batch_size: Number of rows
        :param names: Fields to return
        :return: Name -> tensor
        """
        indices = self.sample_indices(batch_size)
        return {name: th.as_tensor(self.data[name][indices], device=self.device) for name in names}

    def sample(self, batch_size: int, indices: Optional[np.ndarray] = None) -> PolicyBatch:
        """
        :param batch_size: Number of rows
        :param indices: Rows to take instead of sampling
        :return: The rows as tensors, with each distinct policy's parameters once
        """
        if indices is None:
            indices = self.sample_indices(batch_size)
        unique_ids, policy_index = np.unique(self.policy_ids[indices], return_inverse=True)
        data = {name: th.as_tensor(array[indices], device=self.device) for name, array in self.data.items()}
        return PolicyBatch(
            data=data,
            policy_params=th.as_tensor(self.bank.get(unique_ids), device=self.device),
            policy_index=th.as_tensor(policy_index, device=self.device),
        )

    def __getstate__(self) -> dict[str, Any]:
        # A buffer that is not full is pickled without its empty tail
        state = self.__dict__.copy()
        size = self.size()
        state["data"] = {name: array[:size].copy() for name, array in self.data.items()}
        state["policy_ids"] = self.policy_ids[:size].copy()
        for name in self._DERIVED:
            del state[name]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        # Buffers pickled before the per-policy bookkeeping carry a row CDF instead
        state.pop("_recency_cdf", None)
        self.__dict__.update(state)
        self._rebuild_index()
