"""Whole-record numpy operations computed chunk by chunk, with the very bits of the whole-array
call: a 600 s record's temporaries stay the size of a chunk instead of the record's.

Why the bits are the same: every function here is elementwise (or needs one neighbour on each
side), and numpy's elementwise ``+ - * /`` and comparisons round each element on its own (IEEE
754), whatever the length of the array they run over. Sums and medians, whose result depends on
the order of the whole array, are not chunked here. Tests compare each function with the numpy
call it replaces (``array_equal``).

- :func:`first_index`: the first index where a predicate holds (``np.flatnonzero(pred(x))[0]``),
  of an array or of :class:`Differences` (``np.diff(t)`` one slice at a time);
- :func:`gradient`: ``np.gradient(f, t)`` (second-order central differences inside, first-order
  one-sided at both ends, spacing from the sample times);
- :func:`interp_on_grid`: ``np.interp(x0 + step * np.arange(first, first + count), xp, fp)``;
- :func:`sliding_sums`: ``s[length:] - s[:-length]`` of the running sum
  ``s = concatenate([0], cumsum(values))``, keeping of ``s`` only the entries it needs (a running
  sum is sequential, ``s[k+1] = s[k] + values[k]``, so chunk by chunk with the sum so far
  carried into the next chunk's first element is the very same sequence of additions).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

CHUNK = 1 << 16
"""Samples per chunk: 512 kB per float64 temporary, small against a long record, large
enough that numpy's per-call overhead (a few us) stays below 1 % of the work."""


class Differences:
    """``np.diff(t)``, computed per slice: ``Differences(t)[i:j]`` is ``np.diff(t)[i:j]``
    (for :func:`first_index`, which only slices)."""

    def __init__(self, t: np.ndarray) -> None:
        self._t = t
        self.shape = (t.shape[0] - 1,)

    def __getitem__(self, part: slice) -> np.ndarray:
        start, stop, _ = part.indices(self.shape[0])
        return np.diff(self._t[start : stop + 1])


def first_index(predicate: Callable[[np.ndarray], np.ndarray],
                values: "np.ndarray | Differences") -> int | None:
    """The first index ``i`` with ``predicate(values)[i]`` true, else None.

    ``predicate`` is elementwise (maps a chunk to a boolean array of its length)."""
    for start in range(0, values.shape[0], CHUNK):
        hits = np.flatnonzero(predicate(values[start : start + CHUNK]))
        if hits.size:
            return start + int(hits[0])
    return None


def gradient(f: np.ndarray, t: np.ndarray) -> np.ndarray:
    """``np.gradient(f, t)`` of 1-D float64 ``f`` at sample times ``t`` (at least 2 samples).

    Inside: ``a f[k-1] + b f[k] + c f[k+1]`` with the non-uniform-spacing weights
    ``a = -dx2 / (dx1 (dx1 + dx2))``, ``b = (dx2 - dx1) / (dx1 dx2)``,
    ``c = dx1 / (dx2 (dx1 + dx2))`` (``dx1``, ``dx2`` the spacings before and after ``k``), or
    ``(f[k+1] - f[k-1]) / (2 dx)`` when every spacing is the same; at the ends
    ``(f[1] - f[0]) / dx[0]`` and ``(f[-1] - f[-2]) / dx[-1]`` (numpy's ``edge_order=1``).
    """
    f = np.asarray(f, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)
    n = f.shape[0]
    if n < 2 or t.shape != f.shape:
        raise ValueError("gradient: f and t of one length, at least 2 samples")
    first_dx = t[1] - t[0]
    uniform = first_index(lambda d: d != first_dx, Differences(t)) is None
    out = np.empty_like(f)
    for start in range(1, n - 1, CHUNK):  # out[k] for k in [start, stop)
        stop = min(start + CHUNK, n - 1)
        if uniform:
            out[start:stop] = (f[start + 1 : stop + 1] - f[start - 1 : stop - 1]) / (2.0 * first_dx)
            continue
        dx = np.diff(t[start - 1 : stop + 1])
        dx1, dx2 = dx[:-1], dx[1:]
        a = -(dx2) / (dx1 * (dx1 + dx2))
        b = (dx2 - dx1) / (dx1 * dx2)
        c = dx1 / (dx2 * (dx1 + dx2))
        out[start:stop] = (a * f[start - 1 : stop - 1] + b * f[start:stop]
                           + c * f[start + 1 : stop + 1])
    dx_0 = first_dx
    dx_n = t[-1] - t[-2] if not uniform else first_dx
    out[0] = (f[1] - f[0]) / dx_0
    out[-1] = (f[-1] - f[-2]) / dx_n
    return out


def interp_on_grid(x0: float, step: float, first: int, count: int, xp: np.ndarray,
                   fp: np.ndarray, weights: Callable[[np.ndarray], np.ndarray] | None = None,
                   out: np.ndarray | None = None) -> np.ndarray:
    """``np.interp(x, xp, fp)`` at ``x = x0 + step * np.arange(first, first + count)``, times
    ``weights(x)`` when given (an elementwise function of the grid), without the grid itself
    (into ``out``, of ``count`` samples, when given)."""
    out = np.empty(count) if out is None else out
    for start in range(0, count, CHUNK):
        stop = min(start + CHUNK, count)
        x = x0 + step * np.arange(first + start, first + stop)
        values = np.interp(x, xp, fp)
        if weights is not None:
            values *= weights(x)
        out[start:stop] = values
    return out


def sliding_sums(values: np.ndarray, length: int,
                 transform: Callable[[np.ndarray], np.ndarray] | None = None) -> np.ndarray:
    """Sums of every ``length`` consecutive elements of ``values`` (of ``transform(values)``,
    an elementwise function, when given), as the differences of the running sum
    ``s = concatenate([0], cumsum(values))``: ``s[length:] - s[:-length]``, ``1 <= length <=
    len(values)``. Only the ``2 (len(values) - length + 1)`` entries of ``s`` that the
    differences use are kept."""
    n = values.shape[0]
    count = n - length + 1
    if not 1 <= length <= n:
        raise ValueError("sliding_sums: 1 <= length <= len(values)")
    kept = np.empty(2 * count)  # s[0:count], then s[length:length + count]
    kept[0] = 0.0
    total = 0.0
    for start in range(0, n, CHUNK):  # s[start + 1 : stop + 1]
        stop = min(start + CHUNK, n)
        chunk = values[start:stop]
        chunk = transform(chunk) if transform is not None else chunk.copy()
        if start:
            chunk[0] = total + chunk[0]
        np.cumsum(chunk, out=chunk)
        total = chunk[-1]
        _keep(kept, chunk, start + 1, 0, count)
        _keep(kept[count:], chunk, start + 1, length, count)
    return kept[count:] - kept[:count]


def _keep(kept: np.ndarray, sums: np.ndarray, first: int, lo: int, count: int) -> None:
    """Copy ``s[lo : lo + count]`` of the running sums ``s[first : first + len(sums)]``."""
    a, b = max(first, lo), min(first + sums.shape[0], lo + count)
    if a < b:
        kept[a - lo : b - lo] = sums[a - first : b - first]
