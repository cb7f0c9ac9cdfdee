"""Linear filtering without importing ``scipy.signal``: the few functions the package uses,
computed exactly as scipy 1.17 computes them (bit-identical results, tested).

``import scipy.signal`` costs 0.7-0.9 s (it wraps and re-documents every function it exports,
and imports scipy.stats); the analysis of a trial uses four of its functions:

- :func:`butter_lowpass` = ``scipy.signal.butter(order, wn)`` (prototype poles
  ``-exp(i pi m / 2N)``, pre-warping ``4 tan(pi wn / 2)``, bilinear transform with fs = 2,
  ``zpk2tf``);
- :func:`lfilter` = ``scipy.signal.lfilter(b, a, x, zi=zi)`` (direct form II transposed, the
  recursion of scipy's C loop in its order of operations, as a :mod:`.jit` kernel);
- :func:`filtfilt` = ``scipy.signal.filtfilt(b, a, x)`` (odd extension by 3 max(len(a),
  len(b)) samples, ``lfilter_zi`` steady state, forward and backward pass);
- :func:`correlate_valid` = ``scipy.signal.correlate(x, y, mode="valid", method="fft")``
  (real FFTs of the next 5-smooth length; numpy's and scipy's pocketfft give equal bits);
  :func:`correlation_fft_size` and :func:`valid_part` are its two halves, for a caller that
  reuses one spectrum in several correlations.
"""

from __future__ import annotations

import numpy as np

from .jit import kernel


@kernel
def _direct_form_2(b: np.ndarray, a: np.ndarray, x: np.ndarray, z: np.ndarray,
                   y: np.ndarray, backward: bool) -> None:
    """y = filter(b, a, x) from state ``z`` (updated in place); ``b``, ``a`` normalised by
    a[0] and zero-padded to one length n >= 2, ``z`` of length n - 1 (scipy's ``filt``).
    ``backward``: x is read from its last sample to its first (the output too); ``y`` may be
    ``x`` itself (each sample is read before its output is written)."""
    n = b.shape[0]
    m = x.shape[0]
    for i in range(m):
        k = m - 1 - i if backward else i
        xk = x[k]
        yk = z[0] + b[0] * xk
        y[k] = yk
        for j in range(1, n - 1):
            z[j - 1] = z[j] + xk * b[j] - yk * a[j]
        z[n - 2] = xk * b[n - 1] - yk * a[n - 1]


def _normalised(b: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``b``, ``a`` zero-padded to one length and divided by a[0], as scipy's C loop does."""
    b = np.asarray(b, dtype=np.float64)
    a = np.asarray(a, dtype=np.float64)
    n = max(a.size, b.size)
    if a.size < 2 or a[0] == 0.0:
        raise ValueError("lfilter: a needs at least 2 coefficients and a[0] != 0")
    bz = np.zeros(n)
    az = np.zeros(n)
    bz[: b.size] = b
    az[: a.size] = a
    a0 = az[0]
    bz /= a0
    az /= a0
    return bz, az


def lfilter(b: np.ndarray, a: np.ndarray, x: np.ndarray,
            zi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``scipy.signal.lfilter(b, a, x, zi=zi)`` for 1-D float64 ``x`` and ``len(a) >= 2``:
    the output and the final state."""
    bz, az = _normalised(b, a)
    x = np.ascontiguousarray(x, dtype=np.float64)
    z = np.array(zi, dtype=np.float64).reshape(bz.size - 1)
    y = np.empty_like(x)
    _direct_form_2(bz, az, x, z, y, False)
    return y, z


def butter_lowpass(order: int, wn: float) -> tuple[np.ndarray, np.ndarray]:
    """``scipy.signal.butter(order, wn)``: digital Butterworth low-pass, ``0 < wn < 1`` the
    cutoff as a fraction of the Nyquist frequency; numerator and denominator (a[0] = 1)."""
    if not 0.0 < wn < 1.0:
        raise ValueError(f"Digital filter critical frequencies must be 0 < Wn < 1, got {wn}")
    m = np.arange(-order + 1, order, 2, dtype=np.float64)
    poles = -np.exp(1j * np.pi * m / (2 * order))  # buttap: no zeros, gain 1
    warped = float(2 * 2.0 * np.tan(np.pi * np.float64(wn) / 2.0))
    poles = warped * poles  # lp2lp_zpk
    gain = 1.0 * warped**order
    fs2 = 2.0 * 2.0  # bilinear_zpk with fs = 2: the zeros at infinity move to -1
    zeros_z = -np.ones(order)
    poles_z = (fs2 + poles) / (fs2 - poles)
    gain_z = gain * np.real(np.prod(fs2 - np.zeros(0)) / np.prod(fs2 - poles))
    b = np.multiply(np.asarray(gain_z, dtype=np.float64).reshape(1), _poly(zeros_z))
    return b, _poly(poles_z)


def _poly(roots: np.ndarray) -> np.ndarray:
    """scipy.signal's ``_polyutils.poly``: coefficients of prod (x - root), real when the
    roots come in conjugate pairs."""
    a = np.ones((1,), dtype=roots.dtype)
    one = np.ones_like(roots[0])
    for root in roots:
        a = np.convolve(a, np.stack((one, -root)), mode="full")
    if np.iscomplexobj(a):
        r = np.asarray(roots, dtype=np.complex128)
        if np.all(np.sort(np.imag(r)) == np.sort(np.imag(np.conj(r)))):
            a = np.asarray(np.real(a), copy=True)
    return a


def filtfilt(b: np.ndarray, a: np.ndarray, x: np.ndarray, offset: float | None = None
             ) -> np.ndarray:
    """``scipy.signal.filtfilt(b, a, x)`` (``padtype="odd"``, ``method="pad"``) for 1-D
    float64 ``x`` longer than 3 max(len(a), len(b)) samples; with ``offset``,
    ``filtfilt(b, a, x - offset)`` (the difference is written straight into the padded copy).
    Both passes run in place on the padded copy: one array of the input's length besides the
    input (scipy holds four)."""
    x = np.asarray(x, dtype=np.float64)
    edge = 3 * max(len(a), len(b))
    n = x.shape[0]
    if n <= edge:
        raise ValueError(f"The length of the input vector x must be greater than padlen, "
                         f"which is {edge}.")
    y = np.empty(n + 2 * edge)
    middle = y[edge : edge + n]
    if offset is None:
        middle[...] = x
    else:
        np.subtract(x, offset, out=middle)
    y[:edge] = 2 * middle[0:1] - middle[edge:0:-1]  # odd extension at both ends
    y[edge + n :] = 2 * middle[-1:] - middle[-2 : -(edge + 2) : -1]
    zi = _lfilter_zi(b, a)
    bz, az = _normalised(b, a)
    state = np.array(zi * y[0:1], dtype=np.float64).reshape(bz.size - 1)
    _direct_form_2(bz, az, y, state, y, False)  # forward, from the steady state at y[0]
    state = np.array(zi * y[-1:], dtype=np.float64).reshape(bz.size - 1)
    _direct_form_2(bz, az, y, state, y, True)  # backward, from the steady state at y[-1]
    return y[edge:-edge]


def _lfilter_zi(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """``scipy.signal.lfilter_zi``: the state of the filter's steady step response."""
    b = np.atleast_1d(np.asarray(b))
    a = np.atleast_1d(np.asarray(a))
    while a.shape[0] > 1 and a[0] == 0.0:
        a = a[1:]
    if a[0] != 1.0:
        b = b / a[0]
        a = a / a[0]
    n = max(a.shape[0], b.shape[0])
    if a.shape[0] < n:
        a = np.concatenate((a, np.zeros(n - a.shape[0], dtype=a.dtype)))
    elif b.shape[0] < n:
        b = np.concatenate((b, np.zeros(n - b.shape[0], dtype=b.dtype)))
    companion = np.zeros((n - 1, n - 1), dtype=np.result_type(a, 1.0))
    companion[0, :] = -a[1:] / (1.0 * a[0:1])  # scipy.linalg.companion(a)
    companion[np.arange(1, n - 1), np.arange(0, n - 2)] = 1
    i_minus_a = np.asarray(np.eye(n - 1) - companion.T, dtype=np.result_type(a, b))
    return np.linalg.solve(i_minus_a, b[1:] - a[1:] * b[0])


def next_fast_len_real(n: int) -> int:
    """``scipy.fft.next_fast_len(n, real=True)``: the smallest 2^i 3^j 5^k >= n."""
    if n <= 6:
        return max(n, 1)
    best = 2 * n  # a power of two lies in [n, 2n)
    f5 = 1
    while f5 < best:
        f35 = f5
        while f35 < best:
            f = f35
            while f < n:
                f *= 2
            best = min(best, f)
            f35 *= 3
        f5 *= 5
    return best


def correlate_valid(in1: np.ndarray, in2: np.ndarray) -> np.ndarray:
    """``scipy.signal.correlate(in1, in2, mode="valid", method="fft")`` of real 1-D arrays,
    ``in1`` at least as long as ``in2``."""
    in1 = np.asarray(in1, dtype=np.float64)
    kernel2 = np.asarray(in2, dtype=np.float64)[::-1]
    if in1.shape[0] < kernel2.shape[0]:
        raise ValueError("correlate_valid: in1 must be at least as long as in2")
    if in1.size == 0 or kernel2.size == 0:
        return np.asarray([])
    if in1.size == 1 or kernel2.size == 1:  # scipy drops length-1 axes: a plain product
        return in1 * kernel2
    size = correlation_fft_size(in1.shape[0], kernel2.shape[0])
    product = np.fft.rfft(in1, size)
    np.multiply(product, np.fft.rfft(kernel2, size), out=product)
    return valid_part(product, in1.shape[0], kernel2.shape[0])


def correlation_fft_size(n1: int, n2: int) -> int:
    """The FFT length of :func:`correlate_valid` for inputs of ``n1 >= n2 >= 2`` samples."""
    return next_fast_len_real(n1 + n2 - 1)


def valid_part(product: np.ndarray, n1: int, n2: int, out: np.ndarray | None = None
               ) -> np.ndarray:
    """The ``n1 - n2 + 1`` valid lags of :func:`correlate_valid` from the product of the two
    spectra (``rfft(in1, size) * rfft(in2[::-1], size)``, size
    :func:`correlation_fft_size`); ``out``: a float64 buffer of ``size`` samples for the
    inverse transform (a spectrum no longer needed, viewed as float64)."""
    full = n1 + n2 - 1
    size = correlation_fft_size(n1, n2)
    ret = np.fft.irfft(product, size, out=None if out is None else out[:size])[:full]
    valid = n1 - n2 + 1
    start = (full - valid) // 2
    return ret[start : start + valid].copy()


def median_step(t: np.ndarray) -> float:
    """``float(np.median(np.diff(t)))`` (e.g. the sample period [s] of sample times ``t``),
    partitioning the differences in place: no copy of them for the median."""
    return float(np.median(np.diff(t), overwrite_input=True))
