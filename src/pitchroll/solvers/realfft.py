"""Real FFTs written over their own input: the memory-lean transforms of the spectral method.

A real record of even length ``n = 2N`` and its half spectrum (``N + 1`` complex values,
``n + 2`` reals) fit in the same buffer. :func:`rfft_inplace` turns the first ``n`` reals of
a buffer of ``n + 2`` into the half spectrum, :func:`irfft_inplace` turns a half spectrum
back into its record, both through one complex transform of length ``N`` done in place
(numpy's pocketfft with ``out`` set to its input) and a pass that pairs bin ``k`` with bin
``N - k``. A 2^22-sample track then needs no second track-sized array for its spectrum,
nor the spectrum a second one for its history: the working set of the spectral solver is
the profile, one buffer and the FFT's own scratch (issue 14, bounded memory).

The split of one real transform into a half-length complex one is the textbook one
(e.g. Press et al., *Numerical Recipes*, 3rd ed., section 12.3.2): with
``z[m] = x[2m] + i x[2m+1]`` and ``Z = DFT_N(z)``, the transforms of the even and odd
samples are ::

    E[k] = (Z[k] + conj(Z[N - k])) / 2,    O[k] = (Z[k] - conj(Z[N - k])) / (2 i),

and ``X[k] = E[k] + W^k O[k]`` with ``W = exp(-2 pi i / n)``; for the pair,
``X[N - k] = conj(E[k] - W^k O[k])``. The inverse runs the same relations backwards. The
results equal ``numpy.fft.rfft`` / ``irfft`` to rounding (tests/test_realfft.py); like
``irfft``, the inverse ignores the imaginary parts of bins 0 and N.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
CArray = NDArray[np.complex128]

#: Bin pairs handled per block of the pairing pass (bounds its temporaries).
BLOCK_BINS = 1 << 13


def _check(buffer: NDArray[np.generic], n: int, what: str) -> None:
    if n < 2 or n % 2:
        raise ValueError(f"{what}: the record length must be even and >= 2, got {n}")
    if buffer.ndim != 1 or not buffer.flags.c_contiguous or not buffer.flags.writeable:
        raise ValueError(f"{what}: the buffer must be one writeable contiguous row")


def rfft_inplace(buffer: Array, n: int) -> CArray:
    """The half spectrum of ``buffer[:n]``, written over `buffer`.

    Parameters
    ----------
    buffer : ndarray of float64, shape (m,), m >= n + 2, contiguous, writeable
        The record in its first `n` values; overwritten.
    n : int
        Record length, even [samples].

    Returns
    -------
    ndarray of complex128, shape (n // 2 + 1,)
        ``numpy.fft.rfft(record)``, a view of `buffer`.

    Examples
    --------
    numpy's transform, in place; and back:

    >>> record = np.random.default_rng(0).standard_normal(64)
    >>> buffer = np.zeros(66)
    >>> buffer[:64] = record
    >>> spectrum = rfft_inplace(buffer, 64)
    >>> bool(np.allclose(spectrum, np.fft.rfft(record), rtol=0, atol=1e-12))
    True
    >>> bool(np.allclose(irfft_inplace(spectrum, 64), record, rtol=0, atol=1e-12))
    True
    """
    _check(buffer, n, "rfft_inplace")
    if buffer.size < n + 2:
        raise ValueError(f"rfft_inplace: the buffer needs n + 2 = {n + 2} values, "
                         f"has {buffer.size}")
    half = n // 2
    spectrum = buffer[: n + 2].view(np.complex128)
    z = spectrum[:half]
    np.fft.fft(z, out=z)
    z0 = z[0]
    spectrum[0], spectrum[half] = z0.real + z0.imag, z0.real - z0.imag
    _pair_bins(spectrum, n, -1)
    return spectrum


def _pair_bins(spectrum: CArray, n: int, sign: int) -> None:
    """The pass that pairs bin k with bin N - k (k = 1 .. N // 2), in place, in blocks.

    With ``e = (u_k + conj(u_{N-k})) / 2`` and ``d = c_k (u_k - conj(u_{N-k})) / 2``, bin k
    becomes ``e + d`` and bin N - k ``conj(e - d)``, where ``c_k = sign i exp(sign 2 pi i k /
    n)``: forward (sign -1) from Z to X, ``E + W^k O``; inverse (sign +1) from X to Z,
    ``E + i O``.
    """
    half = n // 2
    last = half // 2  # bins 1 .. half // 2 pair with half - 1 .. half - half // 2
    for a in range(1, last + 1, BLOCK_BINS):
        b = min(a + BLOCK_BINS, last + 1)
        uk = spectrum[a:b].copy()
        uj = np.conj(spectrum[half - b + 1 : half - a + 1][::-1])
        even = 0.5 * (uk + uj)
        d = 0.5 * (uk - uj)
        d *= sign * 1j * np.exp(sign * 2j * np.pi / n * np.arange(a, b))
        spectrum[a:b] = even + d
        spectrum[half - b + 1 : half - a + 1] = np.conj(even - d)[::-1]


def irfft_inplace(spectrum: CArray, n: int) -> Array:
    """The record of half spectrum `spectrum`, written over it.

    Parameters
    ----------
    spectrum : ndarray of complex128, shape (n // 2 + 1,), contiguous, writeable
        The half spectrum (as from ``numpy.fft.rfft``); overwritten.
    n : int
        Record length, even [samples].

    Returns
    -------
    ndarray of float64, shape (n,)
        ``numpy.fft.irfft(spectrum, n)``, a view of `spectrum`'s memory.
    """
    _check(spectrum, n, "irfft_inplace")
    half = n // 2
    if spectrum.size != half + 1:
        raise ValueError(f"irfft_inplace: a record of {n} samples has {half + 1} bins, "
                         f"got {spectrum.size}")
    x0, xn = spectrum[0].real, spectrum[half].real
    _pair_bins(spectrum, n, +1)
    spectrum[0] = complex(0.5 * (x0 + xn), 0.5 * (x0 - xn))
    z = spectrum[:half]
    np.fft.ifft(z, out=z)
    return spectrum.view(np.float64)[:n]


#: Safety factor of :func:`history_bound` against rounding: a row is checked by transform
#: unless its bound lies below ``(1 - LIFT_BOUND_MARGIN)`` times the static load, far more
#: than the relative error of a single-precision transform (about 1e-6 at 2^22 samples),
#: so a row skipped would have been found free of lift-off by the transform too.
LIFT_BOUND_MARGIN = 1e-3


def history_bound(spectra: NDArray[np.complexfloating], n: int) -> Array:
    """An upper bound of ``max |numpy.fft.irfft(row, n)|`` for each row of `spectra`, from
    the spectrum alone (no transform).

    The inverse real transform of a half spectrum ``X`` is
    ``x_j = (X_0 + 2 sum_{0<k<n/2} Re(X_k e^{2 pi i jk/n}) + X_{n/2} (-1)^j) / n``
    (the Nyquist term for even n only; numpy's ``irfft`` normalisation), so by the
    triangle inequality ``|x_j| <= (|X_0| + 2 sum_{0<k<n/2} |X_k| + |X_{n/2}|) / n`` for
    every sample j. Bins past ``n // 2`` are dropped, as ``irfft`` drops them.

    Parameters
    ----------
    spectra : ndarray, shape (..., m), complex
        Half spectra (single or double precision).
    n : int
        Record length of the transform [samples].

    Returns
    -------
    ndarray of float64, shape (...)
        The bound, in the units of the records.
    """
    half = n // 2
    rows = spectra[..., : half + 1]
    mag = np.abs(rows)
    total = 2.0 * np.sum(mag, axis=-1, dtype=np.float64) - mag[..., 0]
    if n % 2 == 0 and rows.shape[-1] == half + 1:
        total -= mag[..., half]  # the Nyquist bin enters once, as bin 0
    return np.asarray(total / n, dtype=np.float64)


#: Bins of the first look at each row's bound in :func:`rows_to_transform`.
PREFIX_BINS = 1 << 13


def rows_to_transform(spectra: NDArray[np.complexfloating], n: int,
                      threshold_N: NDArray[np.float64]) -> NDArray[np.intp]:
    """Rows whose :func:`history_bound` reaches `threshold_N`: those that need a transform.

    A row whose first :data:`PREFIX_BINS` bins alone (bin 0 left out) reach the threshold
    reaches it with all its bins, every term of the bound being >= 0: the rest of its bound
    is not summed. The others get the whole bound. A row whose bound lies well above the
    threshold (as a row that lifts off usually has) is then decided, at 2^18 samples, after a
    sixteenth of its bins.
    """
    k = min(PREFIX_BINS, n // 2)
    return decided_rows(spectra[:, :k], lambda r: spectra[r], n, threshold_N)


def decided_rows(head: NDArray[np.complexfloating], row: Any, n: int,
                 threshold_N: NDArray[np.float64]) -> NDArray[np.intp]:
    """:func:`rows_to_transform` of rows given as their first bins `head` (k, K) and a
    function `row` giving row r's whole half spectrum when its first bins do not decide
    (for rows formed on demand, as a sweep's sums and differences are)."""
    threshold = np.asarray(threshold_N, dtype=np.float64)
    prefix = 2.0 * np.sum(np.abs(head[:, 1:]), axis=-1, dtype=np.float64) / n
    surely = prefix >= threshold
    for r in np.flatnonzero(~surely):
        surely[r] = history_bound(row(r)[None], n)[0] >= threshold[r]
    return np.flatnonzero(surely)


def lift_off_shares(spectra: NDArray[np.complexfloating], n: int, first: NDArray[np.int64],
                    stop: int, static_N: NDArray[np.float64], *,
                    work: NDArray[np.float32] | None = None) -> Array:
    """Share of each row's window ``[first, stop)`` in which static load plus the force of
    half spectrum `spectra` is <= 0 (wheel lift-off of a linear answer).

    Rows whose :func:`history_bound` lies below the static load (by
    :data:`LIFT_BOUND_MARGIN`) cannot lift off anywhere: their share is 0 without a
    transform. The others are transformed in single precision (ample to tell a total load
    <= 0: a sample is misjudged only if its total load lies within about 1e-7 of the
    largest dynamic force from zero) and their samples counted; ``hist <= -static`` in
    single precision is the same test as ``hist + static <= 0`` (the sum of two numbers
    within a factor 2 of each other is exact: Sterbenz).

    Parameters
    ----------
    spectra : ndarray, shape (k, m), complex
        One half spectrum of the dynamic force per row [N].
    n : int
        Record length [samples].
    first : ndarray of int, shape (k,)
        First sample of each row's window.
    stop : int
        End of every window (the measured samples) [samples].
    static_N : ndarray, shape (k,)
        Static load of each row [N].
    work : ndarray of float32, shape (>= k, n), optional
        Room for the histories, reused by a caller that checks block after block (a fresh
        array is zeroed page by page by the kernel each time); one is made if not given.

    Returns
    -------
    ndarray, shape (k,)
        The share of the window with lift-off [-].
    """
    static = np.asarray(static_N, dtype=np.float64)
    out = np.zeros(spectra.shape[0])
    need = rows_to_transform(spectra, n, (1.0 - LIFT_BOUND_MARGIN) * static)
    if need.size == 0:
        return out
    # rows by groups of bounded size: the working set is a few single-precision histories
    step = max(1, (1 << 22) // max(n, 1))
    if work is not None:
        step = min(step, work.shape[0])
    limit = -static.astype(np.float32)
    for lo in range(0, need.size, step):
        rows = need[lo : lo + step]
        part = spectra[rows] if rows.size < spectra.shape[0] else spectra
        part = part.astype(np.complex64, copy=False)
        if work is None:
            hist = np.fft.irfft(part, n=n, axis=-1)
        else:
            hist = np.fft.irfft(part, n=n, axis=-1, out=work[: rows.size])  # type: ignore[arg-type]
        for j, r in enumerate(rows):
            window = hist[j, int(first[r]) : stop]
            if window.size:
                out[r] = np.count_nonzero(window <= limit[r]) / window.size
        del hist
    return out
