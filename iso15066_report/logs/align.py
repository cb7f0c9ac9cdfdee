"""Clock alignment of the measurement device with the controller.

The device stamps its samples with its own clock; ``t_control = t_device + offset``. The
controller-side reference is the contact torque the rigid model Eq. 16 implies from the logged
encoder and motor torque (no observer lag):

    tau_ref = i tau_M - J_hat thdd_L - G sin(theta_L) - i tau_f(omega_M)      (Eq. 16, 22, 6)

with theta_L = motor_position / i and the accelerations from second differences. Both
tau_ref and the device force pass through the same zero-phase low-pass (Butterworth,
``filtfilt``), so filtering adds no relative delay. A coarse offset comes from the onsets
(first crossing of 20 % of the peak), and is refined by maximising the normalised
cross-correlation over a bounded window of candidate offsets (step = one control period,
then a parabola through the three best). :class:`~iso15066_report.errors.AlignmentError` when
the peak lies on the window's edge or the correlation is below the accepted minimum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, filtfilt

from ..actuator import ActuatorParams
from ..errors import AlignmentError

SMOOTHING_CUTOFF = 40.0
"""[Hz] cutoff of the zero-phase low-pass applied to both signals."""

ONSET_FRACTION = 0.2
"""[-] onset = first sample above this fraction of the peak (above baseline)."""

REFINE_HALF_WIDTH = 0.1
"""[s] half-width of the cross-correlation search around the coarse (onset) offset."""


@dataclass(frozen=True)
class Alignment:
    """Result of :func:`estimate_clock_offset`.

    Attributes
    ----------
    offset : float
        [s] ``t_control = t_device + offset``.
    coarse_offset : float
        [s] the onset-based first guess.
    correlation : float
        [-] normalised cross-correlation at ``offset``.
    """

    offset: float
    coarse_offset: float
    correlation: float


def model_contact_torque(
    t: np.ndarray, motor_position: np.ndarray, motor_torque: np.ndarray, actuator: ActuatorParams
) -> np.ndarray:
    """[N m] load-side contact torque implied by the rigid model (Eq. 16 solved for tau_d).

    Uses Eq. 22 gravity G sin(theta_L) and Eq. 6 friction nu omega_M + tau_c sign(omega_M)
    (motor side, reflected with i as in Eq. 16).
    """
    i = actuator.gear_ratio
    theta_load = motor_position / i
    omega_motor = np.gradient(motor_position, t)
    accel_load = np.gradient(np.gradient(theta_load, t), t)
    friction = actuator.viscous_friction * omega_motor + actuator.coulomb_friction * np.sign(omega_motor)
    return (
        i * motor_torque
        - actuator.reflected_inertia * accel_load
        - actuator.gravity_torque * np.sin(theta_load)
        - i * friction
    )


def _smooth(values: np.ndarray, period: float) -> np.ndarray:
    nyquist = 0.5 / period
    cutoff = min(SMOOTHING_CUTOFF, 0.8 * nyquist)
    b, a = butter(2, cutoff / nyquist)
    if values.size <= 3 * max(len(a), len(b)):
        return values
    return filtfilt(b, a, values)


def _onset(t: np.ndarray, values: np.ndarray) -> float | None:
    baseline = float(np.median(values))
    rise = values - baseline
    peak = float(rise.max())
    if not peak > 0:
        return None
    index = int(np.argmax(rise >= ONSET_FRACTION * peak))
    return float(t[index])


def estimate_clock_offset(
    t: np.ndarray,
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    force_t: np.ndarray,
    force: np.ndarray,
    actuator: ActuatorParams,
    max_offset: float = 0.5,
    min_correlation: float = 0.5,
    path: str = "",
) -> Alignment:
    """Device-to-control clock offset [s] of one trial (see the module docstring).

    Parameters
    ----------
    t, motor_position, motor_torque : ndarray
        [s], [rad], [N m] control-loop samples.
    force_t, force : ndarray
        [s] device clock, [N] contact force.
    max_offset : float
        [s] bound of the search: offsets beyond +-max_offset are not considered.
    """
    where = f"{path}: " if path else ""
    period = float(np.median(np.diff(t)))
    force_period = float(np.median(np.diff(force_t)))
    reference = model_contact_torque(t, motor_position, motor_torque, actuator)
    reference = _smooth(reference - np.median(reference), period)
    extreme = int(np.argmax(np.abs(reference)))
    if reference[extreme] < 0:  # motion in the negative direction: torque is negative
        reference = -reference
    smoothed_force = _smooth(force - np.median(force), force_period)
    onset_control = _onset(t, reference)
    onset_device = _onset(force_t, smoothed_force)
    if onset_control is None or onset_device is None:
        raise AlignmentError(f"{where}cannot align the device clock: no impact onset found")
    coarse = float(np.clip(onset_control - onset_device, -max_offset, max_offset))
    low = max(coarse - REFINE_HALF_WIDTH, -max_offset)
    high = min(coarse + REFINE_HALF_WIDTH, max_offset)
    candidates = np.arange(np.floor(low / period), np.ceil(high / period) + 1) * period
    candidates = candidates[(candidates >= low - 1e-12) & (candidates <= high + 1e-12)]
    # Compare on the control samples around the impact (the force span, widened by the window).
    span = (t >= force_t[0] + low - 0.2) & (t <= force_t[-1] + high + 0.2)
    ts, ref = t[span], reference[span]
    ref = ref - ref.mean()
    ref_norm = float(np.sqrt(np.dot(ref, ref)))
    if ref_norm == 0.0:
        raise AlignmentError(f"{where}cannot align the device clock: flat controller reference")
    scores = np.empty(candidates.size)
    for k, offset in enumerate(candidates):
        shifted = np.interp(ts, force_t + offset, smoothed_force, left=0.0, right=0.0)
        shifted = shifted - shifted.mean()
        norm = float(np.sqrt(np.dot(shifted, shifted)))
        scores[k] = np.dot(ref, shifted) / (ref_norm * norm) if norm > 0 else -1.0
    best = int(np.argmax(scores))
    if scores.size >= 3 and (best == 0 or best == scores.size - 1):
        edge = candidates[best]
        if abs(abs(edge) - max_offset) < period or best in (0, scores.size - 1):
            raise AlignmentError(
                f"{where}cannot align the device clock: the best offset {edge * 1e3:.1f} ms lies "
                f"on the edge of the search window [{low * 1e3:.1f}, {high * 1e3:.1f}] ms"
            )
    offset = float(candidates[best])
    if 0 < best < scores.size - 1:  # parabola through the best three
        y0, y1, y2 = scores[best - 1 : best + 2]
        curvature = y0 - 2.0 * y1 + y2
        if curvature < 0:
            offset += 0.5 * (y0 - y2) / curvature * period
    if scores[best] < min_correlation:
        raise AlignmentError(
            f"{where}cannot align the device clock: best correlation {scores[best]:.2f} of force "
            f"and motor-side contact torque is below {min_correlation:.2f}"
        )
    return Alignment(offset=offset, coarse_offset=coarse, correlation=float(scores[best]))
