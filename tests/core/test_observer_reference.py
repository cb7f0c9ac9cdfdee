"""Both observers against a reference step written here by hand from the equations (Eq. 18 of
the simple DOB with erratum 4; Eq. 16, 19 with erratum 2 and Eq. 20 of the HOSM DOB, explicit
Euler at the log's period), in plain Python with its own state variables: the package's
compiled step functions, run over a whole log and streamed sample by sample, give the same
numbers to rounding (1e-12 N m, 1e-12 rad/s; the estimates here are up to about 40 N m).

The log: the link swings through both directions of motion at 1 kHz under gravity with two
half-sine contacts (one while moving forward, one backward), the motor encoder quantised to
16384 counts per revolution, 2 mN m of current noise: every branch of the sign functions runs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.core.observers import HosmObserver, ObserverParams, SimpleObserver
from iso15066_report.core.observers import run_hosm, run_simple

DT = 1e-3  # [s]
ACTUATOR = ActuatorParams()
COUNT = 2.0 * math.pi / 16384  # [rad] one motor encoder count
TOLERANCE = 1e-12  # [N m], [rad/s]: rounding only


def _log(seconds: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """[rad] quantised motor angle and [N m] noisy motor torque of a swinging link."""
    rng = np.random.default_rng(24)
    i, inertia, gravity = ACTUATOR.gear_ratio, ACTUATOR.reflected_inertia, ACTUATOR.gravity_torque
    t = np.arange(int(seconds / DT)) * DT
    w = 2.0 * math.pi * 0.5
    theta = 0.6 * np.sin(w * t)  # [rad] load angle, forward then backward
    acceleration = -0.6 * w**2 * np.sin(w * t)
    contact = np.zeros_like(t)
    for start, sign in ((0.2, 1.0), (1.2, -1.0)):
        inside = (t >= start) & (t < start + 0.3)
        contact[inside] = sign * 15.0 * np.sin(math.pi * (t[inside] - start) / 0.3)
    torque = (inertia * acceleration + gravity * np.sin(theta) + contact) / i
    torque += rng.normal(0.0, 0.002, t.size)
    return np.floor(theta * i / COUNT) * COUNT, torque


def _sign(x: float) -> float:
    return float(np.sign(x))


def reference_simple(position: np.ndarray, torque: np.ndarray,
                     params: ObserverParams) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 18: tau_d = LP[i tau_M - G sin theta_L] - i tau_f(omega_M) - J LP[theta_M''] / i.

    LP: y_k = y_k-1 + g (x_k - y_k-1), g = 1 - exp(-2 pi f_c dt) (zero-order hold), started
    at rest (speed) and at the first sample's drive; omega_M the low-passed backward difference,
    theta_M'' the backward difference of that speed; the drive at the stencil's centre (mean of
    tau_M,k-1 and tau_M,k-2, angle theta_M,k-1)."""
    i, inertia = ACTUATOR.gear_ratio, ACTUATOR.reflected_inertia
    nu, tau_c, gravity = (ACTUATOR.viscous_friction, ACTUATOR.coulomb_friction,
                          ACTUATOR.gravity_torque)
    g = 1.0 - math.exp(-2.0 * math.pi * params.lowpass_cutoff * DT)
    theta_prev, tau_1, tau_2 = position[0], torque[0], torque[0]
    omega = 0.0
    drive = i * torque[0] - gravity * math.sin(position[0] / i)
    estimate, speed = np.empty(position.size), np.empty(position.size)
    for k in range(position.size):
        omega_new = omega + g * ((position[k] - theta_prev) / DT - omega)
        alpha = (omega_new - omega) / DT
        omega = omega_new
        drive = drive + g * (i * 0.5 * (tau_1 + tau_2) - gravity * math.sin(theta_prev / i)
                             - drive)
        friction = nu * omega + tau_c * _sign(omega)  # Eq. 6
        estimate[k] = drive - i * friction - inertia * alpha / i
        speed[k] = omega / i
        theta_prev, tau_2, tau_1 = position[k], tau_1, torque[k]
    return estimate, speed


def reference_hosm(position: np.ndarray, torque: np.ndarray,
                   params: ObserverParams) -> tuple[np.ndarray, np.ndarray]:
    """Luenberger observer on Eq. 16 with Levant's differentiator Eq. 19 on its output error
    and Eq. 20, explicit Euler:

    e = theta_L - z1;  v1' = -a3 N^(1/3) |v1 - e|^(2/3) sgn(v1 - e) + v2;
    v2' = -a2 N^(1/2) |v2 - v1'|^(1/2) sgn(v2 - v1') + v3;  v3' = -a1 N sgn(v3 - v2');
    tau_d = -J (v3 + l2 v1 + l1 v2);  x2 = z2 + v2 + l1 v1;
    u = tau_M - tau_f(i x2) - G sin(theta_L) / i;  z1' = z2 + l1 e;  z2' = (i / J) u + l2 e.
    """
    i, inertia = ACTUATOR.gear_ratio, ACTUATOR.reflected_inertia
    nu, tau_c, gravity = (ACTUATOR.viscous_friction, ACTUATOR.coulomb_friction,
                          ACTUATOR.gravity_torque)
    n_gain, l1, l2 = params.hosm_gain, params.luenberger_l1, params.luenberger_l2
    k1 = params.hosm_alpha3 * n_gain ** (1.0 / 3.0)
    k2 = params.hosm_alpha2 * n_gain ** 0.5
    k3 = params.hosm_alpha1 * n_gain
    z1, z2 = position[0] / i, 0.0
    v1 = v2 = v3 = 0.0
    estimate, speed = np.empty(position.size), np.empty(position.size)
    for k in range(position.size):
        theta = position[k] / i
        e = theta - z1
        d1 = -k1 * abs(v1 - e) ** (2.0 / 3.0) * _sign(v1 - e) + v2
        d2 = -k2 * math.sqrt(abs(v2 - d1)) * _sign(v2 - d1) + v3
        d3 = -k3 * _sign(v3 - d2)
        v1, v2, v3 = v1 + DT * d1, v2 + DT * d2, v3 + DT * d3
        estimate[k] = -inertia * (v3 + l2 * v1 + l1 * v2)
        x2 = z2 + v2 + l1 * v1
        speed[k] = x2
        u = torque[k] - (nu * i * x2 + tau_c * _sign(i * x2)) - gravity * math.sin(theta) / i
        z1, z2 = z1 + DT * (z2 + l1 * e), z2 + DT * ((i / inertia) * u + l2 * e)
    return estimate, speed


PARAMS = [ObserverParams(), ObserverParams(hosm_gain=400.0, lowpass_cutoff=20.0)]


@pytest.mark.parametrize("params", PARAMS, ids=["table-2", "sample-gains"])
def test_simple_dob_is_eq_18_step_by_step(params: ObserverParams) -> None:
    position, torque = _log()
    estimate, speed = reference_simple(position, torque, params)
    out = run_simple(position, torque, DT, ACTUATOR, params)
    np.testing.assert_allclose(out.estimate, estimate, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(out.load_velocity, speed, rtol=0, atol=TOLERANCE)
    observer = SimpleObserver(ACTUATOR, params, DT, initial_motor_position=float(position[0]))
    streamed = np.array([observer.step(p, u) for p, u in zip(position, torque)])
    np.testing.assert_allclose(streamed[:, 0], estimate, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(streamed[:, 1], speed, rtol=0, atol=TOLERANCE)
    assert np.ptp(estimate) > 20.0 and (speed > 0).any() and (speed < 0).any()  # a real log


@pytest.mark.parametrize("params", PARAMS, ids=["table-2", "sample-gains"])
def test_hosm_dob_is_eq_19_20_step_by_step(params: ObserverParams) -> None:
    position, torque = _log()
    estimate, speed = reference_hosm(position, torque, params)
    out = run_hosm(position, torque, DT, ACTUATOR, params)
    np.testing.assert_allclose(out.estimate, estimate, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(out.load_velocity, speed, rtol=0, atol=TOLERANCE)
    observer = HosmObserver(ACTUATOR, params, DT, initial_motor_position=float(position[0]))
    streamed = np.array([observer.step(p, u) for p, u in zip(position, torque)])
    np.testing.assert_allclose(streamed[:, 0], estimate, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(streamed[:, 1], speed, rtol=0, atol=TOLERANCE)
    assert np.ptp(estimate) > 20.0 and (speed > 0).any() and (speed < 0).any()  # a real log


def test_simple_dob_low_pass_is_the_iir_filter_of_its_discretisation() -> None:
    # The low-pass y_k = y_k-1 + g (x_k - y_k-1) is the IIR filter b = [g], a = [1, g - 1]:
    # at rest (constant encoder, no friction, no acceleration) the estimate is the low-passed
    # drive i tau_M - G sin theta_L alone. A motor torque step of h at sample 100 enters the
    # stencil's mean half at sample 101 and whole from 102, so the estimate is 0 up to 100,
    # then i h (1 - (1 - g)^(k - 101) (1 - g / 2)) (g i h / 2 at 101).
    params = ObserverParams()
    g = 1.0 - math.exp(-2.0 * math.pi * params.lowpass_cutoff * DT)
    i, h = ACTUATOR.gear_ratio, 0.05
    position = np.full(600, 0.4 * i)
    torque = np.full(600, ACTUATOR.gravity_torque * math.sin(0.4) / i)
    torque[100:] += h  # [N m] motor side
    out = run_simple(position, torque, DT, ACTUATOR, params)
    k = np.arange(600)
    expected = np.where(k <= 100, 0.0,
                        i * h * (1.0 - (1.0 - g) ** np.maximum(k - 101, 0) * (1.0 - g / 2)))
    assert expected[101] == pytest.approx(g * i * h / 2, rel=1e-12)
    np.testing.assert_allclose(out.estimate, expected, rtol=0, atol=1e-9)
