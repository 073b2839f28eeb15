"""Unique storage of exploration policies, shared by the rows of a replay buffer."""

from typing import Any

import numpy as np


class PolicyBank:
    """
    Stores each exploration policy's flat parameter vector once, under an int64 id, with a count of
    the replay-buffer rows that refer to it. When the count drops to zero the policy is freed and its
    slot is reused, so the bank never holds more policies than there are distinct ids in the buffer,
    whatever the episode lengths.

    Storage is one contiguous float32 array grown by ``growth`` when full; ids are slot indices.
    ``births`` numbers policies in insertion order (for recency-weighted sampling).

    :param n_params: Length of a parameter vector
    :param initial_capacity: Number of slots allocated on the first insertion
    :param growth: Factor by which the storage grows when it is full
    """

    def __init__(self, n_params: int, initial_capacity: int = 64, growth: float = 1.25) -> None:
        if growth <= 1.0:
            raise ValueError(f"growth must be > 1, got {growth}")
        self.n_params = n_params
        self.initial_capacity = max(1, initial_capacity)
        self.growth = growth
        self.params = np.empty((0, n_params), dtype=np.float32)
        self.ref_counts = np.zeros(0, dtype=np.int64)
        self.births = np.zeros(0, dtype=np.int64)
        self.n_added = 0
        self._free_slots: list[int] = []

    @property
    def capacity(self) -> int:
        """Number of allocated slots."""
        return len(self.ref_counts)

    @property
    def n_policies(self) -> int:
        """Number of policies currently held."""
        return self.capacity - len(self._free_slots)

    @property
    def nbytes(self) -> int:
        """Bytes of the parameter storage, reference counts and birth numbers."""
        return self.params.nbytes + self.ref_counts.nbytes + self.births.nbytes

    def _grow(self) -> None:
        old_capacity = self.capacity
        new_capacity = max(self.initial_capacity, int(np.ceil(old_capacity * self.growth)))
        params = np.empty((new_capacity, self.n_params), dtype=np.float32)
        params[:old_capacity] = self.params
        self.params = params
        extra = np.zeros(new_capacity - old_capacity, dtype=np.int64)
        self.ref_counts = np.concatenate([self.ref_counts, extra])
        self.births = np.concatenate([self.births, extra])
        # pop() takes from the end: hand out low slots first
        self._free_slots.extend(range(new_capacity - 1, old_capacity - 1, -1))

    def add(self, params: np.ndarray, n_refs: int) -> int:
        """
        Store a policy referred to by ``n_refs`` rows.

        :param params: Flat parameter vector ``(n_params,)``
        :param n_refs: Number of rows that will point to it (> 0)
        :return: The policy id
        """
        if n_refs <= 0:
            raise ValueError(f"n_refs must be > 0, got {n_refs}")
        if not self._free_slots:
            self._grow()
        policy_id = self._free_slots.pop()
        self.params[policy_id] = params
        self.ref_counts[policy_id] = n_refs
        self.births[policy_id] = self.n_added
        self.n_added += 1
        return policy_id

    def release(self, policy_ids: np.ndarray) -> None:
        """
        Drop one reference per entry of ``policy_ids`` (ids may repeat) and free the policies
        nobody refers to any more.

        :param policy_ids: Ids of the rows that leave the buffer
        """
        if len(policy_ids) == 0:
            return
        ids, counts = np.unique(policy_ids, return_counts=True)
        remaining = self.ref_counts[ids] - counts
        if np.any(remaining < 0):
            raise RuntimeError("Released more references than the policy bank holds")
        self.ref_counts[ids] = remaining
        self._free_slots.extend(ids[remaining == 0].tolist())

    def get(self, policy_ids: np.ndarray) -> np.ndarray:
        """
        :param policy_ids: Ids of held policies
        :return: Their parameter vectors ``(len(policy_ids), n_params)``
        """
        return self.params[policy_ids]

    def __getstate__(self) -> dict[str, Any]:
        # Pickle only up to the highest slot in use, so a saved bank is not larger than its content
        state = self.__dict__.copy()
        used = np.flatnonzero(self.ref_counts)
        end = int(used[-1]) + 1 if len(used) else 0
        state["params"] = self.params[:end].copy()
        state["ref_counts"] = self.ref_counts[:end].copy()
        state["births"] = self.births[:end].copy()
        state["_free_slots"] = [slot for slot in self._free_slots if slot < end]
        return state
