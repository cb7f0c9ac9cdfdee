"""Disturbance observers of the source paper: simple DOB (Eq. 18) and HOSM DOB (Eq. 16, 19, 20).

Both estimate the load-side disturbance torque tau_d [N m] of the rigid model Eq. 16,
``J theta_L'' + i tau_f + tau_g + tau_d = i tau_M``, from the motor encoder angle theta_M and the
motor torque tau_M only (no torque sensor). The estimate is positive when the environment resists
positive motion. The load angle is ``theta_L = theta_M / i`` with 0 = link pointing down, so the
gravity model Eq. 22 is ``tau_g_hat = G sin(theta_L)``; friction is Eq. 6 on the motor side.

Each observer's equations are written once, as a numba-compiled step (:mod:`.kernels`) that the
whole-log runners :func:`run_simple`, :func:`run_hosm` (what the report uses) and the streaming
objects :class:`~.streaming.SimpleObserver`, :class:`~.streaming.HosmObserver` (:mod:`.streaming`,
what a 1 kHz controller runs) share. Sample k of a log: theta_M,k is read at t_k and tau_M,k is applied from t_k to
t_k+1. The estimate at sample k uses positions up to k and torques up to k - 1 (only sample 0
also uses tau_M,0). The streaming ``step`` takes tau_M,k together with theta_M,k, so a controller
that steps once per period, after applying tau_M,k, feeds back the estimate of sample k - 1 (one
sample of delay, as the twin's controller does).

Simple DOB (Eq. 18, erratum 4: friction reflected as ``i tau_f_hat``)::

    tau_d_hat = LP[i tau_M - G sin theta_L] - i tau_f_hat(omega_M) - J_hat LP[theta_M''] / i

``LP`` is the first-order low-pass ``1 / (1 + s / (2 pi f_c))`` with
``f_c = ObserverParams.lowpass_cutoff``, discretised exactly for a piecewise-constant input
(zero-order hold): ``y_k = y_k-1 + (1 - exp(-2 pi f_c dt)) (x_k - y_k-1)``. The speed omega_M is
the low-passed backward difference of the encoder; the acceleration is the backward difference of
that low-passed speed (= the low-passed second difference). The torque and gravity terms are
taken at the centre of the second-difference stencil (mean of tau_M,k-1 and tau_M,k-2, angle
theta_k-1) and pass the same low-pass, so for a rigid inertia the estimate is exactly
``LP[tau_d]`` one sample late, up to encoder quantisation. The filters start at rest.

HOSM DOB (Bejarano et al. 2007 as applied in the paper): a Luenberger observer on Eq. 16 with
input ``u = tau_M - tau_f_hat - tau_g_hat / i``, states ``z = [theta_L, theta_L']``,
``z' = A z + B_hat u + L (theta_L - C z)``; Levant's second-order differentiator Eq. 19 (with the
exponent 1/2 in Eq. 19b, erratum 2) on the output error ``e = theta_L - C z``; estimate Eq. 20,
``tau_d_hat = -J_hat (v3 + l2 v1 + l1 v2)``.

Sign of Eq. 20, derived: with ``D = [0, -1/J]`` (Eq. 16: tau_d decelerates) and ``J_hat = J`` the
errors ``e1 = theta_L - z1``, ``e2 = theta_L' - z2`` obey ``e1' = e2 - l1 e1`` and
``e2' = -tau_d / J - l2 e1``, hence ``e1'' = -tau_d / J - l2 e1 - l1 e1'``, that is
``tau_d = -J (e1'' + l2 e1 + l1 e1')``. The differentiator gives ``v1 ~ e1``, ``v2 ~ e1'``,
``v3 ~ e1''``: the printed sign of Eq. 20 is right for the printed D. The corrected load speed
``z2 + e2 = z2 + v2 + l1 v1`` feeds the friction model and is the observer's speed output.

Discretisation, at the log's own sample period: the simple DOB takes backward differences of the
encoder and a first-order low-pass discretised exactly (zero-order hold); the HOSM explicit
(forward) Euler of the Luenberger observer and of Eq. 19 (the paper's timing study used backward
Euler).

Choice of N: Levant's differentiator of order 2 is exact when ``N >= sup |e1'''|``, and
``e1''' = -tau_d' / J - l1 e1'' - l2 e1'``, so N must exceed about ``max |tau_d'| / J`` (the
disturbance's rate, not its amplitude). The paper's condition ``N > |C A D tau_d_max|`` bounds
e1'' instead. With Table 2's N = 50 and J_hat = 1.2445 kg m^2 the condition holds for contact
torques rising at up to N J_hat = 62 N m/s. Measured on half-sine pulses of 0.3 s (rate
pi A / 0.3 at onset): peak errors of 4 % and 7 % for A = 10 and 15 N m, 25 % and 37 % for
A = 20 and 32 N m (the abdomen's 220 N at 0.145 m). A 20 N m half-sine of 0.2 s (314 N m/s)
needs N of about 200 to 300, where N = 50 overshoots it by about 30 %. Larger N costs
chattering of order ``J alpha_1 N dt`` per sample.

Examples
--------
>>> import numpy as np
>>> from iso15066_report.core.actuator.model import ActuatorParams
>>> act = ActuatorParams(gravity_torque=0.0)
>>> at_rest = np.zeros(500)          # link at rest, pointing down, no torque
>>> out = run_hosm(at_rest, at_rest, 1e-3, act)
>>> float(np.abs(out.estimate).max()), float(np.abs(out.load_velocity).max())
(0.0, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..actuator.model import ActuatorParams


ObserverName = Literal["simple", "hosm"]
OBSERVERS: tuple[ObserverName, ...] = ("simple", "hosm")


@dataclass(frozen=True)
class ObserverParams:
    """Gains of both observers (defaults: seed Table 2).

    Attributes
    ----------
    lowpass_cutoff : float
        [Hz] cutoff f_c of the first-order low-pass on current (torque) and speed of the
        simple DOB (seed Section 5.3; the HOSM as configured takes unfiltered signals, its
        differentiator filters; with identical filtering it takes the same low-passed
        signals). The paper gives no value. Default 2 Hz: a first-order lag at 2 Hz lowers the peak of a
        0.3 s half-sine impact by 20 %, which reproduces the simple DOB's mean peak error of
        21.8 % on the paper's soft impacts (Section 5.3), so the offline comparison can show
        the paper's result (HOSM 8.5 %; with N = 50 only for contacts rising slower than about
        150 N m/s, see ``hosm_gain``). With a 16384 count/rev motor encoder the double
        differentiation then adds at most about 2 J g q / (i dt^2) = 0.05 N m of quantisation
        noise (g = 1 - exp(-2 pi f_c dt), q one count); at 20 Hz it would be 0.5 N m.
    luenberger_l1, luenberger_l2 : float
        [1/s], [1/s^2] Luenberger gains l1, l2 (Table 2: 10, 10).
    hosm_gain : float
        [rad/s^3, load side] N of Eq. 19 (Table 2: 50). Levant's condition is
        N >= sup |e1'''|, about max |tau_d'| / J_hat: N = 50 guarantees contact torques rising
        at up to 62 N m/s; faster impacts need a larger N (module notes).
    hosm_alpha1, hosm_alpha2, hosm_alpha3 : float
        [-] alpha_1..3 of Eq. 19 (Table 2: 1.1, 1.5, 2).
    """

    #: metrics.json reads this record strictly: an unknown key is an error (pydantic).
    __pydantic_config__ = {"extra": "forbid"}

    lowpass_cutoff: float = 2.0
    luenberger_l1: float = 10.0
    luenberger_l2: float = 10.0
    hosm_gain: float = 50.0
    hosm_alpha1: float = 1.1
    hosm_alpha2: float = 1.5
    hosm_alpha3: float = 2.0


# ---------------------------------------------------------------------------------------------
# Results
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class ObserverOutput:
    """What an observer returns for a whole log.

    Attributes
    ----------
    estimate : ndarray
        [N m] load-side disturbance torque estimate tau_d_hat, one value per control sample,
        positive when the environment resists positive motion (Eq. 16 sign).
    load_velocity : ndarray
        [rad/s] the observer's load-speed estimate.
    """

    estimate: np.ndarray
    load_velocity: np.ndarray


# ---------------------------------------------------------------------------------------------
# Shared model terms
# ---------------------------------------------------------------------------------------------


def _lowpass_gain(cutoff: float, dt: float) -> float:
    """Gain ``1 - exp(-2 pi f_c dt)`` of the first-order low-pass ``1 / (1 + s / (2 pi f_c))``
    discretised exactly for a piecewise-constant input (zero-order hold)."""
    if not (cutoff > 0.0 and math.isfinite(cutoff)):
        raise ValueError(f"low-pass cutoff must be positive and finite [Hz], got {cutoff}")
    return 1.0 - math.exp(-2.0 * math.pi * cutoff * dt)


def _check_hosm_params(params: ObserverParams) -> None:
    gains = {
        "hosm_gain": params.hosm_gain,
        "hosm_alpha1": params.hosm_alpha1,
        "hosm_alpha2": params.hosm_alpha2,
        "hosm_alpha3": params.hosm_alpha3,
        "luenberger_l1": params.luenberger_l1,
        "luenberger_l2": params.luenberger_l2,
    }
    bad = {name: value for name, value in gains.items() if not (value > 0 and math.isfinite(value))}
    if bad:
        raise ValueError(f"HOSM gains must be positive and finite, got {bad}")


def simple_parameters(actuator: ActuatorParams, params: ObserverParams, dt: float) -> np.ndarray:
    """The parameter array of :func:`.kernels.simple_step` (checks ``dt`` and the cutoff)."""
    from . import kernels

    _check_period(dt)
    return kernels.simple_parameters(
        float(dt), actuator.gear_ratio, actuator.reflected_inertia, actuator.viscous_friction,
        actuator.coulomb_friction, actuator.gravity_torque,
        _lowpass_gain(params.lowpass_cutoff, dt))


def hosm_parameters(actuator: ActuatorParams, params: ObserverParams, dt: float) -> np.ndarray:
    """The parameter array of :func:`.kernels.hosm_step` (checks ``dt`` and the gains)."""
    from . import kernels

    _check_period(dt)
    _check_hosm_params(params)
    return kernels.hosm_parameters(
        float(dt), actuator.gear_ratio, actuator.reflected_inertia, actuator.viscous_friction,
        actuator.coulomb_friction, actuator.gravity_torque, params.luenberger_l1,
        params.luenberger_l2, params.hosm_gain, params.hosm_alpha1, params.hosm_alpha2,
        params.hosm_alpha3)


def _check_inputs(
    motor_position: np.ndarray, motor_torque: np.ndarray, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    position = np.ascontiguousarray(motor_position, dtype=np.float64)
    torque = np.ascontiguousarray(motor_torque, dtype=np.float64)
    if position.ndim != 1 or position.shape != torque.shape:
        raise ValueError(
            "motor_position and motor_torque must be 1-D arrays of the same length, got shapes "
            f"{position.shape} and {torque.shape}"
        )
    _check_period(dt)
    return position, torque


def _check_period(dt: float) -> None:
    if not (dt > 0.0 and math.isfinite(dt)):
        raise ValueError(f"sample period dt must be positive and finite, got {dt}")


# ---------------------------------------------------------------------------------------------
# Whole-log runners
# ---------------------------------------------------------------------------------------------


def run_simple(
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    dt: float,
    actuator: ActuatorParams,
    params: ObserverParams = ObserverParams(),
) -> ObserverOutput:
    """Simple disturbance observer, Eq. 18 (erratum 4), over a whole log.

    :func:`.kernels.simple_step` for every sample: backward differences of the encoder,
    first-order low-pass at ``params.lowpass_cutoff`` discretised exactly (zero-order hold);
    see the module notes.

    Parameters
    ----------
    motor_position : array_like
        [rad] motor encoder angle theta_M per sample; ``motor_position / i`` is the load angle
        (0 = link pointing down). The log is assumed to start at rest.
    motor_torque : array_like
        [N m] motor torque tau_M (current x torque constant) applied during each sample.
    dt : float
        [s] the log's sample period (1e-3 for the paper's 1 kHz loop).
    actuator : ActuatorParams
        Model used by Eq. 18: i, J_hat, friction Eq. 6, gravity G of Eq. 22.
    params : ObserverParams
        ``lowpass_cutoff`` [Hz].

    Returns
    -------
    ObserverOutput
        ``estimate`` [N m] load-side tau_d_hat and ``load_velocity`` [rad/s] (the low-passed
        encoder speed / i), one per sample.

    Examples
    --------
    >>> import numpy as np
    >>> from iso15066_report.core.actuator.model import ActuatorParams
    >>> act = ActuatorParams()
    >>> theta_m = np.full(3000, act.gear_ratio * 0.5)       # link held at 0.5 rad
    >>> holding = np.full(3000, act.gravity_torque * np.sin(0.5) / act.gear_ratio)
    >>> out = run_simple(theta_m, holding + 10.0 / act.gear_ratio, 1e-3, act)
    >>> round(float(out.estimate[-1]), 6)   # an obstacle holds the link against 10 N m
    10.0
    """
    from . import kernels  # numba, when an observer first runs

    position, torque = _check_inputs(motor_position, motor_torque, dt)
    estimate = np.empty_like(position)
    velocity = np.empty_like(position)
    initial = float(position[0]) if position.size else 0.0
    kernels.simple_log(kernels.simple_state(initial), simple_parameters(actuator, params, dt),
                       position, torque, estimate, velocity)
    return ObserverOutput(estimate=estimate, load_velocity=velocity)


def run_hosm(
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    dt: float,
    actuator: ActuatorParams,
    params: ObserverParams = ObserverParams(),
) -> ObserverOutput:
    """HOSM disturbance observer, Eq. 16, 19 (erratum 2), 20, over a whole log.

    :func:`.kernels.hosm_step` for every sample: Luenberger observer plus Levant's
    second-order differentiator, explicit (forward) Euler at the log's sample period ``dt``; see the module notes for the sign of Eq. 20 and the choice
    of N.

    Parameters
    ----------
    motor_position : array_like
        [rad] motor encoder angle theta_M per sample (load angle ``motor_position / i``).
    motor_torque : array_like
        [N m] motor torque tau_M applied during each sample.
    dt : float
        [s] the log's sample period.
    actuator : ActuatorParams
        Model of Eq. 16: i, J_hat, friction Eq. 6, gravity G of Eq. 22.
    params : ObserverParams
        ``luenberger_l1`` [1/s], ``luenberger_l2`` [1/s^2], ``hosm_gain`` N and
        ``hosm_alpha1..3`` of Eq. 19.

    Returns
    -------
    ObserverOutput
        ``estimate`` [N m] load-side tau_d_hat of Eq. 20 and ``load_velocity`` [rad/s], the
        corrected speed ``z2 + v2 + l1 v1``, one per sample.
    """
    from . import kernels  # numba, when an observer first runs

    position, torque = _check_inputs(motor_position, motor_torque, dt)
    estimate = np.empty_like(position)
    velocity = np.empty_like(position)
    initial = float(position[0]) if position.size else 0.0
    kernels.hosm_log(kernels.hosm_state(initial, actuator.gear_ratio),
                     hosm_parameters(actuator, params, dt), position, torque, estimate, velocity)
    return ObserverOutput(estimate=estimate, load_velocity=velocity)


def run_observer(
    name: ObserverName,
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    dt: float,
    actuator: ActuatorParams,
    params: ObserverParams = ObserverParams(),
) -> ObserverOutput:
    """Run the observer called ``name`` (``"simple"`` or ``"hosm"``) over a whole log."""
    if name == "simple":
        return run_simple(motor_position, motor_torque, dt, actuator, params)
    if name == "hosm":
        return run_hosm(motor_position, motor_torque, dt, actuator, params)
    raise ValueError(f"unknown observer {name!r}; known observers: {', '.join(OBSERVERS)}")


def lowpass(signal: np.ndarray, cutoff: float, dt: float) -> np.ndarray:
    """The simple DOB's first-order low-pass ``1 / (1 + s / (2 pi f_c))`` applied to a signal.

    Discretised exactly like the simple DOB's (zero-order hold,
    ``y_k = y_k-1 + (1 - exp(-2 pi f_c dt)) (x_k - y_k-1)``), starting at rest on the first
    sample. For the comparison with *identical filtering* (seed Section 5.3: the low-pass
    constants for current and motor speed are identical in both experiments; Section 5.4:
    identical low-pass filters on torque and position) the HOSM is fed the low-passed motor
    torque and encoder angle: the backward difference of ``lowpass(theta_M)`` is exactly the
    simple DOB's low-passed speed (a linear filter started at rest commutes with the
    difference), so both observers see the same filtered measurements.

    Parameters
    ----------
    signal : array_like
        [any unit] samples at period ``dt``.
    cutoff : float
        [Hz] f_c (``ObserverParams.lowpass_cutoff``).
    dt : float
        [s] sample period.

    >>> y = lowpass(np.r_[0.0, np.ones(2000)], 2.0, 1e-3)
    >>> round(float(y[80]), 4)   # 80 steps of 1 ms: 1 - exp(-80 x 2 pi x 2 Hz x 1 ms)
    0.6341
    """
    _check_period(dt)
    gain = _lowpass_gain(cutoff, dt)
    x = np.ascontiguousarray(signal, dtype=np.float64)
    if x.size == 0:
        return x.copy()
    from scipy.signal import lfilter

    y, _ = lfilter([gain], [1.0, gain - 1.0], x, zi=[(1.0 - gain) * x[0]])
    return np.asarray(y, dtype=np.float64)
