"""Replay buffer whose rows refer to policies stored once in a :class:`PolicyBank`."""

from typing import Any, NamedTuple, Optional, Union

import numpy as np
import torch as th

from sb3_pcvf.common.policy_bank import PolicyBank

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
        ``(1 / age) ** recency_exponent`` (age 1 = the newest policy) instead of uniformly over rows
    """

    def __init__(
        self,
        buffer_size: int,
        fields: FieldSpec,
        n_params: int,
        device: Union[th.device, str] = "cpu",
        recency_exponent: Optional[float] = None,
    ) -> None:
        if buffer_size <= 0:
            raise ValueError(f"buffer_size must be > 0, got {buffer_size}")
        self.buffer_size = buffer_size
        self.fields = {name: (tuple(shape), np.dtype(dtype)) for name, (shape, dtype) in fields.items()}
        self.device = th.device(device)
        self.recency_exponent = recency_exponent
        self.bank = PolicyBank(n_params)
        self.data: dict[str, np.ndarray] = {}
        self.policy_ids = np.empty(0, dtype=np.int64)
        self.pos = 0
        self.full = False
        self._recency_cdf: Optional[np.ndarray] = None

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
        self._recency_cdf = None
        self.full = self.full or self.pos + n_rows >= self.buffer_size
        self.pos = (self.pos + n_rows) % self.buffer_size
        return policy_id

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
        if self._recency_cdf is None:
            # A policy of age a (1 = newest) has weight (1 / a)^k, shared evenly by its rows
            row_births = self.bank.births[self.policy_ids[:size]]
            births, inverse, counts = np.unique(row_births, return_inverse=True, return_counts=True)
            policy_weight = (1.0 / (self.bank.n_added - births)) ** self.recency_exponent
            cdf = np.cumsum((policy_weight / counts)[inverse])
            self._recency_cdf = cdf / cdf[-1]
        indices = np.searchsorted(self._recency_cdf, np.random.random_sample(batch_size), side="right")
        return np.minimum(indices, size - 1)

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
        state["_recency_cdf"] = None
        return state
