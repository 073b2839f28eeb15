"""Process-wide CPU settings under which small-network training runs about twice as fast."""

import ctypes
import sys

import torch as th

# mallopt() parameter numbers, from glibc's malloc.h
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3


def keep_freed_memory(trim_threshold: int = 256 * 2**20, mmap_threshold: int = 64 * 2**20) -> bool:
    """
    Ask glibc's malloc to keep freed memory instead of returning it to the OS. Every gradient step
    allocates and frees temporaries of several MB (a fingerprint of 32 policies at 512 probes is
    4 MB per layer); by default glibc gives them back and page-faults them in again on the next
    step, which costs about half of a critic step. The process then keeps up to ``trim_threshold``
    bytes of freed heap. No effect on systems without glibc.

    :param trim_threshold: Free bytes at the top of the heap kept before trimming
    :param mmap_threshold: Allocations from this size on are served by mmap (and unmapped on free)
    :return: Whether the settings were applied
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:
        return False
    return bool(libc.mallopt(_M_MMAP_THRESHOLD, mmap_threshold)) and bool(libc.mallopt(_M_TRIM_THRESHOLD, trim_threshold))


def configure_cpu_for_training() -> None:
    """
    Flush denormal floats to zero (without it a [512] * 3 critic step slows from about 5 to 11 ms
    after some training) and keep freed memory (see :func:`keep_freed_memory`).
    """
    th.set_flush_denormal(True)
    keep_freed_memory()
