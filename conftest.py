import pytest
import torch


@pytest.fixture(autouse=True, scope="session")
def one_torch_thread():
    """Tiny networks run fastest on one thread, and parallel test workers do not oversubscribe."""
    torch.set_num_threads(1)
