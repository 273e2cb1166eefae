"""Cycles of strain histories and their damage: ASTM E1049 rainflow and Miner's rule.

Cycle counting (R1)
    Each passage's strain history at a road position (its turning points, zero at both ends,
    :mod:`pitchroll.pavement.strain_map`) is counted by rainflow (ASTM E1049-85, Sec. 5.4.4,
    as the maintained `rainflow <https://github.com/iamlikeme/rainflow>`_ library implements
    it): full cycles and half cycles, each with its range. A lone axle counts one cycle of its
    peak strain; a tandem's two peaks p_1 <= p_2 with the valley v between them count a cycle
    of p_2 and one of p_1 - v, what they are.
Damage (R2)
    Miner's rule: a cycle of strain range e does 1 / N(e) of the damage that fails the
    pavement, N the transfer function (:mod:`pitchroll.pavement.transfer`); a history's damage
    is the sum over its cycles, half cycles counting half.

Rainflow's decisions depend only on the order of a history's values (which is larger, which
equal): its reversals are sign changes of successive differences and its range comparisons
``|x3 - x2| < |x2 - x1|``, between alternating turning points, are comparisons of x3 with x1.
Histories of the same length whose values stand in the same order (the same dense ranks,
ties included) therefore give the same cycles as index pairs. :func:`history_damage` counts one
history of each order with the library and applies its index pairs to all the others at once:
the library's answer for every history, at the cost of one count per distinct order.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import rainflow
from numba import njit, prange
from numpy.typing import NDArray

from pitchroll.base.caches import compiled_cache_for
from pitchroll.pavement.transfer import PowerLaw

FArray = NDArray[np.float64]

compiled_cache_for(__file__)  # numba's cache needs a writable folder (base.caches)

#: A cycle table: (start indices, end indices, counts), each (n_cycles,).
Cycles = tuple[NDArray[np.int64], NDArray[np.int64], FArray]


def cycles(history: Any) -> Cycles:
    """Rainflow cycles of one history, (R1): for each cycle the indices of its two turning
    points in `history` and its count (1 for a full cycle, 0.5 for a half cycle).

    Examples
    --------
    A tandem's peaks 1 and 2 with the valley 0.5 between them: a full cycle from 1 to 0.5
    and the two halves of the cycle from 0 to 2 (ASTM E1049, Sec. 5.4.4):

    >>> start, end, count = cycles([0.0, 1.0, 0.5, 2.0, 0.0])
    >>> sorted(zip(start.tolist(), end.tolist(), count.tolist()))
    [(0, 3, 0.5), (1, 2, 1.0), (3, 4, 0.5)]
    """
    found = [(int(i1), int(i2), float(c)) for _, _, c, i1, i2 in
             rainflow.extract_cycles(np.asarray(history, dtype=float).tolist())]
    if not found:
        return (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0))
    a, b, c = zip(*found, strict=True)
    return (np.asarray(a, np.int64), np.asarray(b, np.int64), np.asarray(c, float))


def _dense_ranks(values: FArray) -> NDArray[np.int64]:
    """Dense ranks of each row's values (ties share a rank), by insertion sort."""
    n, k = values.shape
    ranks = np.empty((n, k), np.int64)
    for i in prange(n):
        order = np.empty(k, np.int64)
        for j in range(k):
            order[j] = j
        for j in range(1, k):  # insertion sort of the row's indices by value
            o = order[j]
            v = values[i, o]
            q = j - 1
            while q >= 0 and values[i, order[q]] > v:
                order[q + 1] = order[q]
                q -= 1
            order[q + 1] = o
        r = 0
        ranks[i, order[0]] = 0
        for j in range(1, k):
            if values[i, order[j]] != values[i, order[j - 1]]:
                r += 1
            ranks[i, order[j]] = r
    return ranks


def _damage(values: FArray, order: NDArray[np.int64], i1: NDArray[np.int64],
            i2: NDArray[np.int64], count: FArray, coefficient: float,
            exponent: float) -> FArray:  # pragma: no cover - compiled
    n = values.shape[0]
    out = np.zeros(n)
    for i in prange(n):
        o = order[i]
        total = 0.0
        for c in range(i1.shape[1]):
            w = count[o, c]
            if w == 0.0:
                break
            r = abs(values[i, i1[o, c]] - values[i, i2[o, c]])
            if r > 0.0:
                total += w * r ** exponent
        out[i] = total / coefficient
    return out


def _pack(ranks: NDArray[np.int64], bits: int, per_word: int,
          words: int) -> NDArray[np.int64]:  # pragma: no cover - compiled
    """Each row's ranks packed `per_word` to a 63-bit word, `bits` bits each: equal rows,
    equal words (exactly)."""
    n, k = ranks.shape
    out = np.zeros((n, words), np.int64)
    for i in prange(n):
        for j in range(k):
            w = j // per_word
            out[i, w] = (out[i, w] << bits) | ranks[i, j]
    return out


#: Fewer rows than this run on one thread (a parallel region's start costs more).
PARALLEL_ROWS = 8192
_SERIAL = {f.__name__: njit(cache=True)(f) for f in (_dense_ranks, _damage, _pack)}
_PARALLEL = {f.__name__: njit(parallel=True, cache=True)(f) for f in (_dense_ranks, _damage,
                                                                      _pack)}


def _compiled(name: str, rows: int) -> Any:
    return (_PARALLEL if rows >= PARALLEL_ROWS else _SERIAL)[name]


def _orders(histories: FArray) -> tuple[NDArray[np.int64], NDArray[np.int64], list[Any]]:
    """The distinct orders of the rows: (first row of each, each row's order, the keys)."""
    ranks = _compiled("_dense_ranks", len(histories))(np.ascontiguousarray(histories))
    k = histories.shape[1]
    bits = max(1, int(k - 1).bit_length())
    per_word = 63 // bits
    words = -(-k // per_word)
    packed = _compiled("_pack", len(ranks))(ranks, bits, per_word, words)
    # neighbouring road positions mostly share their order: sort one row of each run
    starts = np.flatnonzero(np.concatenate([[True], np.any(packed[1:] != packed[:-1],
                                                           axis=1)]))
    heads = packed[starts]
    if words == 1:
        unique, first, inverse = np.unique(heads[:, 0], return_index=True,
                                           return_inverse=True)
        keys: list[Any] = [(k, int(u)) for u in unique]
    else:
        order = np.lexsort(heads.T[::-1])
        rows = heads[order]
        new = np.ones(len(rows), dtype=bool)
        new[1:] = np.any(rows[1:] != rows[:-1], axis=1)
        inverse = np.empty(len(rows), np.int64)
        inverse[order] = np.cumsum(new) - 1
        first = order[new]
        keys = [(k, rows[j].tobytes()) for j in np.flatnonzero(new)]
    lengths = np.diff(np.append(starts, len(packed)))
    return starts[first], np.repeat(inverse.ravel(), lengths), keys


def history_damage(histories: Any, law: PowerLaw,
                   cache: dict[Any, Cycles] | None = None) -> FArray:
    """Miner's damage of each history, (R1)-(R2).

    Parameters
    ----------
    histories : array_like, shape (n, K)
        n histories of K values each (turning points) [-].
    law : PowerLaw
        The transfer function: a cycle of range e does e^b / A (:meth:`PowerLaw.damage`).
    cache : dict, optional
        Cycles of orders already counted (kept across calls: the same vehicle type at other
        speeds repeats them).

    Returns
    -------
    ndarray, shape (n,)
        The sum over each history's cycles of count x damage(range) [-].

    Examples
    --------
    With N = e^-2 the tandem above does 0.5^2 + 2^2 = 4.25; a lone axle of peak 2 does
    2^2 = 4; the same history scaled by 2 does 2^2 times as much:

    >>> law = PowerLaw("square law", coefficient=1.0, exponent=2.0)
    >>> history_damage([[0.0, 1.0, 0.5, 2.0, 0.0], [0.0, 0.0, 0.0, 2.0, 0.0],
    ...                 [0.0, 2.0, 1.0, 4.0, 0.0]], law).tolist()
    [4.25, 4.0, 17.0]
    """
    h = np.ascontiguousarray(np.atleast_2d(np.asarray(histories, dtype=float)))
    n, k = h.shape
    if n == 0 or k < 2:
        return np.zeros(n)
    store: dict[Any, Cycles] = {} if cache is None else cache
    first, inverse, keys = _orders(h)
    tables = []
    for row, key in zip(first, keys, strict=True):
        if key not in store:
            store[key] = cycles(h[row])
        tables.append(store[key])
    width = max(1, max(t[0].size for t in tables))
    i1 = np.zeros((len(tables), width), np.int64)
    i2 = np.zeros((len(tables), width), np.int64)
    count = np.zeros((len(tables), width))
    for j, (a, b, c) in enumerate(tables):
        i1[j, :a.size], i2[j, :b.size], count[j, :c.size] = a, b, c
    return np.asarray(_compiled("_damage", n)(h, inverse.astype(np.int64), i1, i2, count,
                              float(law.coefficient), float(law.exponent)), dtype=float)
