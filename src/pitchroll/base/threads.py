"""Threads: pitchroll's own, and none of BLAS's on top of them.

pitchroll parallelises its large loops itself, block by block on the machine's cores
(betas of a sweep, wheels of a vehicle, sections of a road), with numpy releasing the
interpreter lock inside each block. A matrix product inside such a block would start
BLAS's own threads as well: more threads than cores, and OpenBLAS's idle threads spin
for a while after each product, taking the cores from the blocks still running (on two
cores, about 0.3 s of a 0.8 s beta sweep). :func:`blas_single` keeps BLAS to one thread
per caller while pitchroll's threads run, through ``threadpoolctl`` (the BLAS libraries
numpy and scipy load, whichever they are), and gives the previous setting back after.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def blas_single() -> Iterator[None]:
    """BLAS limited to one thread inside the block (pitchroll's threads do the rest).

    Examples
    --------
    >>> import numpy as np
    >>> with blas_single():
    ...     product = np.ones((300, 300)) @ np.ones((300, 2))
    >>> float(product[0, 0])
    300.0
    """
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        yield
