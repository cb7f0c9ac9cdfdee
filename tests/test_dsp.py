"""The scipy.signal functions the analysis needs, computed without importing scipy.signal
(:mod:`iso15066_report.numerics.dsp`), and the numba-on-demand kernels (:mod:`iso15066_report.numerics.jit`):
both must give the very bits scipy and numba give (the report's numbers must not depend on
which path ran, nor on how many trials a process analysed before)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.fft
import scipy.signal

from iso15066_report.numerics import dsp, jit

from iso15066_report.observers import kernels as observer_kernels
from iso15066_report.actuator.model import ActuatorParams
from iso15066_report.observers.estimators import ObserverParams, _lowpass_gain

RNG = np.random.default_rng(15066)


@pytest.fixture
def python_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every kernel call of the test runs as plain Python (a fresh process's budget)."""
    monkeypatch.setattr(jit, "PYTHON_BUDGET", 10**12)
    monkeypatch.setattr(jit, "_spent", 0)


@pytest.fixture
def compiled_path(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every kernel call of the test runs numba-compiled (the budget spent)."""
    monkeypatch.setattr(jit, "_spent", jit.PYTHON_BUDGET)


def test_next_fast_len_is_scipys_5_smooth_length() -> None:
    for n in [*range(1, 2000), 4097, 10007, 65537, 123457, 600001]:
        assert dsp.next_fast_len_real(n) == scipy.fft.next_fast_len(n, True), n


@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_butter_lowpass_equals_scipy_bit_for_bit(order: int) -> None:
    # The alignment's cutoffs (40 Hz at 1 and 2 kHz, 0.8 Nyquist) and random ones.
    for wn in [0.08, 0.04, 0.8, *RNG.uniform(1e-3, 0.999, 100)]:
        b, a = dsp.butter_lowpass(order, float(wn))
        b_ref, a_ref = scipy.signal.butter(order, wn)
        assert np.array_equal(b, b_ref) and np.array_equal(a, a_ref), (order, wn)
        assert b.dtype == b_ref.dtype == a.dtype == np.float64


@pytest.mark.parametrize("path", ["python_path", "compiled_path"])
def test_filtfilt_and_lfilter_equal_scipy_bit_for_bit(path: str,
                                                      request: pytest.FixtureRequest) -> None:
    request.getfixturevalue(path)
    for wn in [0.08, 0.04, *RNG.uniform(1e-3, 0.999, 20)]:
        b, a = scipy.signal.butter(2, wn)
        x = 10.0 * RNG.normal(size=int(RNG.integers(10, 4000))) + RNG.normal()
        assert np.array_equal(dsp.filtfilt(b, a, x), scipy.signal.filtfilt(b, a, x)), wn
    for gain in RNG.uniform(1e-5, 0.5, 20):  # the simple DOB's first-order low-pass
        x = RNG.normal(size=int(RNG.integers(1, 4000)))
        y, z = dsp.lfilter([gain], [1.0, gain - 1.0], x, [(1.0 - gain) * x[0]])
        y_ref, z_ref = scipy.signal.lfilter([gain], [1.0, gain - 1.0], x,
                                            zi=[(1.0 - gain) * x[0]])
        assert np.array_equal(y, y_ref) and np.array_equal(z, z_ref), gain


def test_filtfilt_of_an_offset_record_equals_scipy_on_the_difference() -> None:
    # The alignment filters force - median(force) with the difference written into the
    # padded copy (no third record-length array): scipy's filtfilt of the difference.
    b, a = scipy.signal.butter(2, 0.04)
    for n in (10, 11, 4000, 70001):
        x = 300.0 * RNG.random(n) + RNG.normal()
        offset = float(np.median(x))
        assert np.array_equal(dsp.filtfilt(b, a, x, offset), scipy.signal.filtfilt(b, a, x - offset))


def test_filtfilt_rejects_a_record_shorter_than_its_padding() -> None:
    b, a = scipy.signal.butter(2, 0.1)
    with pytest.raises(ValueError, match="padlen, which is 9"):
        dsp.filtfilt(b, a, np.ones(9))


def test_fft_correlation_equals_scipy_bit_for_bit() -> None:
    for _ in range(100):
        n1 = int(RNG.integers(1, 6000))
        n2 = int(RNG.integers(1, n1 + 1))
        x, y = RNG.normal(size=n1), RNG.normal(size=n2)
        expected = scipy.signal.correlate(x, y, mode="valid", method="fft")
        got = dsp.correlate_valid(x, y)
        assert got.shape == expected.shape == (n1 - n2 + 1,)
        assert np.array_equal(got, expected), (n1, n2)


def _observer_args(name: str, n: int) -> tuple[tuple, tuple]:
    """A noisy ramp-and-hold log through both observers' kernel signatures."""
    act, obs = ActuatorParams(), ObserverParams()
    position = np.cumsum(np.clip(RNG.normal(0.5, 1.0, n), 0.0, None)) * 1e-3 * act.gear_ratio
    torque = 0.05 * np.sin(np.arange(n) * 1e-3) + RNG.normal(0.0, 0.002, n)
    model = (1e-3, act.gear_ratio, act.reflected_inertia, act.viscous_friction,
             act.coulomb_friction, act.gravity_torque)
    gains = ((_lowpass_gain(obs.lowpass_cutoff, 1e-3),) if name == "simple" else
             (obs.luenberger_l1, obs.luenberger_l2, obs.hosm_gain, obs.hosm_alpha1,
              obs.hosm_alpha2, obs.hosm_alpha3))
    return (position, torque, *model, *gains, float(position[0])), (np.empty(n), np.empty(n))


@pytest.mark.parametrize("name", ["simple", "hosm"])
def test_observer_kernel_python_and_numba_give_the_same_bits(name: str) -> None:
    # The same function run by CPython and compiled by numba (no fastmath): equal bits, so a
    # short campaign (plain Python) and a long one (numba) report the same numbers.
    kernel = getattr(observer_kernels, f"{name}_kernel")
    args, (estimate, velocity) = _observer_args(name, 20_000)
    kernel.py_func(*args, estimate, velocity)
    compiled_estimate, compiled_velocity = np.empty_like(estimate), np.empty_like(velocity)
    kernel.compiled()(*args, compiled_estimate, compiled_velocity)
    assert np.array_equal(estimate, compiled_estimate)
    assert np.array_equal(velocity, compiled_velocity)
    assert np.abs(estimate).max() > 0.0  # a real signal, not zeros on both sides


def test_kernels_run_as_python_until_the_budget_is_spent(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(jit, "PYTHON_BUDGET", 25_000)
    monkeypatch.setattr(jit, "_spent", 0)
    calls: list[str] = []
    kernel = jit.Kernel(observer_kernels.simple_kernel.py_func)
    monkeypatch.setattr(kernel, "py_func", lambda *a: calls.append("python"))
    monkeypatch.setattr(kernel, "_compiled", None)
    monkeypatch.setattr(kernel, "compiled", lambda: lambda *a: calls.append("compiled"))
    big, small = np.zeros(10_000), np.zeros(1_000)
    for array in (big, big, big, small):  # 10k + 10k fit in 25k; the third 10k does not
        kernel(array)
    assert calls == ["python", "python", "compiled", "compiled"]  # once paid, always compiled
    assert jit._spent == 25_000


def test_correlation_from_shared_spectra_equals_scipy_bit_for_bit() -> None:
    # The alignment takes each spectrum once into a buffer and reuses it: the valid lags of the
    # product, inverted into another spectrum's buffer, are scipy's correlate(..., "fft").
    for n1, n2 in [(2, 2), (7, 3), (5000, 4000), (70000, 69001)]:
        x, y = RNG.normal(size=n1), RNG.normal(size=n2)
        size = dsp.correlation_fft_size(n1, n2)
        spectrum = np.fft.rfft(x, size)
        kernel = np.fft.rfft(y[::-1], size)
        np.multiply(spectrum, kernel, out=spectrum)
        got = dsp.valid_part(spectrum, n1, n2, out=kernel.view(np.float64))
        expected = scipy.signal.correlate(x, y, mode="valid", method="fft")
        assert np.array_equal(got, expected), (n1, n2)


def test_median_step_is_the_median_of_the_differences() -> None:
    for n in (2, 3, 10, 1001, 1002):
        t = np.cumsum(RNG.uniform(0.5, 1.5, n))
        before = t.copy()
        assert dsp.median_step(t) == float(np.median(np.diff(t)))
        assert np.array_equal(t, before)  # the times themselves are not reordered
