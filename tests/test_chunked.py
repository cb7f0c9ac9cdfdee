"""Chunk-by-chunk numerics (:mod:`iso15066_report.numerics.chunked`) give the very bits of the
whole-array numpy call each replaces: a long trial's alignment and validation must not change
a number because their temporaries shrank. Records span several chunks (the chunk boundaries
fall inside them) and end on a partial chunk; the short ones have fewer samples than a chunk."""

from __future__ import annotations

import numpy as np
import pytest

from iso15066_report.numerics import chunked
from iso15066_report.numerics.chunked import CHUNK

RNG = np.random.default_rng(13)
LENGTHS = [2, 3, 7, 1000, CHUNK - 1, CHUNK, CHUNK + 1, CHUNK + 2, 3 * CHUNK + 77]


def _jittered_times(n: int, period: float = 1e-3) -> np.ndarray:
    """Sample times of a 1 kHz clock with 2 % period jitter (non-uniform spacing)."""
    return 12.5 + np.cumsum(period * (1.0 + 0.02 * RNG.uniform(-1.0, 1.0, n)))


@pytest.mark.parametrize("n", LENGTHS)
def test_gradient_equals_numpy_gradient_on_jittered_and_uniform_clocks(n: int) -> None:
    f = np.cumsum(RNG.normal(size=n)) + 1e-3 * RNG.normal(size=n)
    t = _jittered_times(n)
    assert np.array_equal(chunked.gradient(f, t), np.gradient(f, t))
    uniform = 0.25 * np.arange(n, dtype=np.float64)  # exact spacing: numpy's scalar branch
    assert np.array_equal(chunked.gradient(f, uniform), np.gradient(f, uniform))
    nested = chunked.gradient(chunked.gradient(f, t), t)  # the alignment's acceleration
    assert np.array_equal(nested, np.gradient(np.gradient(f, t), t))


@pytest.mark.parametrize("n", LENGTHS[1:])
def test_interp_on_grid_equals_interp_on_the_materialised_grid(n: int) -> None:
    # Both branches of np.interp: more sample points than grid points (slopes computed per
    # point) and fewer (slopes precomputed); the grid overhangs both ends (left/right values).
    for points in (3 * n, max(2, n // 3)):
        xp = np.sort(RNG.uniform(0.0, 1.0, points))
        fp = RNG.normal(size=points)
        step, first = 1.1 / n, -n // 20
        grid = xp[0] + step * np.arange(first, first + n)
        expected = np.interp(grid, xp, fp) * ((grid >= 0.1) & (grid <= 0.9)).astype(np.float64)
        got = chunked.interp_on_grid(xp[0], step, first, n, xp, fp,
                                     lambda x: ((x >= 0.1) & (x <= 0.9)).astype(np.float64))
        assert np.array_equal(got, expected)


@pytest.mark.parametrize("n", LENGTHS)
def test_sliding_sums_equal_differences_of_the_whole_running_sum(n: int) -> None:
    values = RNG.normal(size=n) * 10.0 ** RNG.integers(-3, 4, n)  # magnitudes that round
    for length in sorted({1, 2, n // 2 + 1, n - 1, n} - {0}):
        sums = np.concatenate([[0.0], np.cumsum(values)])
        assert np.array_equal(chunked.sliding_sums(values, length), sums[length:] - sums[:-length])
        squares = np.concatenate([[0.0], np.cumsum(values**2)])
        assert np.array_equal(chunked.sliding_sums(values, length, np.square),
                              squares[length:] - squares[:-length])
    with pytest.raises(ValueError, match="1 <= length"):
        chunked.sliding_sums(values, n + 1)


def test_first_index_finds_the_first_hit_across_chunks() -> None:
    values = np.zeros(3 * CHUNK + 5)
    assert chunked.first_index(lambda v: v != 0.0, values) is None
    for hit in (0, CHUNK - 1, CHUNK, 2 * CHUNK + 3, values.size - 1):
        marked = values.copy()
        marked[hit] = 1.0
        marked[-1] = 1.0  # a later hit never wins
        assert chunked.first_index(lambda v: v != 0.0, marked) == hit


def test_differences_slice_like_numpy_diff() -> None:
    t = _jittered_times(2 * CHUNK + 9)
    lazy = chunked.Differences(t)
    whole = np.diff(t)
    assert lazy.shape == whole.shape
    for part in (slice(0, CHUNK), slice(CHUNK, 2 * CHUNK), slice(2 * CHUNK, 3 * CHUNK)):
        assert np.array_equal(lazy[part], whole[part])
    assert chunked.first_index(lambda d: d > 1.019e-3, lazy) == int(
        np.flatnonzero(whole > 1.019e-3)[0])
