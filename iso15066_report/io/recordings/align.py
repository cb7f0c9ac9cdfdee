"""Clock alignment of the measurement device with the controller.

The device stamps its samples with its own clock; ``t_control = t_device + offset``. The
controller-side reference is the contact torque the rigid model Eq. 16 implies from the logged
encoder and motor torque (no observer lag):

    tau_ref = i tau_M - J_hat thdd_L - G sin(theta_L) - i tau_f(omega_M)      (Eq. 16, 22, 6)

with theta_L = motor_position / i and the accelerations from second differences. Both
tau_ref and the device force pass through the same zero-phase low-pass (Butterworth,
``scipy.signal.filtfilt``), so filtering adds no relative delay.
The whole force record is slid along the reference over the bounded window ``+-max_offset``
in steps of one control period (:func:`correlation_by_offset`: normalised cross-correlation on
the overlap of the two records); the best step is refined by a parabola through its neighbours.
:class:`~iso15066_report.errors.AlignmentError` when the best step lies on the window's edge or
the correlation is below the accepted minimum.

Why not match onsets first: on twin data a start-of-move transient in tau_ref, soft pads (slow
onsets) and re-impacts of similar shape made onset matching and single-impact templates pick
the wrong bounce (errors up to 0.5 s); the whole record's pattern of impacts is unambiguous.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...core.actuator.model import ActuatorParams
from ...defaults import MAX_CLOCK_OFFSET, MIN_ALIGNMENT_CORRELATION, MIN_ALIGNMENT_OVERLAP
from ...errors import AlignmentError

SMOOTHING_CUTOFF = 40.0
"""[Hz] cutoff of the zero-phase low-pass (:func:`zero_phase_low_pass`) of both signals."""


@dataclass(frozen=True)
class Alignment:
    """Result of :func:`estimate_clock_offset`.

    Attributes
    ----------
    offset : float
        [s] ``t_control = t_device + offset``.
    coarse_offset : float
        [s] the best whole control-period step, before the parabolic refinement.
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
    (motor side, reflected with i as in Eq. 16), with the derivatives of ``np.gradient``.
    """
    i = actuator.gear_ratio
    theta_load = motor_position / i
    acceleration_load = np.gradient(np.gradient(theta_load, t), t)
    omega_motor = np.gradient(motor_position, t)
    friction = actuator.viscous_friction * omega_motor + actuator.coulomb_friction * np.sign(
        omega_motor)
    return (i * motor_torque - actuator.reflected_inertia * acceleration_load
            - actuator.gravity_torque * np.sin(theta_load) - i * friction)


def zero_phase_low_pass(values: np.ndarray, period: float) -> np.ndarray:
    """Zero-phase low-pass of a sampled signal: second-order Butterworth run forwards and
    backwards (``scipy.signal.filtfilt``), so peaks keep their time.

    Parameters
    ----------
    values : numpy.ndarray
        The samples, evenly spaced (any unit; the result has the same).
    period : float
        [s] the sample period.

    Returns
    -------
    numpy.ndarray
        ``values`` low-passed at :data:`SMOOTHING_CUTOFF` [Hz], or at 0.8 x the Nyquist
        frequency when that is lower; ``values`` itself when too short for ``filtfilt``'s
        padding (at most 9 samples).
    """
    from scipy.signal import butter, filtfilt

    nyquist = 0.5 / period
    cutoff = min(SMOOTHING_CUTOFF, 0.8 * nyquist)
    b, a = butter(2, cutoff / nyquist)
    if values.size <= 3 * max(len(a), len(b)):
        return values
    return filtfilt(b, a, values)


def _centred_smooth(values: np.ndarray, period: float) -> np.ndarray:
    """``zero_phase_low_pass(values - np.median(values), period)``."""
    return zero_phase_low_pass(values - float(np.median(values)), period)


def _sample_period(t: np.ndarray) -> float:
    """[s] the median step of sample times ``t``."""
    return float(np.median(np.diff(t)))


def _sliding_sums(values: np.ndarray, length: int) -> np.ndarray:
    """Sums of every ``length`` consecutive elements of ``values`` (running-sum differences)."""
    sums = np.concatenate([[0.0], np.cumsum(values)])
    return sums[length:] - sums[:-length]


@dataclass(frozen=True)
class OffsetGrid:
    """The candidate offsets and the common time grid of :func:`correlation_by_offset`.

    The force record is resampled at ``length`` instants one control period apart from its
    first sample; the reference at ``steps`` more on each side (offsets ``-steps`` to ``+steps``
    periods).
    """

    period: float
    steps: int
    length: int
    start: float

    @classmethod
    def of(cls, t: np.ndarray, force_t: np.ndarray, max_offset: float) -> "OffsetGrid":
        period = _sample_period(t)
        length = int((force_t[-1] - force_t[0]) / period) + 1
        return cls(period, int(round(max_offset / period)), length, force_t[0] + period * 0.0)

    def template(self, force_t: np.ndarray, force: np.ndarray) -> np.ndarray:
        """The force at the grid instants (linear interpolation)."""
        return np.interp(self.start + self.period * np.arange(self.length), force_t, force)

    def _shifted(self) -> np.ndarray:
        """The reference's instants: the grid extended by ``steps`` periods on each side."""
        return self.start + self.period * np.arange(-self.steps, self.length + self.steps)

    def reference(self, t: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """The reference at the shifted instants, 0 outside the control record."""
        x = self._shifted()
        return np.interp(x, t, reference) * self._inside(x, t)

    def inside(self, t: np.ndarray) -> np.ndarray:
        """1.0 at the shifted instants within the control record, else 0.0."""
        return self._inside(self._shifted(), t)

    @staticmethod
    def _inside(x: np.ndarray, t: np.ndarray) -> np.ndarray:
        return ((x >= t[0]) & (x <= t[-1])).astype(np.float64)

    def scores(self, t: np.ndarray, template: np.ndarray, ref: np.ndarray,
               min_overlap: float = MIN_ALIGNMENT_OVERLAP) -> tuple[np.ndarray, np.ndarray]:
        """Offsets [s] and normalised correlations of :func:`correlation_by_offset` from the
        resampled force ``template`` (:meth:`template`) and ``ref`` (:meth:`reference`): the
        sums per offset by running sums and FFT correlations (``scipy.signal.correlate``)."""
        from scipy.signal import correlate

        n_template = template.shape[0]
        inside = self.inside(t)
        n = _sliding_sums(inside, n_template)
        s_t = correlate(inside, template, mode="valid", method="fft")
        s_tt = correlate(inside, template**2, mode="valid", method="fft")
        s_r = _sliding_sums(ref, n_template)
        s_rr = _sliding_sums(ref**2, n_template)
        s_tr = correlate(ref, template, mode="valid", method="fft")
        with np.errstate(divide="ignore", invalid="ignore"):
            cov = s_tr - s_t * s_r / n
            var_t = s_tt - s_t**2 / n
            var_r = s_rr - s_r**2 / n
            scores = cov / np.sqrt(var_t * var_r)
        valid = (n >= min_overlap * n_template) & (var_t > 0) & (var_r > 0) & np.isfinite(scores)
        scores = np.where(valid, scores, 0.0)
        offsets = self.period * (np.arange(scores.size) - self.steps)
        return offsets, scores


def correlation_by_offset(
    t: np.ndarray,
    reference: np.ndarray,
    force_t: np.ndarray,
    force: np.ndarray,
    max_offset: float,
    min_overlap: float = MIN_ALIGNMENT_OVERLAP,
) -> tuple[np.ndarray, np.ndarray]:
    """Normalised cross-correlation of ``force`` against ``reference`` for each candidate offset.

    Offsets step one control period over ``+-max_offset``. Both records are compared on their
    overlap only (means and norms per offset), so a device record that starts earlier or
    outlasts the controller's costs nothing; offsets overlapping less than ``min_overlap`` of
    the force record score 0. FFT-based, so a 60 s trial costs milliseconds.

    Returns
    -------
    offsets, scores : ndarray
        [s] candidate offsets and their correlation in [-1, 1].
    """
    grid = OffsetGrid.of(t, force_t, max_offset)
    return grid.scores(t, grid.template(force_t, force), grid.reference(t, reference),
                       min_overlap)


def estimate_clock_offset(
    t: np.ndarray,
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    force_t: np.ndarray,
    force: np.ndarray,
    actuator: ActuatorParams,
    max_offset: float = MAX_CLOCK_OFFSET,
    min_correlation: float = MIN_ALIGNMENT_CORRELATION,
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
    min_correlation : float
        [-] smallest accepted normalised cross-correlation.
    """
    where = f"{path}: " if path else ""
    grid = OffsetGrid.of(t, force_t, max_offset)
    template = grid.template(force_t, _centred_smooth(force, _sample_period(force_t)))
    reference = _centred_smooth(model_contact_torque(t, motor_position, motor_torque, actuator),
                                grid.period)
    offsets, scores = grid.scores(t, template, grid.reference(t, reference))
    # The contact torque has the sign of the motion (the force is positive either way): a
    # motion in the negative direction shows as a negative correlation.
    best = int(np.argmax(np.abs(scores)))
    if scores[best] < 0:
        scores = -scores
    if best == 0 or best == scores.size - 1:
        raise AlignmentError(
            f"{where}cannot align the device clock: the best offset {offsets[best] * 1e3:.1f} ms "
            f"lies on the edge of the search window +-{max_offset * 1e3:.0f} ms"
        )
    if scores[best] < min_correlation:
        raise AlignmentError(
            f"{where}cannot align the device clock: best correlation {scores[best]:.2f} of force "
            f"and motor-side contact torque is below {min_correlation:.2f}"
        )
    y0, y1, y2 = scores[best - 1 : best + 2]
    curvature = y0 - 2.0 * y1 + y2
    shift = 0.5 * (y0 - y2) / curvature if curvature < 0 else 0.0
    offset = float(offsets[best] + shift * grid.period)
    return Alignment(offset=offset, coarse_offset=float(offsets[best]), correlation=float(scores[best]))
