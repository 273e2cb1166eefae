"""The C allocator's part in a run: one place for giving freed memory back.

:func:`give_back_freed_memory` returns what is free at once, where a step is over and its
memory is not needed again (the profile reader's blocks). Elsewhere than glibc it does
nothing.

glibc's own thresholds are left as they are, on purpose. Fixing them for the command
line's process (``mallopt``: arrays up to 16 MiB from the heap, 128 MiB of freed heap kept)
was tried for issue 21 and measured, whole ``pitchroll`` processes, peak RSS and CPU time
(medians of 5-10 runs on two shared cores, 22 Dec 2026): the 100-value beta sweep of
``benchmarks/bench_sweep.py`` took 13,000-15,000 fewer page faults and 0.02-0.05 s less
CPU of about 1 s, its wall time within the noise, but its peak rose by 19-23 MiB (from
208-212 to 231 MiB); ``pitchroll analyze`` of 2^20 samples x 2 tracks rose by 3-8 MiB (its
lead-in boundary 0.09 s less system time); only at 2^22 samples with the lead-in boundary
did the peak fall (82 MB). A peak must not rise for a speed-up, and smaller thresholds cost
what they saved (16 MiB kept: the sweep's peak within its noise, but ``analyze``'s lead-in
run 1.7 times the page faults of glibc's defaults and its closed run 6 MiB more). Part of
the rise is glibc's arena of each thread, each keeping its own freed memory (a sweep runs on
several threads): with one arena (``MALLOC_ARENA_MAX=1``) the sweep's peak rose by 5 MiB.
"""

from __future__ import annotations

import ctypes
from typing import Any


def _libc_function(name: str) -> Any:
    """A function of the process's C library by name, or None (not glibc, or Windows)."""
    try:
        return getattr(ctypes.CDLL(None), name)  # the process's own symbols: libc's
    except (OSError, AttributeError, TypeError):
        return None


def give_back_freed_memory() -> None:
    """Return the heap's free pages to the system now (glibc's ``malloc_trim``; nothing
    elsewhere): freed memory a step does not need again (the reader's blocks: 1 x the
    sample bytes at 2^20 samples, benchmarks/bench_memory.py).

    Examples
    --------
    >>> give_back_freed_memory()  # at any time: only free pages go
    """
    trim = _libc_function("malloc_trim")
    if trim is None:
        return
    trim.argtypes = [ctypes.c_size_t]
    trim(0)
