"""Is the measurement plausible? Checks only this product can make.

A trial file can pass every format check and still be wrong: a clipped force, a force in lbf
read as N, a tare offset, a force file paired with another trial's control file, a commanded
speed that is not the speed the encoder saw, a device too slow for the impact. Each finding is
a :class:`~iso15066_report.assessment.record.PlausibilityFlag` on the trial, with the figure that shows
it; :func:`~.plausibility_verdicts.apply_flags` turns every check of a flagged trial that would
PASS into NOT ASSESSED (a FAIL stays a FAIL: the conservative side), so the trial leaves the
force-speed fit and the campaign cannot PASS (blocker ``implausible_measurement``).

Independent estimate: the rigid model of Eq. 16 (the disturbance the observers estimate,
without the simple DOB's low-pass) gives the contact torque from the encoder and the motor
torque alone, :func:`~iso15066_report.io.recordings.align.model_contact_torque`. The measured force times
the lever arm must match it up to a factor near 1 (:data:`MAX_MODEL_FACTOR`).

Each flag carries its figures, not a sentence (the report words it,
:mod:`iso15066_report.report.finding_words`). Tolerances (module constants):
"""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from . import metrics
from ..record import PlausibilityFlag
from ...io.recordings.align import model_contact_torque, zero_phase_low_pass
from ...io.recordings.trial import Trial

#: Consecutive samples equal to the record's maximum that make a flat top (clipping): two equal
#: samples happen by quantisation at a slow peak; three or more at the very maximum are the
#: device's range (or an ADC clipping).
SATURATION_RUN = 3
#: The measured contact torque may differ from the model's (Eq. 16) by at most this factor
#: either way. On the virtual twin the least-squares factor is 1.000 +- 0.006 (sample_logs,
#: the CSV campaign: 0.996 to 1.007); the seed paper's real rig shows its observers' peak
#: amplitudes within 8.5 % (soft) and up to 40 % (x 1.4, stiff skull impacts) of the measured
#: force, its twin within 8 % of the rig, so 1.5 leaves room for a real rig's friction,
#: inertia and compliance errors. It catches lbf (x 4.45), daN (x 10) and kN (x 1000) read as
#: N and N read as lbf, and the reading errors a factor of 2 let PASS: a force_field on another
#: axis carrying 60 % of the force (k = 0.6), a torque divided by a lever arm 1.6 x too long
#: (k = 0.63), a trial of the paper's 222:1 actuator listed under a 100:1 one (k = 1.96).
MAX_MODEL_FACTOR = 1.5
#: Flag kind: the ``[trials]`` row and the file's own record disagree.
RECORD_CONFLICT = "record_conflict"
#: [-] the force before contact must be within this fraction of the impact's peak of zero
#: (a tare offset shifts every force the limits are checked against) ...
MAX_TARE_FRACTION = 0.05
#: [N] ... or within this absolute force, whichever is larger.
MAX_TARE_FORCE = 1.0
#: [s] window before onset whose median is the pre-contact force (ends 10 ms before onset).
TARE_WINDOW = (0.2, 0.01)
#: Below this normalised correlation of force and model torque (the clock alignment's score)
#: the force record may belong to another trial; the alignment rejects below
#: ``[validation] min_alignment_correlation`` (0.5). The twin scores 0.996 or more.
WEAK_CORRELATION = 0.8
#: [-] largest relative difference between the commanded speed and the encoder speed just
#: before contact (the twin: 1.5 % at most).
MAX_SPEED_DEVIATION = 0.10
#: [s] window before onset over which the encoder speed is measured (median of |omega_M|).
SPEED_WINDOW = (0.03, 0.005)
#: Device samples needed on the rise from onset to peak: at 5 samples a sampled half-sine's
#: peak reads at most 1 - cos(pi / 20) = 1.2 % low; fewer cannot resolve a transient peak,
#: so the minimum device rate is 5 / rise time (a 20 Hz device was accepted).
MIN_RISE_SAMPLES = 5
#: [s] the force record may end (or start) at most this much earlier (later) than the
#: control record, on the control clock: a shorter force record may miss a later contact.
MAX_FORCE_SHORTFALL = 0.25

#: [-] a pressure map's force (sum of pressure x cell area) may not fall below this fraction of
#: the trial's peak force: the map carries the same contact force (the twin's maps: 1.000). An
#: all-zero map (a film that did not register), another trial's map, or N/mm^2 (MPa) read as
#: N/cm^2 (x 0.01) would otherwise PASS the pressure checks. A map above the force is on the
#: conservative side (higher pressures) and is not flagged.
MIN_MAP_FORCE_FRACTION = 0.5

__doc__ += f"""
- saturation: {SATURATION_RUN} or more consecutive samples at the maximum;
- model factor: outside 1/{MAX_MODEL_FACTOR:g} to {MAX_MODEL_FACTOR:g};
- tare: pre-contact force above {MAX_TARE_FRACTION:.0%} of the peak and {MAX_TARE_FORCE:g} N;
- alignment: correlation below {WEAK_CORRELATION:g};
- speed: encoder and commanded speed more than {MAX_SPEED_DEVIATION:.0%} apart;
- device rate: fewer than {MIN_RISE_SAMPLES} samples from onset to peak;
- actuator: the file's record names another actuator or other actuator parameters than the
  trial is analysed with (every check uses the trial's own actuator: Eq. 16's model torque,
  the lever arm);
- coverage: the force record {MAX_FORCE_SHORTFALL:g} s shorter than the control record at either
  end (then only the quasi-static checks are NOT ASSESSED);
- pressure map: its force below {MIN_MAP_FORCE_FRACTION:.0%} of the trial's peak force (then only
  the pressure checks are NOT ASSESSED).
"""

def pressure_map_flag(map_force: float | None, peak_force: float) -> PlausibilityFlag | None:
    """The pressure map carries much less force than the trial's peak force [N] (see
    :data:`MIN_MAP_FORCE_FRACTION`); None without a map or when it is plausible.

    >>> pressure_map_flag(0.0, 180.0).kind
    'pressure_map_mismatch'
    >>> pressure_map_flag(175.0, 180.0) is None
    True
    """
    if map_force is None or not peak_force > 0.0:
        return None
    if map_force >= MIN_MAP_FORCE_FRACTION * peak_force:
        return None
    return PlausibilityFlag("pressure_map_mismatch", map_force,
                            MIN_MAP_FORCE_FRACTION * peak_force, force=peak_force)


def longest_run_at_maximum(force: np.ndarray) -> tuple[int, int]:
    """(length, first index) of the longest run of consecutive samples equal to the maximum."""
    if force.size == 0:
        return 0, 0
    at_max = np.concatenate(([False], force == np.max(force), [False]))
    edges = np.flatnonzero(np.diff(at_max.astype(np.int8)))
    starts, stops = edges[0::2], edges[1::2]
    lengths = stops - starts
    k = int(np.argmax(lengths))
    return int(lengths[k]), int(starts[k])


def saturation_flag(force_t: np.ndarray, force: np.ndarray) -> PlausibilityFlag | None:
    """A flat top at the record's maximum (:data:`SATURATION_RUN` equal samples or more)."""
    run, first = longest_run_at_maximum(force)
    if run < SATURATION_RUN:
        return None
    return PlausibilityFlag("saturated", float(run), float(SATURATION_RUN),
                            time=float(force_t[first]), force=float(force[first]))


def rise_samples_flag(impact: metrics.Impact, device_rate: float) -> PlausibilityFlag | None:
    """Fewer than :data:`MIN_RISE_SAMPLES` device samples from onset to peak."""
    samples = impact.peak - impact.onset
    if samples >= MIN_RISE_SAMPLES:
        return None
    return PlausibilityFlag("device_too_slow", float(samples), float(MIN_RISE_SAMPLES),
                            time=float(impact.onset_time),
                            duration=float(impact.peak_time - impact.onset_time),
                            rate=float(device_rate))


def tare_flag(force_t: np.ndarray, force: np.ndarray,
              impact: metrics.Impact) -> PlausibilityFlag | None:
    """The force before contact is not near zero (a tare offset)."""
    before, gap = TARE_WINDOW
    if impact.onset == 0:  # above the threshold from the first sample: no contact-free part
        start = force[force_t <= force_t[0] + before]
        return PlausibilityFlag("tare_offset", float(np.median(start)),
                                float(impact.threshold), at_start=True)
    window = (force_t >= impact.onset_time - before) & (force_t <= impact.onset_time - gap)
    if np.count_nonzero(window) < 5:
        window = np.arange(force.size) < impact.onset
    if np.count_nonzero(window) < 5:
        return None  # too little record before contact to judge its baseline
    baseline = float(np.median(force[window]))
    allowed = max(MAX_TARE_FRACTION * abs(impact.peak_force), MAX_TARE_FORCE)
    if abs(baseline) <= allowed:
        return None
    return PlausibilityFlag("tare_offset", baseline, allowed, force=float(impact.peak_force))


def model_factor(trial: Trial, onset_time: float, end_time: float) -> float | None:
    """[-] least-squares factor k of measured contact torque = k x model torque (Eq. 16) over
    one impact on the control clock, both through the alignment's zero-phase low-pass; the
    sign of the motion is dropped. None when the model torque is zero over the impact."""
    t = trial.t
    period = float(np.median(np.diff(t)))
    model = model_contact_torque(t, trial.motor_position, trial.motor_torque, trial.actuator)
    reference = zero_phase_low_pass(model, period)
    measured = zero_phase_low_pass(trial.force_on_control_clock * trial.actuator.lever_arm,
                                   period)
    before = (t > onset_time - TARE_WINDOW[0]) & (t < onset_time - TARE_WINDOW[1])
    base = float(np.median(reference[before])) if np.any(before) else 0.0
    during = (t >= onset_time) & (t <= end_time)
    r, m = reference[during] - base, measured[during]
    energy = float(np.sum(r * r))
    if r.size < 3 or not energy > 0.0:
        return None
    return abs(float(np.sum(m * r)) / energy)


def model_factor_flag(trial: Trial, onset_time: float, end_time: float) -> PlausibilityFlag | None:
    """Measured and model contact torque differ by a consistent factor (a wrong unit)."""
    k = model_factor(trial, onset_time, end_time)
    if k is None or 1.0 / MAX_MODEL_FACTOR <= k <= MAX_MODEL_FACTOR:
        return None
    return PlausibilityFlag("force_model_mismatch", k, MAX_MODEL_FACTOR,
                            time=float(onset_time))


def correlation_flag(correlation: float | None) -> PlausibilityFlag | None:
    """A weak clock-alignment correlation (the force may belong to another trial)."""
    if correlation is None or correlation >= WEAK_CORRELATION:
        return None
    return PlausibilityFlag("weak_alignment", correlation, WEAK_CORRELATION)


def encoder_speed_rpm(trial: Trial, onset_time: float) -> float | None:
    """[rpm] median motor speed |d theta_M / dt| over :data:`SPEED_WINDOW` before onset."""
    t = trial.t
    before, gap = SPEED_WINDOW
    window = (t >= onset_time - before) & (t <= onset_time - gap)
    if np.count_nonzero(window) < 3:
        return None
    omega = np.gradient(trial.motor_position, t)
    return float(np.median(np.abs(omega[window]))) * 60.0 / (2.0 * math.pi)


def speed_flag(trial: Trial, onset_time: float) -> PlausibilityFlag | None:
    """The encoder speed just before contact is not the commanded speed."""
    commanded = float(trial.meta.speed_rpm)
    measured = encoder_speed_rpm(trial, onset_time)
    if measured is None:
        return PlausibilityFlag("speed_not_measured", None, MAX_SPEED_DEVIATION,
                                time=float(onset_time))
    deviation = abs(measured - commanded) / commanded
    if deviation <= MAX_SPEED_DEVIATION:
        return None
    return PlausibilityFlag("speed_mismatch", measured, commanded)


def coverage_flag(trial: Trial) -> PlausibilityFlag | None:
    """The force record covers less of the control record than the tolerance allows."""
    offset = 0.0 if trial.clock_offset is None else float(trial.clock_offset)
    late_start = float(trial.force_t[0] + offset - trial.t[0])
    early_end = float(trial.t[-1] - (trial.force_t[-1] + offset))
    if max(late_start, early_end) <= MAX_FORCE_SHORTFALL:
        return None
    return PlausibilityFlag("force_record_short", max(late_start, early_end),
                            MAX_FORCE_SHORTFALL, at_start=early_end < late_start)


def actuator_flag(trial: Trial) -> PlausibilityFlag | None:
    """The file's own record names another actuator (or other actuator parameters) than the
    one the trial is analysed with (:attr:`iso15066_report.io.recordings.trial.Trial.actuator_mismatch`): its permissible
    speed and its model torque (Eq. 16) would stand on another actuator's gear ratio and
    reflected inertia."""
    if not trial.actuator_mismatch:
        return None
    return PlausibilityFlag("actuator_mismatch", None, None, detail=trial.actuator_mismatch)


def record_conflict_flag(trial: Trial) -> PlausibilityFlag | None:
    """The campaign's ``[trials]`` row contradicts the file's own record
    (:attr:`iso15066_report.io.recordings.trial.Trial.record_conflict`, both values named): the region, speed or
    repetition the trial stands for is in doubt."""
    if not trial.record_conflict:
        return None
    return PlausibilityFlag(RECORD_CONFLICT, None, None, detail=trial.record_conflict)


def trial_flags(trial: Trial, device_impacts: Sequence[metrics.Impact],
                control_impacts: Sequence[metrics.Impact | None],
                recorded_force: np.ndarray | None = None,
                recorded_impacts: Sequence[metrics.Impact] | None = None
                ) -> tuple[PlausibilityFlag, ...]:
    """Every plausibility finding of one trial (empty when none), in a fixed order.

    ``device_impacts`` on the device clock (indices into ``trial.force``), ``control_impacts``
    the same impacts on the control clock (None outside the control record).
    ``recorded_force`` [N]: the device's samples as recorded when ``trial.force`` is the
    chosen low-pass of them (``[analysis] force_filter``): the saturation check reads these,
    because a low-pass rounds a clipped flat top off (no two filtered samples are equal) and
    lowers it by far less than the 2 % its own rule allows, so a clipped force would PASS.
    ``recorded_impacts``: the impacts found in those samples (indices into them); the device
    rate is judged against their rise, because a low-pass widens a contact (its onset comes
    earlier, so a device too slow for the contact shows enough samples on the filtered rise).
    """
    recorded = trial.force if recorded_force is None else recorded_force
    flags: list[PlausibilityFlag | None] = [record_conflict_flag(trial), actuator_flag(trial),
                                            saturation_flag(trial.force_t, recorded),
                                            correlation_flag(trial.alignment_correlation),
                                            coverage_flag(trial)]
    if device_impacts:
        # The first contact meets the link at the commanded speed, before any bounce; the
        # largest impact is the one the limits and the fit stand on.
        largest = max(range(len(device_impacts)), key=lambda k: device_impacts[k].peak_force)
        impact = device_impacts[largest]
        rate = 1.0 / float(np.median(np.diff(trial.force_t)))
        resolved = list(recorded_impacts) if recorded_impacts else [impact]
        flags += [rise_samples_flag(max(resolved, key=lambda i: i.peak_force), rate),
                  tare_flag(trial.force_t, trial.force, device_impacts[0])]
        control = control_impacts[largest]
        if control is not None:
            flags.append(model_factor_flag(trial, control.onset_time, control.end_time))
        first = control_impacts[0]
        if first is not None:
            flags.append(speed_flag(trial, first.onset_time))
    return tuple(f for f in flags if f is not None)
