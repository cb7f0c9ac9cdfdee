"""Clock alignment of the measurement device with the controller.

The device stamps its samples with its own clock; ``t_control = t_device + offset``. The
controller-side reference is the contact torque the rigid model Eq. 16 implies from the logged
encoder and motor torque (no observer lag):

    tau_ref = i tau_M - J_hat thdd_L - G sin(theta_L) - i tau_f(omega_M)      (Eq. 16, 22, 6)

with theta_L = motor_position / i and the accelerations from second differences. Both
tau_ref and the device force pass through the same zero-phase low-pass (Butterworth,
``filtfilt``), so filtering adds no relative delay (:mod:`..dsp` computes scipy.signal's
``butter``, ``filtfilt`` and FFT ``correlate`` bit for bit without importing scipy.signal).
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

from ..actuator.model import ActuatorParams
from ..numerics.chunked import CHUNK, gradient, interp_on_grid, sliding_sums
from ..numerics.heap import release_free_heap
from ..numerics.dsp import (butter_lowpass, correlate_valid, correlation_fft_size, filtfilt,
                            median_step, valid_part)
from ..errors import AlignmentError

SMOOTHING_CUTOFF = 40.0
"""[Hz] cutoff of the zero-phase low-pass applied to both signals."""


TRIM_FFT_SIZE = 1 << 18
"""[samples] from this FFT length on (spectra of 2 MB and more, records of about 2 min at
1 kHz) freed heap memory is returned to the system before the transforms (:mod:`..numerics.heap`)."""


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
    (motor side, reflected with i as in Eq. 16). Computed term by term in place, with the
    derivatives of ``np.gradient`` (:func:`..numerics.chunked.gradient`): the bits of
    ``i tau_M - J_hat thdd_L - G sin(theta_L) - i tau_f`` evaluated left to right, with about
    three record-length arrays alive at a time instead of eight.
    """
    i = actuator.gear_ratio
    theta_load = motor_position / i
    velocity_load = gradient(theta_load, t)
    np.sin(theta_load, out=theta_load)
    theta_load *= actuator.gravity_torque  # G sin(theta_L)
    term = gradient(velocity_load, t)  # accel_load
    del velocity_load
    term *= actuator.reflected_inertia
    torque = i * motor_torque
    torque -= term
    torque -= theta_load
    del theta_load
    omega_motor = gradient(motor_position, t)
    np.sign(omega_motor, out=term)
    term *= actuator.coulomb_friction
    omega_motor *= actuator.viscous_friction
    omega_motor += term  # friction nu omega_M + tau_c sign(omega_M)
    del term
    omega_motor *= i
    torque -= omega_motor
    return torque


def _smooth(values: np.ndarray, period: float, offset: float | None = None) -> np.ndarray:
    """Zero-phase low-pass of ``values`` (``values - offset`` with ``offset``)."""
    nyquist = 0.5 / period
    cutoff = min(SMOOTHING_CUTOFF, 0.8 * nyquist)
    b, a = butter_lowpass(2, cutoff / nyquist)  # scipy.signal.butter(2, ...), bit for bit
    if values.size <= 3 * max(len(a), len(b)):
        return values if offset is None else values - offset
    return filtfilt(b, a, values, offset)


def _centred_smooth(values: np.ndarray, period: float) -> np.ndarray:
    """``_smooth(values - np.median(values), period)``, the difference written straight into
    the filter's padded copy."""
    return _smooth(values, period, float(np.median(values)))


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
        period = median_step(t)
        length = int((force_t[-1] - force_t[0]) / period) + 1
        return cls(period, int(round(max_offset / period)), length, force_t[0] + period * 0.0)

    def template(self, force_t: np.ndarray, force: np.ndarray) -> np.ndarray:
        """The force at the grid instants (linear interpolation): the first ``length`` samples
        of a buffer of ``length + 2 steps``, which :meth:`scores` reuses for the last inside
        indicator once the template is transformed."""
        buffer = np.empty(self.length + 2 * self.steps)
        return interp_on_grid(self.start, self.period, 0, self.length, force_t, force,
                              out=buffer[: self.length])

    def reference(self, t: np.ndarray, reference: np.ndarray) -> np.ndarray:
        """The reference at the shifted instants, 0 outside the control record."""
        return interp_on_grid(self.start, self.period, -self.steps, self.length + 2 * self.steps,
                              t, reference, lambda x: self._inside(x, t))

    def inside(self, t: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """1.0 at the shifted instants within the control record, else 0.0 (into ``out``)."""
        count = self.length + 2 * self.steps
        out = np.empty(count) if out is None else out
        for first in range(0, count, CHUNK):
            x = self.start + self.period * np.arange(first - self.steps,
                                                     min(first + CHUNK, count) - self.steps)
            out[first : first + x.size] = self._inside(x, t)
        return out

    @staticmethod
    def _inside(x: np.ndarray, t: np.ndarray) -> np.ndarray:
        return ((x >= t[0]) & (x <= t[-1])).astype(np.float64)

    def scores(self, t: np.ndarray, resampled: list[np.ndarray], min_overlap: float = 0.5
               ) -> tuple[np.ndarray, np.ndarray]:
        """Offsets [s] and normalised correlations of :func:`correlation_by_offset` from
        ``resampled = [template, reference]`` (:meth:`template`, :meth:`reference`).

        Consumes ``resampled`` (emptied; the template is squared in place): each array is
        released as soon as its spectrum is taken. The three FFT correlations are computed as
        :func:`..numerics.dsp.correlate_valid` computes them, so the bits are those of three
        ``correlate_valid`` calls, but in two spectrum buffers: the six forward and three
        inverse transforms run with at most two spectra (each about two record lengths of
        float64) and two record-length arrays alive. With numpy's plan and work buffer of the
        running transform (two spectra more) that is about nine control-record lengths, the
        least these transforms allow (the three calls held up to 14).
        """
        template, ref = resampled
        resampled.clear()
        n_ref, n_template = ref.shape[0], template.shape[0]
        if n_template < 2:  # correlate_valid's plain product (no FFT)
            return self._finish(sliding_sums(self.inside(t), n_template),
                                correlate_valid(self.inside(t), template),
                                correlate_valid(self.inside(t), template**2),
                                sliding_sums(ref, n_template),
                                sliding_sums(ref, n_template, np.square),
                                correlate_valid(ref, template), n_template, min_overlap)
        size = correlation_fft_size(n_ref, n_template)
        if size >= TRIM_FFT_SIZE:  # the resampling's freed memory, before the peak
            release_free_heap()
        s_r = sliding_sums(ref, n_template)
        s_rr = sliding_sums(ref, n_template, np.square)
        # Two spectrum buffers, ``first`` and ``second``: each product goes into one of them and
        # its inverse transform into the other (a spectrum viewed as float64), the inside
        # indicator too, so no record-length array is allocated while two spectra are alive.
        first = np.fft.rfft(ref, size)
        del ref
        second = np.fft.rfft(template[::-1], size)
        np.multiply(first, second, out=first)  # correlate_valid(ref, template)
        s_tr = valid_part(first, n_ref, n_template, out=second.view(np.float64))
        inside = self.inside(t, out=second.view(np.float64)[:n_ref])
        n = sliding_sums(inside, n_template)
        np.fft.rfft(inside, size, out=first)
        del inside
        np.fft.rfft(template[::-1], size, out=second)
        np.multiply(first, second, out=second)  # correlate_valid(inside, template)
        s_t = valid_part(second, n_ref, n_template, out=first.view(np.float64))
        np.square(template, out=template)
        np.fft.rfft(template[::-1], size, out=second)
        buffer = template.base if template.base is not None and template.base.size >= n_ref else None
        del template
        inside = self.inside(t, out=None if buffer is None else buffer[:n_ref])
        np.fft.rfft(inside, size, out=first)  # the inside's spectrum again, rather than held
        del inside, buffer
        np.multiply(first, second, out=first)  # correlate_valid(inside, template**2)
        s_tt = valid_part(first, n_ref, n_template, out=second.view(np.float64))
        del first, second
        return self._finish(n, s_t, s_tt, s_r, s_rr, s_tr, n_template, min_overlap)

    def _finish(self, n: np.ndarray, s_t: np.ndarray, s_tt: np.ndarray, s_r: np.ndarray,
                s_rr: np.ndarray, s_tr: np.ndarray, n_template: int, min_overlap: float
                ) -> tuple[np.ndarray, np.ndarray]:
        """Offsets and scores from the overlap counts and the sums per offset."""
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
    min_overlap: float = 0.5,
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
    resampled = [grid.template(force_t, force), grid.reference(t, reference)]
    return grid.scores(t, resampled, min_overlap)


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
    min_correlation : float
        [-] smallest accepted normalised cross-correlation.
    """
    where = f"{path}: " if path else ""
    grid = OffsetGrid.of(t, force_t, max_offset)
    # Each record-length intermediate is released once resampled (memory of a long trial).
    resampled = [grid.template(force_t, _centred_smooth(force, median_step(force_t)))]
    reference = _centred_smooth(model_contact_torque(t, motor_position, motor_torque, actuator),
                                grid.period)
    resampled.append(grid.reference(t, reference))
    del reference
    offsets, scores = grid.scores(t, resampled)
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
