"""Clock alignment: a known device-clock offset injected into a simulated trial is recovered.

Tolerances: 0.5 ms (half the 1 ms control period) on the rigid synthetic trial, whose model
matches the reference exactly; 1 ms (one control period) on twin data, whose gearbox is elastic
and pads soft: over 216 twin trials (12 regions, 1000/3000/7000 rpm, both observers, 3 seeds,
offsets drawn in +-0.15 s) the largest error measured was 0.75 ms, RMS 0.13 ms.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from logs_synth import synth_trial  # noqa: E402

from iso15066_report.errors import AlignmentError  # noqa: E402
from iso15066_report.io import estimate_clock_offset, read_trial, write_trial  # noqa: E402
from iso15066_report.io.recordings import align  # noqa: E402
from iso15066_report.io.recordings.align import model_contact_torque  # noqa: E402
from iso15066_report.core.actuator.model import ActuatorParams  # noqa: E402
from scipy.signal import correlate  # noqa: E402
from iso15066_report.twin.scenario import TwinScenario  # noqa: E402
from iso15066_report.twin.trial import simulate_trial  # noqa: E402

TOLERANCE = 0.5e-3  # [s] half a control period (rigid synthetic trial)
TWIN_TOLERANCE = 1.0e-3  # [s] one control period (twin: elastic gearbox, soft pads)


def _estimate(trial, **kwargs):
    return estimate_clock_offset(
        trial.t, trial.motor_position, trial.motor_torque, trial.force_t, trial.force, trial.actuator, **kwargs
    )


@pytest.mark.parametrize("offset", [-0.2, -0.04, 0.0, 0.0123, 0.035, 0.08, 0.3])
def test_injected_offset_is_recovered_on_the_rigid_synthetic_trial(offset):
    trial = synth_trial(duration=1.5, clock_offset=offset, seed=3)
    assert _estimate(trial).offset == pytest.approx(offset, abs=TOLERANCE)


@pytest.mark.parametrize(
    ("region", "speed_rpm", "offset", "observer"),
    [
        ("chest", 3000.0, -0.069, "simple"),
        ("abdomen", 6000.0, 0.045, "hosm"),
        ("hands", 1500.0, 0.012, "hosm"),
        ("face", 3000.0, 0.14, "simple"),  # re-impacts of similar shape: the pattern decides
    ],
)
def test_injected_offset_is_recovered_on_twin_data(tmp_path, region, speed_rpm, offset, observer):
    # The virtual twin (elastic gearbox, Hunt-Crossley pad, current and force noise, online
    # observer in the loop) with a known device clock offset, written and read as a campaign would be.
    scenario = TwinScenario(body_region=region, speed_rpm=speed_rpm, clock_offset=offset, online_observer=observer)
    trial = simulate_trial(scenario)
    path = write_trial(trial, tmp_path, "x", "ros2-mcap")[0]
    read = read_trial(path)
    assert read.clock_offset == pytest.approx(offset, abs=TWIN_TOLERANCE)
    # Resampled onto the control clock, the force matches the true contact torque / lever arm.
    true_force = trial.truth.contact_torque / trial.actuator.lever_arm
    aligned = read.force_on_control_clock
    peak = int(np.argmax(true_force))
    assert aligned[peak] == pytest.approx(true_force[peak], rel=0.02)  # noise 0.5 N of ~250 N


def test_motion_in_the_negative_direction_aligns_too():
    # Mirror the trial (negative angles and torques): the model torque is negative, the
    # force still positive in compression; the offset is unchanged.
    trial = synth_trial(duration=1.5, clock_offset=0.02)
    mirrored = trial.replace(motor_position=-trial.motor_position, motor_torque=-trial.motor_torque)
    assert _estimate(mirrored).offset == pytest.approx(0.02, abs=TOLERANCE)


def test_model_contact_torque_reproduces_the_pad_torque():
    # Eq. 16 solved for tau_d on the rigid synthetic trial equals the pad torque F l while the
    # pad is loaded, within 3 % of the peak. Excluded: 20 ms after first contact (the pad's
    # damping force steps in) and from 20 ms before the retract (the motor torque steps):
    # second differences smear steps over a few samples.
    trial = synth_trial(duration=1.5, clock_offset=0.0, force_noise=0.0)
    tau = model_contact_torque(trial.t, trial.motor_position, trial.motor_torque, trial.actuator)
    pad = np.interp(trial.t, trial.force_t, trial.force) * trial.actuator.lever_arm
    onset = trial.t[np.argmax(pad > 0)]
    retract = trial.t[np.argmax(pad)]
    loaded = (trial.t > onset + 0.02) & (trial.t < retract - 0.02)
    assert loaded.sum() > 100
    assert np.max(np.abs(tau[loaded] - pad[loaded])) < 0.03 * pad.max()


def test_offset_beyond_the_search_bound_is_an_alignment_error():
    trial = synth_trial(duration=1.5, clock_offset=0.3)
    with pytest.raises(AlignmentError, match=r"best offset -?100\.0 ms lies on the edge of the search window \+-100 ms"):
        _estimate(trial, max_offset=0.1)


def test_force_unrelated_to_the_motion_is_an_alignment_error():
    # The device recorded another impact shape (a slow bump) than the controller felt.
    trial = synth_trial(duration=1.5, clock_offset=0.0)
    bump = 200.0 * np.exp(-0.5 * ((trial.force_t - 0.7) / 0.15) ** 2) * np.sin(40 * trial.force_t) ** 2
    with pytest.raises(AlignmentError, match=r"cannot align the device clock"):
        _estimate(trial.replace(force=bump), min_correlation=0.9)


def _scores_by_three_correlations(t, reference, force_t, force, max_offset, min_overlap=0.5):
    """correlation_by_offset as first written: whole-array grids, three FFT correlations
    (scipy.signal.correlate), sliding sums of the whole running sum."""
    def correlate_valid(x, y):
        return correlate(x, y, mode="valid", method="fft")

    def sliding(values, length):
        sums = np.concatenate([[0.0], np.cumsum(values)])
        return sums[length:] - sums[:-length]

    period = float(np.median(np.diff(t)))
    steps = int(round(max_offset / period))
    length = int((force_t[-1] - force_t[0]) / period) + 1
    grid = force_t[0] + period * np.arange(length)
    template = np.interp(grid, force_t, force)
    ref_times = grid[0] + period * np.arange(-steps, steps + length)
    inside = ((ref_times >= t[0]) & (ref_times <= t[-1])).astype(np.float64)
    ref = np.interp(ref_times, t, reference) * inside
    n = sliding(inside, length)
    s_t, s_tt = correlate_valid(inside, template), correlate_valid(inside, template**2)
    s_r, s_rr = sliding(ref, length), sliding(ref**2, length)
    s_tr = correlate_valid(ref, template)
    with np.errstate(divide="ignore", invalid="ignore"):
        cov = s_tr - s_t * s_r / n
        var_t = s_tt - s_t**2 / n
        var_r = s_rr - s_r**2 / n
        scores = cov / np.sqrt(var_t * var_r)
    valid = (n >= min_overlap * length) & (var_t > 0) & (var_r > 0) & np.isfinite(scores)
    return period * (np.arange(scores.size) - steps), np.where(valid, scores, 0.0)


def _impacts_record(duration, offset, seed):
    """Hand-made record: a 1 kHz control clock with 1 % jitter, a reference of impacts from
    0.6 s every 3 s (Gaussian bumps of 20-60 ms) and a 2 kHz device record of the same
    impacts, its clock ``offset`` [s] behind, with 1 % noise."""
    rng = np.random.default_rng(seed)
    t = np.cumsum(1e-3 * (1.0 + 0.01 * rng.uniform(-1.0, 1.0, int(duration * 1000))))
    force_t = np.arange(int((duration - 0.3) * 2000)) * 5e-4 + 0.1
    centres = np.arange(0.6, duration - 0.5, 3.0)
    widths = rng.uniform(0.02, 0.06, centres.size)

    def impacts(x):
        out = np.zeros_like(x)
        for c, w in zip(centres, widths):
            near = np.abs(x - c) < 6 * w
            out[near] += np.exp(-0.5 * ((x[near] - c) / w) ** 2)
        return out

    force = 250.0 * impacts(force_t + offset) + 2.5 * rng.normal(size=force_t.size)
    return t, 40.0 * impacts(t), force_t, force


@pytest.mark.parametrize("duration, offset", [(1.5, 0.035), (20.0, -0.2), (140.0, 0.0123)])
def test_correlation_by_offset_has_the_bits_of_three_correlations(duration, offset):
    # The alignment's correlation against the whole-array formula written out here: equal
    # bits, so the offsets and correlations of every report are those of the formula. The
    # device record starts 0.1 s after the control record and ends 0.2 s before it (the inside
    # indicator cuts both ends at the large offsets).
    t, reference, force_t, force = _impacts_record(duration, offset, seed=int(duration))
    for max_offset in (0.5, 0.05):
        got = align.correlation_by_offset(t, reference, force_t, force, max_offset)
        expected = _scores_by_three_correlations(t, reference, force_t, force, max_offset)
        assert np.array_equal(got[0], expected[0]) and np.array_equal(got[1], expected[1])
        best = int(np.argmax(got[1]))
        assert got[0][best] == pytest.approx(offset, abs=1e-3) or max_offset < abs(offset)


def test_model_contact_torque_in_place_has_the_bits_of_the_whole_expression():
    # Eq. 16 solved for tau_d term by term in place against the expression written at once,
    # on 70,000 samples (two chunks of the derivatives) of a jittered clock.
    rng = np.random.default_rng(7)
    actuator = ActuatorParams()
    t = np.cumsum(1e-3 * (1.0 + 0.01 * rng.uniform(-1.0, 1.0, 70_000)))
    position = 50.0 * np.sin(0.3 * t) + 1e-3 * rng.normal(size=t.size)
    torque = rng.normal(size=t.size)
    i = actuator.gear_ratio
    theta = position / i
    omega = np.gradient(position, t)
    friction = actuator.viscous_friction * omega + actuator.coulomb_friction * np.sign(omega)
    expected = (i * torque - actuator.reflected_inertia * np.gradient(np.gradient(theta, t), t)
                - actuator.gravity_torque * np.sin(theta) - i * friction)
    assert np.array_equal(model_contact_torque(t, position, torque, actuator), expected)
