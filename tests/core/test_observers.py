"""Both disturbance observers against ground truth built by hand.

The plant is the rigid model Eq. 16 (J = J_hat, friction Eq. 6, gravity Eq. 22, the observer's own
parameters, so the only errors are the observers' own), integrated with RK4 at 10 sub-steps per
1 ms sample, the motor torque held over each sample (zero-order hold, as a drive applies it). A
speed controller drives the link (its torque is "the known torque"; it is logged like a real
current), the disturbance is added on the load side, and the motor encoder is quantised to
4096 lines x 4 = 16384 counts per revolution (floor, as an incremental encoder counts).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace
from typing import Callable

import numpy as np
import pytest

from iso15066_report.core.observers import estimators as observers
from iso15066_report.core.observers import kernels as observer_kernels
from iso15066_report.core.actuator.model import ActuatorParams
from iso15066_report.core.observers.streaming import HosmObserver, SimpleObserver
from iso15066_report.core.observers.estimators import (ObserverName, ObserverOutput,
                                                       ObserverParams, run_hosm, run_observer,
                                                       run_simple)

DT = 1e-3  # [s] the paper's 1 kHz control loop (Section 5.1)
ENCODER_COUNTS = 4096 * 4  # [counts/rev] motor side
COUNT = 2.0 * math.pi / ENCODER_COUNTS  # [rad] one motor encoder count
ACTUATOR = ActuatorParams()
PARAMS = ObserverParams()


def half_sine(amplitude: float, start: float, duration: float) -> Callable[[float], float]:
    """[N m] a half-sine contact torque pulse."""

    def torque(t: float) -> float:
        if start <= t < start + duration:
            return amplitude * math.sin(math.pi * (t - start) / duration)
        return 0.0

    return torque


def step(amplitude: float, start: float) -> Callable[[float], float]:
    """[N m] a disturbance step at ``start``."""
    return lambda t: amplitude if t >= start else 0.0


class Log:
    """A hand-made log: encoder, logged torque and the truth."""

    def __init__(
        self,
        disturbance: Callable[[float], float],
        duration: float = 2.5,
        speed: float = 2.0,
        actuator: ActuatorParams = ACTUATOR,
    ) -> None:
        i, inertia = actuator.gear_ratio, actuator.reflected_inertia
        nu, tau_c, grav = (
            actuator.viscous_friction,
            actuator.coulomb_friction,
            actuator.gravity_torque,
        )

        def friction(load_speed: float) -> float:  # Eq. 6, motor side
            omega = i * load_speed
            return nu * omega + tau_c * (omega > 0) - tau_c * (omega < 0)

        def reference(t: float) -> float:  # smooth start from rest to `speed` in 0.5 s
            return speed * 0.5 * (1.0 - math.cos(math.pi * min(t / 0.5, 1.0)))

        n = int(round(duration / DT))
        self.t = np.arange(n) * DT
        self.load_position = np.empty(n)
        self.load_velocity = np.empty(n)
        self.motor_torque = np.empty(n)
        self.disturbance = np.array([disturbance(t) for t in self.t])
        theta, omega, h = 0.3, 0.0, DT / 10
        for k, tk in enumerate(self.t):
            self.load_position[k], self.load_velocity[k] = theta, omega
            # speed loop (bandwidth 20 rad/s) with friction and gravity feed-forward
            tau_m = inertia / i * 20.0 * (reference(tk) - omega) + friction(omega)
            tau_m += grav * math.sin(theta) / i
            self.motor_torque[k] = tau_m

            def rhs(t: float, x: float, v: float) -> tuple[float, float]:  # Eq. 16
                return v, (
                    i * tau_m - i * friction(v) - grav * math.sin(x) - disturbance(t)
                ) / inertia

            for s in range(10):
                ts = tk + s * h
                a1, b1 = rhs(ts, theta, omega)
                a2, b2 = rhs(ts + h / 2, theta + h / 2 * a1, omega + h / 2 * b1)
                a3, b3 = rhs(ts + h / 2, theta + h / 2 * a2, omega + h / 2 * b2)
                a4, b4 = rhs(ts + h, theta + h * a3, omega + h * b3)
                theta += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
                omega += h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
        self.motor_position = np.floor(self.load_position * i / COUNT) * COUNT

    def run(self, name: ObserverName, params: ObserverParams = PARAMS) -> ObserverOutput:
        return run_observer(name, self.motor_position, self.motor_torque, DT, ACTUATOR, params)


def lowpass(x: np.ndarray, cutoff: float) -> np.ndarray:
    """The first-order low-pass of the simple DOB, written out again (ZOH-exact recursion)."""
    gain = 1.0 - math.exp(-2.0 * math.pi * cutoff * DT)
    y, out = 0.0, np.empty_like(x)
    for k, value in enumerate(x):
        y += gain * (value - y)
        out[k] = y
    return out


def simple_quantisation_bound(cutoff: float) -> float:
    """[N m] bound of the simple DOB's encoder-quantisation error.

    The low-passed acceleration is ``g (w_k - w_f,k-1) / dt`` with raw speed errors of at most
    ``q / dt`` and filtered ones likewise, so at most ``2 g q / dt^2`` (x (1 + g)); at the load
    ``J / i`` times that.
    """
    gain = 1.0 - math.exp(-2.0 * math.pi * cutoff * DT)
    i, inertia = ACTUATOR.gear_ratio, ACTUATOR.reflected_inertia
    return inertia / i * 2.0 * gain * (1.0 + gain) * COUNT / DT**2


def hosm_tolerance(gain: float) -> float:
    """[N m] accuracy of the sampled HOSM estimate: twice Levant's two error terms.

    Levant (2003): the second-derivative estimate of the order-2 differentiator is accurate to
    ``mu_1 L dt`` under sampling and ``mu_2 L^(2/3) eps^(1/3)`` under measurement noise eps. Here
    L = N, the sampling term is taken as alpha_1 N dt (the step of v3 per sample, Eq. 19c), eps
    one encoder count at the load (q / i = 1.7 urad) and mu = 1; Eq. 20 multiplies by J_hat;
    the factor 2 covers the unknown constants (the measured errors are 0.4 to 0.7 of this).
    """
    sampling = PARAMS.hosm_alpha1 * gain * DT
    quantisation = gain ** (2.0 / 3.0) * (COUNT / ACTUATOR.gear_ratio) ** (1.0 / 3.0)
    return 2.0 * ACTUATOR.reflected_inertia * (sampling + quantisation)


@pytest.fixture(scope="module")
def pulse_log() -> Log:
    """20 N m half-sine over 0.2 s at t = 1.5 s (the issue's pulse)."""
    return Log(half_sine(20.0, 1.5, 0.2))


@pytest.fixture(scope="module")
def step_log() -> Log:
    """20 N m step at t = 1.5 s; the speed loop keeps the link moving forward."""
    return Log(step(20.0, 1.5), duration=3.0)


# --- simple DOB -------------------------------------------------------------------------------


def test_simple_dob_is_lowpassed_disturbance_one_sample_late(pulse_log: Log) -> None:
    """For a rigid inertia Eq. 18 (with i tau_f) returns LP[tau_d] delayed by one sample: the
    second difference of the encoder at k is centred on t_k-1. Only quantisation remains
    (bound derived in ``simple_quantisation_bound``)."""
    out = pulse_log.run("simple")
    expected = np.r_[0.0, lowpass(pulse_log.disturbance, PARAMS.lowpass_cutoff)[:-1]]
    # from 0.5 s, once the link moves: near zero speed the sign of the filtered encoder speed
    # and the true one differ and Coulomb friction i tau_c = 1.44 N m is ambiguous
    moving = pulse_log.t >= 0.5
    error = np.abs(out.estimate - expected)[moving]
    bound = simple_quantisation_bound(PARAMS.lowpass_cutoff)
    assert bound == pytest.approx(0.0546, abs=5e-4)  # hand computation of the bound
    assert error.max() < bound


def test_simple_dob_recovers_step_after_its_lag(step_log: Log) -> None:
    """After 0.8 s = 10 time constants of the 2 Hz low-pass the lag term is e^-10 x 20 N m =
    1 mN m; the rest is quantisation (bound as above)."""
    out = step_log.run("simple")
    after = step_log.t >= 1.5 + 0.8
    assert np.abs(out.estimate[after] - 20.0).max() < simple_quantisation_bound(2.0) + 1e-3


def test_simple_dob_speed_is_lowpassed_encoder_speed(pulse_log: Log) -> None:
    """The simple DOB's speed is LP[backward difference]; against LP of the true speed it differs
    by the half-sample offset of the difference (|omega'| dt / 2 <= 0.02 rad/s, omega' <= 40
    rad/s^2 in this log) plus at most one count per sample (q / dt / i = 1.7 mrad/s)."""
    out = pulse_log.run("simple")
    expected = lowpass(pulse_log.load_velocity, PARAMS.lowpass_cutoff)
    assert np.abs(out.load_velocity - expected).max() < 0.02 + COUNT / DT / ACTUATOR.gear_ratio


def test_simple_dob_friction_reflected_with_gear_ratio(step_log: Log) -> None:
    """Erratum 4: Eq. 18 as printed subtracts tau_f, not i tau_f. At constant speed before the
    pulse the printed form would carry (i - 1) tau_f_hat = 221 x (0.1 uN m s x 444 rad/s +
    6.5 mN m) = 1.446 N m of friction into the estimate; the corrected one carries none."""
    out = step_log.run("simple")
    steady = (step_log.t > 1.0) & (step_log.t < 1.5)
    omega_m = ACTUATOR.gear_ratio * out.load_velocity[steady]
    tau_f = ACTUATOR.viscous_friction * omega_m + ACTUATOR.coulomb_friction * np.sign(omega_m)
    printed = out.estimate[steady] + (ACTUATOR.gear_ratio - 1.0) * tau_f
    assert np.abs(out.estimate[steady]).max() < simple_quantisation_bound(2.0)
    assert printed.mean() == pytest.approx(1.446, abs=0.001)


# --- HOSM DOB ---------------------------------------------------------------------------------


def test_hosm_recovers_step_after_transient(step_log: Log) -> None:
    """Table 2 gains: Levant's differentiator converges in finite time after the step; 0.5 s
    later only its sampling and quantisation error remains (``hosm_tolerance(50)`` = 0.54 N m)."""
    out = step_log.run("hosm")
    after = step_log.t >= 1.5 + 0.5
    assert np.abs(out.estimate[after] - 20.0).max() < hosm_tolerance(PARAMS.hosm_gain)


def test_hosm_with_printed_eq19b_does_not_converge(
    step_log: Log, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Erratum 2: Eq. 19b as printed, |v2 - v1'| sign(.) without the exponent 1/2, breaks the
    homogeneity of Levant's differentiator; the step estimate is then still more than 2 N m off
    1 s after the step (measured 4.2 N m), where the corrected form is within 0.54 N m."""
    # The step's plain-Python function with sqrt(x) -> x: the printed |x| sign(x).
    monkeypatch.setattr(observer_kernels, "math", SimpleNamespace(sqrt=lambda x: x, sin=math.sin))
    state = observer_kernels.hosm_state(float(step_log.motor_position[0]), ACTUATOR.gear_ratio)
    parameters = observers.hosm_parameters(ACTUATOR, PARAMS, DT)
    printed = np.array(
        [observer_kernels.hosm_step.py_func(state, parameters, float(p), float(u))[0]
         for p, u in zip(step_log.motor_position, step_log.motor_torque)]
    )
    corrected = step_log.run("hosm").estimate
    after = step_log.t >= 1.5 + 1.0
    assert np.abs(printed[after] - 20.0).max() > 2.0
    assert np.abs(corrected[after] - 20.0).max() < hosm_tolerance(PARAMS.hosm_gain)


def test_hosm_default_gain_tracks_pulse_within_its_rate_bound() -> None:
    """N = 50 follows a pulse whose rate max|tau_d'| / J = 10 pi / 0.8 / 1.2445 = 32 rad/s^3 is
    below N (Levant's condition), within ``hosm_tolerance(50)`` once the speed ramp (0.5 s) is
    over."""
    log = Log(half_sine(10.0, 1.0, 0.8))
    out = log.run("hosm")
    settled = log.t >= 0.8
    assert np.abs(out.estimate - log.disturbance)[settled].max() < hosm_tolerance(PARAMS.hosm_gain)


def test_hosm_larger_gain_follows_pulse_that_default_gain_cannot(pulse_log: Log) -> None:
    """The 20 N m / 0.2 s pulse rises at 314 N m/s, max|tau_d'| / J = 252 rad/s^3 > N = 50:
    the default HOSM lags and overshoots (> 20 % peak error, error > 50 % of the amplitude at
    some instant). N = 250 (about the condition) follows within ``hosm_tolerance(250)`` =
    1.9 N m, and its peak within 10 %."""
    default = pulse_log.run("hosm")
    fast = pulse_log.run("hosm", replace(PARAMS, hosm_gain=250.0))
    settled = pulse_log.t >= 1.0
    default_error = np.abs(default.estimate - pulse_log.disturbance)[settled].max()
    fast_error = np.abs(fast.estimate - pulse_log.disturbance)[settled].max()
    assert default.estimate.max() > 1.2 * 20.0
    assert default_error > 10.0
    assert fast_error < hosm_tolerance(250.0)
    assert abs(fast.estimate.max() - 20.0) < 0.1 * 20.0


def test_hosm_speed_tracks_true_load_speed(pulse_log: Log) -> None:
    """The corrected speed z2 + v2 + l1 v1 (Bejarano's state update) follows the true speed;
    with N = 250 the error stays under 0.05 rad/s (2.5 % of the 2 rad/s speed) through the
    pulse, the Euler half-sample offset being |omega'| dt / 2 <= 0.02 rad/s."""
    out = pulse_log.run("hosm", replace(PARAMS, hosm_gain=250.0))
    settled = pulse_log.t >= 1.0
    assert np.abs(out.load_velocity - pulse_log.load_velocity)[settled].max() < 0.05


def test_hosm_smaller_peak_error_than_simple_on_soft_impact() -> None:
    """The paper's result (Section 5.3): on a soft impact of about 0.3 s (here 10 N m, 69 N at
    the 0.145 m lever arm) the HOSM's relative peak error is below the simple DOB's. The 2 Hz
    low-pass lowers the peak of a 0.3 s half-sine by 19.7 % (first-order lag response,
    computed below), the paper's simple DOB lost 21.8 %; the HOSM stays within 10 %."""
    amplitude = 10.0
    log = Log(half_sine(amplitude, 1.5, 0.3))
    nu_simple = log.run("simple").estimate.max() / amplitude - 1.0
    nu_hosm = log.run("hosm").estimate.max() / amplitude - 1.0
    lag_only = lowpass(log.disturbance, PARAMS.lowpass_cutoff).max() / amplitude - 1.0
    assert lag_only == pytest.approx(-0.197, abs=0.002)
    assert nu_simple == pytest.approx(lag_only, abs=0.01)
    assert abs(nu_hosm) < 0.10
    assert abs(nu_hosm) < abs(nu_simple)


def test_estimate_sign_positive_when_environment_resists_motion(pulse_log: Log) -> None:
    """CONTRACT.md sign: a torque resisting positive motion (Eq. 16) is estimated positive; the
    printed Eq. 20 with D = [0, -1/J] gives that sign (derivation in the module notes)."""
    for name in ("simple", "hosm"):
        out = pulse_log.run(name)
        peak = int(np.argmax(np.abs(out.estimate)))
        assert out.estimate[peak] > 0.5 * 20.0, name
        assert 1.5 < pulse_log.t[peak] < 1.8, name  # the pulse, not a transient elsewhere


# --- streaming objects, kernels, JIT off -------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "cls"), [("simple", SimpleObserver), ("hosm", HosmObserver)]
)
def test_streaming_step_equals_kernel(pulse_log: Log, name: str, cls: type) -> None:
    """The plain-Python step object and the numba kernel implement the same equations: equal to
    1e-12 N m (rounding only) on a log with current noise (sigma 2 mN m, motor side)."""
    rng = np.random.default_rng(7)
    torque = pulse_log.motor_torque + rng.normal(0.0, 0.002, pulse_log.t.size)
    position = pulse_log.motor_position
    out = run_observer(name, position, torque, DT, ACTUATOR, PARAMS)  # type: ignore[arg-type]
    obs = cls(ACTUATOR, PARAMS, DT, initial_motor_position=float(position[0]))
    streamed = np.array([obs.step(float(p), float(u)) for p, u in zip(position, torque)])
    np.testing.assert_allclose(streamed[:, 0], out.estimate, rtol=0, atol=1e-12)
    np.testing.assert_allclose(streamed[:, 1], out.load_velocity, rtol=0, atol=1e-12)


def test_kernels_run_without_jit(pulse_log: Log, tmp_path: Path) -> None:
    """NUMBA_DISABLE_JIT=1 runs the kernels as plain Python: the same bits."""
    np.save(tmp_path / "position.npy", pulse_log.motor_position)
    np.save(tmp_path / "torque.npy", pulse_log.motor_torque)
    script = (
        "import json, sys, numpy as np\n"
        "from iso15066_report.core.observers import kernels as observer_kernels, estimators as o\n"
        "from iso15066_report.core.actuator.model import ActuatorParams\n"
        "p, u = np.load(sys.argv[1] + '/position.npy'), np.load(sys.argv[1] + '/torque.npy')\n"
        "out = {n: o.run_observer(n, p, u, 1e-3, ActuatorParams()).estimate.tolist()\n"
        "       for n in ('simple', 'hosm')}\n"
        "out['jit'] = observer_kernels.hosm_step.__class__.__name__\n"
        "print(json.dumps(out))\n"
    )
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    env["PYTHONPATH"] = os.pathsep.join(
        [str(Path(observers.__file__).parents[3]), env.get("PYTHONPATH", "")]
    )
    result = subprocess.run(
        [sys.executable, "-c", script, str(tmp_path)],
        env=env, capture_output=True, text=True, check=True, timeout=120,
    )
    plain = json.loads(result.stdout)
    assert plain["jit"] == "function"  # really the un-jitted Python function
    assert observer_kernels.hosm_step.__class__.__name__ != "function"  # jitted here
    for name in ("simple", "hosm"):
        jitted = pulse_log.run(name).estimate
        assert np.array_equal(np.array(plain[name]), jitted), name  # JSON keeps every bit


def test_run_observer_rejects_unknown_name_listing_known() -> None:
    with pytest.raises(ValueError, match="simple, hosm"):
        run_observer("kalman", np.zeros(3), np.zeros(3), DT, ACTUATOR)  # type: ignore[arg-type]


def test_runners_reject_bad_inputs_and_gains() -> None:
    with pytest.raises(ValueError, match="same length"):
        run_simple(np.zeros(3), np.zeros(4), DT, ACTUATOR)
    with pytest.raises(ValueError, match="sample period"):
        run_hosm(np.zeros(3), np.zeros(3), 0.0, ACTUATOR)
    with pytest.raises(ValueError, match="cutoff"):
        run_simple(np.zeros(3), np.zeros(3), DT, ACTUATOR, replace(PARAMS, lowpass_cutoff=0.0))
    with pytest.raises(ValueError, match="hosm_gain"):
        HosmObserver(ACTUATOR, replace(PARAMS, hosm_gain=-50.0), DT)


@pytest.mark.parametrize("cls", [SimpleObserver, HosmObserver])
@pytest.mark.parametrize("dt", [0.0, -1e-3, math.nan])
def test_streaming_observers_reject_a_bad_sample_period(cls: type, dt: float) -> None:
    # The runners checked dt, the streaming objects did not: dt = 0 failed later with
    # ZeroDivisionError (simple) or returned zeros (HOSM), a negative dt ran backwards silently.
    with pytest.raises(ValueError, match="sample period dt must be positive and finite"):
        cls(ACTUATOR, PARAMS, dt)
