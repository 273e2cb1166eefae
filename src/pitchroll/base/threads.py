"""Threads: pitchroll's own, and none of BLAS's on top of them.

pitchroll parallelises its large loops itself, block by block on the machine's cores
(betas of a sweep, wheels of a vehicle, sections of a road), with numpy releasing the
interpreter lock inside each block. A matrix product inside such a block would start
BLAS's own threads as well: more threads than cores, and OpenBLAS's idle threads spin
for a while after each product, taking the cores from the blocks still running (on two
shared cores, 0.03-0.05 s of a 0.4-0.5 s beta sweep in one process, best of 4).
:func:`blas_single` keeps BLAS to one thread while pitchroll's threads run, through
``threadpoolctl`` (the BLAS libraries numpy and scipy load, whichever they are), and gives
the previous setting back after.

BLAS's thread count is one setting of the whole process, not of a thread: a product's
last bits depend on it (OpenBLAS splits a product by threads; a beta sweep's statistics
differ by up to 2e-15 relative with one BLAS thread or two), and a caller that runs sweeps from
several threads at once must neither see it restored under a sweep still running nor
find it left at one thread after all of them. So the limit is counted: the first
:func:`blas_single` to enter sets it, the last to leave (in whichever thread) gives the
previous setting back. (threadpoolctl 3.8 lets only one "controlling" thread change
OpenBLAS's shared pool and silently ignores the others: that claim is let go after each
change, under this module's lock, so the thread that leaves last can restore the setting.)
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

_LOCK = threading.Lock()
_HELD: list[Any] = []  # the one limiter while any blas_single is open
_DEPTH = [0]  # blas_single blocks open, over all threads


@contextmanager
def blas_single() -> Iterator[None]:
    """BLAS limited to one thread inside the block (pitchroll's threads do the rest); the
    previous setting back when the last block open in any thread ends (module docstring).

    Examples
    --------
    >>> import numpy as np
    >>> with blas_single():
    ...     product = np.ones((300, 300)) @ np.ones((300, 2))
    >>> float(product[0, 0])
    300.0
    """
    from threadpoolctl import threadpool_limits

    with _LOCK:
        if _DEPTH[0] == 0:
            _let_go()
            _HELD.append(threadpool_limits(limits=1, user_api="blas"))
            _let_go()
        _DEPTH[0] += 1
    try:
        yield
    finally:
        with _LOCK:
            _DEPTH[0] -= 1
            if _DEPTH[0] == 0:
                _let_go()
                _HELD.pop().restore_original_limits()
                _let_go()


def _let_go() -> None:
    """Release threadpoolctl's claim of OpenBLAS's pool for one thread (3.8 and later;
    before, any thread may set it and there is nothing to release)."""
    import threadpoolctl

    clear = getattr(getattr(threadpoolctl, "OpenBLASController", None),
                    "clear_controlling_thread", None)
    if clear is not None:
        clear(force=True)
