"""The C allocator's part in a run: one place for how freed memory is kept or given back.

:func:`give_back_freed_memory` returns what is free at once, where a step is over and its
memory is not needed again (the profile reader's blocks). :func:`keep_freed_blocks` keeps
freed blocks of a few MiB for reuse, for the command line's beta sweep only (measured
there). Elsewhere than glibc both do nothing.

glibc's own thresholds are otherwise left as they are, on purpose. Fixing them for every
command line process (``mallopt``: arrays up to 16 MiB from the heap, 128 MiB of freed heap kept)
was tried for issue 21 and measured, whole ``pitchroll`` processes, peak RSS and CPU time
(medians of 5-10 runs on two shared cores, 22 Dec 2026): the 100-value beta sweep of
``benchmarks/bench_sweep.py`` took 13,000-15,000 fewer page faults and 0.02-0.05 s less
CPU of about 1 s, its wall time within the noise, but its peak rose by 19-23 MiB (from
208-212 to 231 MiB); ``pitchroll analyze`` of 2^20 samples x 2 tracks rose by 3-8 MiB (its
lead-in boundary 0.09 s less system time); only at 2^22 samples with the lead-in boundary
did the peak fall (82 MB). ``analyze``'s peak is bounded (4x the sample bytes, issue 14)
and must not rise for a speed-up, and smaller thresholds cost it what they saved (16 MiB
kept: ``analyze``'s lead-in run 1.7 times the page faults of glibc's defaults and its
closed run 6 MiB more). Part of the rise is glibc's arena of each thread, each keeping its
own freed memory (a sweep runs on several threads): with one arena (``MALLOC_ARENA_MAX=1``)
the sweep's peak rose by 5 MiB. The beta sweep, whose own blocks are a few MiB and which
has no bound of its memory but its grid's, takes the smaller setting of
:func:`keep_freed_blocks`: 7 MiB more of 190 MiB for a seventh of its time (measured, with
the statistics' and the check's later changes that took its peak from 212 to 190 MiB).
"""

from __future__ import annotations

import ctypes
from typing import Any

#: :func:`keep_freed_blocks`: blocks up to this size from the heap, not a fresh mapping
#: [bytes]...
BLOCK_MMAP_THRESHOLD_BYTES = 8 << 20
#: ... and free memory at the heap's top kept up to this size [bytes].
BLOCK_TRIM_THRESHOLD_BYTES = 16 << 20
# glibc's mallopt parameters (malloc.h)
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3


def _libc_function(name: str) -> Any:
    """A function of the process's C library by name, or None (not glibc, or Windows)."""
    try:
        return getattr(ctypes.CDLL(None), name)  # the process's own symbols: libc's
    except (OSError, AttributeError, TypeError):
        return None


def keep_freed_blocks() -> bool:
    """Keep freed blocks of a few MiB for reuse in this process (glibc's ``mallopt``); True
    if set, False where the C library is not glibc. For the command line's beta sweep alone.

    A beta sweep makes and frees the same few sizes of block hundreds of times: its
    lift-off check's spectra and histories and numpy's own scratch in each of its transform
    calls (4-8 MiB a call at 2^18 samples), which glibc hands back to the kernel at each
    ``free`` and takes again, zeroed page by page, at the next. With blocks up to
    :data:`BLOCK_MMAP_THRESHOLD_BYTES` from the heap and up to
    :data:`BLOCK_TRIM_THRESHOLD_BYTES` of freed heap kept, the 100-value sweep of
    ``benchmarks/bench_sweep.py`` took 40,000 page faults instead of 96,000 and 0.55-0.59 s
    instead of 0.65-0.68 s (best and median of 8 whole processes, 22 Dec 2026), its peak
    190 to 197 MiB. Not for the lead-in boundary, whose blocks of spectra (30 MiB at 2^18
    samples) pass the threshold: fixed (glibc's own adapts) it faulted twice as often and
    took 2.29 s against 1.86 s; nor for ``analyze``, whose arrays pass it at 2^20 samples
    (its lead-in run faulted twice as often and ran 10 % slower). Both settings at once,
    always: fixing one alone turns glibc's adaptive threshold off and every block is a
    fresh mapping again (twice the faults, measured).

    Examples
    --------
    >>> keep_freed_blocks() in (True, False)
    True
    """
    mallopt = _libc_function("mallopt")
    if mallopt is None:
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    mallopt.restype = ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, BLOCK_MMAP_THRESHOLD_BYTES)
                and mallopt(_M_TRIM_THRESHOLD, BLOCK_TRIM_THRESHOLD_BYTES))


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
