import pickle

import numpy as np
import pytest

from sb3_pcvf.common.buffers import PolicyReplayBuffer
from sb3_pcvf.common.policy_bank import PolicyBank

N_PARAMS = 4
FIELDS = {"obs": ((2,), np.float32), "target": ((), np.float32)}


def episode(policy_value: float, length: int):
    params = np.full(N_PARAMS, policy_value, dtype=np.float32)
    rows = {"obs": np.full((length, 2), policy_value, dtype=np.float32), "target": np.arange(length, dtype=np.float32)}
    return params, rows


def check_consistent(buffer: PolicyReplayBuffer) -> None:
    """Every row's policy is held and its parameters are the ones that produced the row."""
    size = buffer.size()
    ids = buffer.policy_ids[:size]
    np.testing.assert_array_equal(buffer.bank.get(ids)[:, 0], buffer.data["obs"][:size, 0])
    held = np.flatnonzero(buffer.bank.ref_counts)
    np.testing.assert_array_equal(np.sort(np.unique(ids)), held)
    np.testing.assert_array_equal(buffer.bank.ref_counts[held], np.unique(ids, return_counts=True)[1])


def test_each_policy_stored_once():
    buffer = PolicyReplayBuffer(100, FIELDS, N_PARAMS)
    for value in range(3):
        buffer.add(*episode(value, 10))
    assert buffer.size() == 30
    assert buffer.n_policies == 3
    check_consistent(buffer)


def test_eviction_with_fixed_episode_length():
    buffer = PolicyReplayBuffer(50, FIELDS, N_PARAMS)
    for value in range(12):
        buffer.add(*episode(value, 10))
        check_consistent(buffer)
    # The last 5 episodes fill the buffer exactly; older policies were freed
    assert buffer.size() == 50
    assert buffer.n_policies == 5
    assert buffer.bank.capacity <= 64
    assert set(buffer.data["obs"][:, 0]) == {7.0, 8.0, 9.0, 10.0, 11.0}


@pytest.mark.parametrize("seed", [0, 1])
def test_eviction_with_varying_episode_lengths(seed):
    rng = np.random.default_rng(seed)
    buffer = PolicyReplayBuffer(37, FIELDS, N_PARAMS)
    for value in range(300):
        buffer.add(*episode(value, int(rng.integers(1, 25))))
        check_consistent(buffer)
        assert buffer.n_policies <= 37
    # Short episodes: many policies, the bank still holds only those still referenced
    buffer.add(*episode(1000.0, 1))
    check_consistent(buffer)


def test_episode_longer_than_buffer_keeps_its_last_rows():
    buffer = PolicyReplayBuffer(8, FIELDS, N_PARAMS)
    buffer.add(*episode(1.0, 3))
    buffer.add(*episode(2.0, 20))
    assert buffer.size() == 8 and buffer.n_policies == 1
    np.testing.assert_array_equal(np.sort(buffer.data["target"]), np.arange(12, 20))
    check_consistent(buffer)


def test_sample_gathers_each_policy_once():
    buffer = PolicyReplayBuffer(100, FIELDS, N_PARAMS)
    for value in range(5):
        buffer.add(*episode(value, 20))
    batch = buffer.sample(64)
    assert batch.policy_params.shape[0] == len(np.unique(batch.policy_params[:, 0].numpy()))
    # Row i's policy is the one that produced its observation
    np.testing.assert_array_equal(batch.policy_params[batch.policy_index, 0].numpy(), batch.data["obs"][:, 0].numpy())


def test_recency_sampling_prefers_new_policies():
    np.random.seed(0)
    buffer = PolicyReplayBuffer(1000, FIELDS, N_PARAMS, recency_exponent=1.1)
    for value in range(10):
        buffer.add(*episode(value, 10 if value < 9 else 50))
    values = buffer.data["obs"][buffer.sample_indices(20000), 0]
    frequencies = np.bincount(values.astype(int), minlength=10) / len(values)
    weights = (1.0 / np.arange(10, 0, -1)) ** 1.1
    # Probability by policy, not by row: the long newest episode gets its policy's share only
    np.testing.assert_allclose(frequencies, weights / weights.sum(), atol=0.015)


def test_nbytes_counts_rows_and_bank():
    buffer = PolicyReplayBuffer(100, FIELDS, N_PARAMS)
    assert buffer.nbytes == 0
    buffer.add(*episode(0.0, 10))
    row_bytes = 100 * (2 * 4 + 4 + 8)
    assert buffer.nbytes == row_bytes + buffer.bank.nbytes
    assert buffer.bank.nbytes == buffer.bank.capacity * (N_PARAMS * 4 + 8 + 8)


def test_pickle_round_trip_keeps_bank_and_continues():
    buffer = PolicyReplayBuffer(50, FIELDS, N_PARAMS)
    for value in range(3):
        buffer.add(*episode(value, 7))
    restored = pickle.loads(pickle.dumps(buffer))
    assert restored.size() == buffer.size() and restored.n_policies == 3
    np.testing.assert_array_equal(restored.bank.get(restored.policy_ids[:21]), buffer.bank.get(buffer.policy_ids[:21]))
    for value in range(3, 20):
        restored.add(*episode(value, 7))
        check_consistent(restored)


def test_bank_rejects_bad_use():
    bank = PolicyBank(N_PARAMS)
    with pytest.raises(ValueError, match="n_refs"):
        bank.add(np.zeros(N_PARAMS), 0)
    policy_id = bank.add(np.zeros(N_PARAMS), 1)
    with pytest.raises(RuntimeError):
        bank.release(np.array([policy_id, policy_id]))
