"""The C allocator's part in a run: one place for how freed memory is kept or given back.

A pitchroll run makes and frees arrays of the same few sizes again and again (a block of
a sweep's spectra, the FFT's own scratch in every transform call, a block's temporaries).
glibc's malloc hands such arrays (above 128 KiB) back to the kernel at each ``free`` and
takes fresh pages at the next ``malloc``, which the kernel zeroes page by page: on the
benchmark's beta sweep, 58,000 page faults and 0.2 s of system time in the lift-off check
alone, against 9,600 faults with freed arrays kept for reuse. :func:`keep_freed_arrays`
sets its two thresholds once, for the command line's process: arrays up to
:data:`MMAP_THRESHOLD_BYTES` come from the heap and freed memory stays there up to
:data:`TRIM_THRESHOLD_BYTES` (both must be set: fixing only one turns glibc's adaptive
threshold off and every large array is a fresh mapping again). The peak a run holds is
unchanged: memory is reused, not added. :func:`give_back_freed_memory` returns what is free
at once, where a step is over and its memory is not needed again (the profile reader's
blocks). Elsewhere than glibc both do nothing.
"""

from __future__ import annotations

import ctypes
from typing import Any

#: Arrays up to this size come from the heap, not a fresh mapping [bytes].
MMAP_THRESHOLD_BYTES = 16 << 20
#: Free memory at the heap's top kept for reuse up to this size [bytes].
TRIM_THRESHOLD_BYTES = 128 << 20
# glibc's mallopt parameters (malloc.h)
_M_TRIM_THRESHOLD = -1
_M_MMAP_THRESHOLD = -3


def _libc_function(name: str) -> Any:
    """A function of the process's C library by name, or None (not glibc, or Windows)."""
    try:
        return getattr(ctypes.CDLL(None), name)  # the process's own symbols: libc's
    except (OSError, AttributeError, TypeError):
        return None


def keep_freed_arrays() -> bool:
    """Keep freed arrays for reuse in this process (module docstring); True if set.

    Examples
    --------
    >>> keep_freed_arrays() in (True, False)  # False where the C library is not glibc
    True
    """
    mallopt = _libc_function("mallopt")
    if mallopt is None:
        return False
    mallopt.argtypes = [ctypes.c_int, ctypes.c_int]
    mallopt.restype = ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)
                and mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))


def give_back_freed_memory() -> None:
    """Return the heap's free pages to the system now (glibc's ``malloc_trim``; nothing
    elsewhere): freed memory a step does not need again (the reader's blocks: 1 x the
    sample bytes at 2^20 samples, benchmarks/bench_memory.py)."""
    trim = _libc_function("malloc_trim")
    if trim is None:
        return
    trim.argtypes = [ctypes.c_size_t]
    trim(0)
