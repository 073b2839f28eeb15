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


def check_index(buffer: PolicyReplayBuffer) -> None:
    """The per-policy bookkeeping of recency sampling agrees with a brute-force recomputation from the rows."""
    ids = buffer.policy_ids[: buffer.size()]
    held = np.unique(ids)
    # FIFO: the held policies are the newest ones, ages 1..M
    by_age = held[np.argsort(-buffer.bank.births[held])]
    np.testing.assert_array_equal(buffer.bank.n_added - buffer.bank.births[by_age], np.arange(1, len(held) + 1))
    np.testing.assert_array_equal(buffer._policies_of_age(np.arange(1, len(held) + 1)), by_age)
    for policy_id in held:
        n_rows = buffer.bank.ref_counts[policy_id]
        rows = buffer._policy_rows(np.full(n_rows, policy_id), np.arange(n_rows))
        np.testing.assert_array_equal(np.sort(rows), np.flatnonzero(ids == policy_id))


def reference_probabilities(buffer: PolicyReplayBuffer) -> np.ndarray:
    """Probability of each row under recency sampling, computed over all rows with ``np.unique``."""
    row_births = buffer.bank.births[buffer.policy_ids[: buffer.size()]]
    births, inverse, counts = np.unique(row_births, return_inverse=True, return_counts=True)
    policy_weight = (1.0 / (buffer.bank.n_added - births)) ** buffer.recency_exponent
    row_weight = (policy_weight / counts)[inverse]
    return row_weight / row_weight.sum()


def assert_samples_follow(buffer: PolicyReplayBuffer, probabilities: np.ndarray, n_samples: int = 200_000) -> None:
    """Chi-square test of sampled rows against ``probabilities``, at a level far below any flaky one."""
    indices = buffer.sample_indices(n_samples)
    assert indices.min() >= 0 and indices.max() < len(probabilities)
    counts = np.bincount(indices, minlength=len(probabilities))
    expected = n_samples * probabilities
    statistic = np.sum((counts - expected) ** 2 / expected)
    dof = len(probabilities) - 1
    assert statistic < dof + 6 * np.sqrt(2 * dof), f"chi-square {statistic:.1f} with {dof} degrees of freedom"


# Buffer size and episode lengths, added in order
RECENCY_LAYOUTS = {
    "not_full": (60, [5, 12, 3, 20]),
    # The 4th policy wraps around; the 1st keeps its last 5 rows
    "wrapped_partial_eviction": (50, [20, 15, 7, 18, 5]),
    # The 2nd policy keeps its last 30 rows from position 4 on (wrapping), then loses 9 of them
    "longer_than_buffer": (30, [4, 45, 6, 3]),
    "one_row_per_policy": (40, [1] * 90),
}


def recency_buffer(layout: str) -> PolicyReplayBuffer:
    buffer_size, lengths = RECENCY_LAYOUTS[layout]
    buffer = PolicyReplayBuffer(buffer_size, FIELDS, N_PARAMS, recency_exponent=1.1)
    for value, length in enumerate(lengths):
        buffer.add(*episode(value, length))
    return buffer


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


@pytest.mark.parametrize("layout", sorted(RECENCY_LAYOUTS))
def test_recency_sampling_matches_reference(layout):
    np.random.seed(0)
    buffer = recency_buffer(layout)
    check_index(buffer)
    assert_samples_follow(buffer, reference_probabilities(buffer))


def test_recency_layouts_cover_edge_cases():
    buffer = recency_buffer("wrapped_partial_eviction")
    oldest = buffer.policy_ids[buffer.pos]
    assert 0 < buffer.bank.ref_counts[oldest] < 20
    assert buffer.policy_ids[0] == buffer.policy_ids[buffer.size() - 1] != oldest
    buffer = recency_buffer("longer_than_buffer")
    assert buffer.n_policies == 3 and buffer.bank.ref_counts[buffer.policy_ids[buffer.pos]] == 21


def test_recency_sampling_with_random_episodes():
    np.random.seed(1)
    rng = np.random.default_rng(1)
    buffer = PolicyReplayBuffer(37, FIELDS, N_PARAMS, recency_exponent=0.7)
    for value in range(500):
        # Mostly short episodes, some longer than the buffer
        length = int(rng.integers(1, 80)) if value % 25 == 0 else int(rng.integers(1, 12))
        buffer.add(*episode(value, length))
        check_index(buffer)
        if value % 100 == 50:
            buffer = pickle.loads(pickle.dumps(buffer))
            check_index(buffer)
        if value % 50 == 0:
            assert_samples_follow(buffer, reference_probabilities(buffer), n_samples=50_000)


@pytest.mark.parametrize("layout", sorted(RECENCY_LAYOUTS))
def test_recency_pickle_round_trip(layout):
    np.random.seed(2)
    buffer = recency_buffer(layout)
    state = buffer.__getstate__()
    assert not set(PolicyReplayBuffer._DERIVED) & set(state)
    # The empty tail of a buffer that is not full is not pickled
    assert len(state["policy_ids"]) == buffer.size()
    restored = pickle.loads(pickle.dumps(buffer))
    check_index(restored)
    assert_samples_follow(restored, reference_probabilities(buffer))
    for value in range(100, 110):
        buffer.add(*episode(value, 4))
        restored.add(*episode(value, 4))
    np.testing.assert_array_equal(restored.policy_ids, buffer.policy_ids)
    check_index(restored)
    assert_samples_follow(restored, reference_probabilities(buffer))


@pytest.mark.parametrize("layout", sorted(RECENCY_LAYOUTS))
def test_recency_sampling_from_old_pickle(layout):
    np.random.seed(3)
    buffer = recency_buffer(layout)
    # As pickled before the per-policy bookkeeping: no derived fields, a row CDF reset to None
    state = pickle.loads(pickle.dumps({**buffer.__getstate__(), "_recency_cdf": None}))
    restored = PolicyReplayBuffer.__new__(PolicyReplayBuffer)
    restored.__setstate__(state)
    assert not hasattr(restored, "_recency_cdf")
    check_index(restored)
    assert_samples_follow(restored, reference_probabilities(buffer))
    restored.add(*episode(100, 7))
    check_consistent(restored)
    check_index(restored)
    assert_samples_follow(restored, reference_probabilities(restored))


def test_uniform_sampling_draws_are_unchanged():
    buffer = PolicyReplayBuffer(50, FIELDS, N_PARAMS)
    for value, length in enumerate([20, 15, 30]):
        buffer.add(*episode(value, length))
    np.random.seed(4)
    indices = buffer.sample_indices(64)
    np.random.seed(4)
    np.testing.assert_array_equal(indices, np.random.randint(0, 50, size=64))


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
