"""Disturbance observers of the source paper: simple DOB (Eq. 18) and HOSM DOB (Eq. 19-20).

(Skeleton laid by the integrator; issue 2 fills in the kernels. ``ObserverParams`` is the shared
contract used by campaign.toml, the twin and the CLI.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numba import njit

from .actuator import ActuatorParams

ObserverName = Literal["simple", "hosm"]
OBSERVERS: tuple[ObserverName, ...] = ("simple", "hosm")


@dataclass(frozen=True)
class ObserverParams:
    """Gains of both observers (defaults: seed Table 2).

    Attributes
    ----------
    lowpass_cutoff : float
        [Hz] cutoff of the first-order low-pass on current and speed, the same for both
        observers (seed Section 5.3).
    luenberger_l1, luenberger_l2 : float
        [1/s], [1/s^2] Luenberger gains l1, l2 (Table 2: 10, 10).
    hosm_gain : float
        [-] N of Eq. 19 (Table 2: 50).
    hosm_alpha1, hosm_alpha2, hosm_alpha3 : float
        [-] alpha_1..3 of Eq. 19 (Table 2: 1.1, 1.5, 2).
    """

    lowpass_cutoff: float = 20.0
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


@njit(cache=True)
def _sign(x: float) -> float:
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=True)
def _signed_power(x: float, exponent: float) -> float:
    """``|x|^exponent sign(x)``."""
    if x > 0.0:
        return x**exponent
    if x < 0.0:
        return -((-x) ** exponent)
    return 0.0


def _lowpass_gain(cutoff: float, dt: float) -> float:
    """Gain ``1 - exp(-2 pi f_c dt)`` of the first-order low-pass ``1 / (1 + s / (2 pi f_c))``
    discretised exactly for a piecewise-constant input (zero-order hold)."""
    return 1.0 - math.exp(-2.0 * math.pi * cutoff * dt)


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
    if not (dt > 0.0 and math.isfinite(dt)):
        raise ValueError(f"sample period dt must be positive and finite, got {dt}")
    return position, torque


# ---------------------------------------------------------------------------------------------
# Simple DOB, Eq. 18
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def _simple_kernel(
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    dt: float,
    gear_ratio: float,
    inertia: float,
    viscous: float,
    coulomb: float,
    gravity: float,
    lowpass_gain: float,
    initial_motor_position: float,
    estimate: np.ndarray,
    load_velocity: np.ndarray,
) -> None:
    n = motor_position.shape[0]
    previous_position = initial_motor_position
    speed = 0.0  # low-passed motor speed [rad/s]
    torque = motor_torque[0] if n > 0 else 0.0  # low-passed motor torque [N m]
    for k in range(n):
        position = motor_position[k]
        raw_speed = (position - previous_position) / dt
        previous_position = position
        new_speed = speed + lowpass_gain * (raw_speed - speed)
        acceleration = (new_speed - speed) / dt  # motor side [rad/s^2]
        speed = new_speed
        friction = viscous * speed + coulomb * _sign(speed)  # Eq. 6, motor side
        # Eq. 18 with load-side friction i tau_f (erratum 4) and gravity Eq. 22
        estimate[k] = (
            gear_ratio * (torque - friction)
            - gravity * math.sin(position / gear_ratio)
            - inertia * acceleration / gear_ratio
        )
        load_velocity[k] = speed / gear_ratio
        torque = torque + lowpass_gain * (motor_torque[k] - torque)


# ---------------------------------------------------------------------------------------------
# HOSM DOB, Eq. 16, 19, 20
# ---------------------------------------------------------------------------------------------


@njit(cache=True)
def _hosm_kernel(
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    dt: float,
    gear_ratio: float,
    inertia: float,
    viscous: float,
    coulomb: float,
    gravity: float,
    l1: float,
    l2: float,
    gain: float,
    alpha1: float,
    alpha2: float,
    alpha3: float,
    initial_motor_position: float,
    estimate: np.ndarray,
    load_velocity: np.ndarray,
) -> None:
    n = motor_position.shape[0]
    k1 = alpha3 * gain ** (1.0 / 3.0)
    k2 = alpha2 * gain**0.5
    k3 = alpha1 * gain
    b = gear_ratio / inertia
    z1 = initial_motor_position / gear_ratio  # Luenberger load angle [rad]
    z2 = 0.0  # Luenberger load speed [rad/s]
    v1 = 0.0
    v2 = 0.0
    v3 = 0.0
    for k in range(n):
        theta = motor_position[k] / gear_ratio
        error = theta - z1  # output error theta_L - C z
        # Levant differentiator, Eq. 19 with the 1/2 exponent of erratum 2
        v1_dot = -k1 * _signed_power(v1 - error, 2.0 / 3.0) + v2
        v2_dot = -k2 * _signed_power(v2 - v1_dot, 0.5) + v3
        v3_dot = -k3 * _sign(v3 - v2_dot)
        v1 += dt * v1_dot
        v2 += dt * v2_dot
        v3 += dt * v3_dot
        estimate[k] = -inertia * (v3 + l2 * v1 + l1 * v2)  # Eq. 20
        speed = z2 + v2 + l1 * v1  # corrected load speed x2 = z2 + e1' + l1 e1
        load_velocity[k] = speed
        motor_speed = gear_ratio * speed
        u = (
            motor_torque[k]
            - (viscous * motor_speed + coulomb * _sign(motor_speed))
            - gravity * math.sin(theta) / gear_ratio
        )
        z1_dot = z2 + l1 * error
        z2_dot = b * u + l2 * error
        z1 += dt * z1_dot
        z2 += dt * z2_dot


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
    """Simple disturbance observer, Eq. 18, over a whole log (numba kernel).

    Parameters
    ----------
    motor_position : array_like
        [rad] motor encoder angle, ``motor_position / i`` is the load angle (0 = link down).
    motor_torque : array_like
        [N m] motor torque tau_M applied during each sample.
    dt : float
        [s] sample period of the log.
    actuator : ActuatorParams
    params : ObserverParams

    Returns
    -------
    ObserverOutput
    """
    position, torque = _check_inputs(motor_position, motor_torque, dt)
    estimate = np.empty_like(position)
    velocity = np.empty_like(position)
    initial = float(position[0]) if position.size else 0.0
    _simple_kernel(
        position, torque, float(dt), actuator.gear_ratio, actuator.reflected_inertia,
        actuator.viscous_friction, actuator.coulomb_friction, actuator.gravity_torque,
        _lowpass_gain(params.lowpass_cutoff, dt), initial, estimate, velocity,
    )
    return ObserverOutput(estimate=estimate, load_velocity=velocity)


def run_hosm(
    motor_position: np.ndarray,
    motor_torque: np.ndarray,
    dt: float,
    actuator: ActuatorParams,
    params: ObserverParams = ObserverParams(),
) -> ObserverOutput:
    """HOSM disturbance observer, Eq. 16, 19, 20, over a whole log (numba kernel).

    Parameters as :func:`run_simple`.
    """
    position, torque = _check_inputs(motor_position, motor_torque, dt)
    estimate = np.empty_like(position)
    velocity = np.empty_like(position)
    initial = float(position[0]) if position.size else 0.0
    _hosm_kernel(
        position, torque, float(dt), actuator.gear_ratio, actuator.reflected_inertia,
        actuator.viscous_friction, actuator.coulomb_friction, actuator.gravity_torque,
        params.luenberger_l1, params.luenberger_l2, params.hosm_gain, params.hosm_alpha1,
        params.hosm_alpha2, params.hosm_alpha3, initial, estimate, velocity,
    )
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


# ---------------------------------------------------------------------------------------------
# Streaming step objects (plain Python, what a 1 kHz controller runs)
# ---------------------------------------------------------------------------------------------


def _py_sign(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


def _py_signed_power(x: float, exponent: float) -> float:
    if x > 0.0:
        return x**exponent
    if x < 0.0:
        return -((-x) ** exponent)
    return 0.0


class SimpleObserver:
    """Streaming simple DOB: the same equations as :func:`run_simple`, one sample per call."""

    def __init__(
        self,
        actuator: ActuatorParams,
        params: ObserverParams,
        dt: float,
        initial_motor_position: float = 0.0,
    ) -> None:
        self._i = float(actuator.gear_ratio)
        self._inertia = float(actuator.reflected_inertia)
        self._viscous = float(actuator.viscous_friction)
        self._coulomb = float(actuator.coulomb_friction)
        self._gravity = float(actuator.gravity_torque)
        self._dt = float(dt)
        self._gain = _lowpass_gain(params.lowpass_cutoff, dt)
        self._previous_position = float(initial_motor_position)
        self._speed = 0.0
        self._torque: float | None = None

    def step(self, motor_position: float, motor_torque: float) -> tuple[float, float]:
        """Take sample k; return (estimate [N m], load velocity [rad/s]) at sample k."""
        if self._torque is None:
            self._torque = float(motor_torque)
        raw_speed = (motor_position - self._previous_position) / self._dt
        self._previous_position = motor_position
        new_speed = self._speed + self._gain * (raw_speed - self._speed)
        acceleration = (new_speed - self._speed) / self._dt
        speed = self._speed = new_speed
        friction = self._viscous * speed + self._coulomb * _py_sign(speed)
        estimate = (
            self._i * (self._torque - friction)
            - self._gravity * math.sin(motor_position / self._i)
            - self._inertia * acceleration / self._i
        )
        self._torque = self._torque + self._gain * (motor_torque - self._torque)
        return estimate, speed / self._i


class HosmObserver:
    """Streaming HOSM DOB: the same equations as :func:`run_hosm`, one sample per call."""

    def __init__(
        self,
        actuator: ActuatorParams,
        params: ObserverParams,
        dt: float,
        initial_motor_position: float = 0.0,
    ) -> None:
        self._i = float(actuator.gear_ratio)
        self._inertia = float(actuator.reflected_inertia)
        self._viscous = float(actuator.viscous_friction)
        self._coulomb = float(actuator.coulomb_friction)
        self._gravity = float(actuator.gravity_torque)
        self._dt = float(dt)
        self._l1 = float(params.luenberger_l1)
        self._l2 = float(params.luenberger_l2)
        self._k1 = params.hosm_alpha3 * params.hosm_gain ** (1.0 / 3.0)
        self._k2 = params.hosm_alpha2 * params.hosm_gain**0.5
        self._k3 = params.hosm_alpha1 * params.hosm_gain
        self._b = self._i / self._inertia
        self._z1 = float(initial_motor_position) / self._i
        self._z2 = 0.0
        self._v1 = self._v2 = self._v3 = 0.0

    def step(self, motor_position: float, motor_torque: float) -> tuple[float, float]:
        """Take sample k; return (estimate [N m], load velocity [rad/s]) at sample k."""
        dt = self._dt
        theta = motor_position / self._i
        error = theta - self._z1
        v1_dot = -self._k1 * _py_signed_power(self._v1 - error, 2.0 / 3.0) + self._v2
        v2_dot = -self._k2 * _py_signed_power(self._v2 - v1_dot, 0.5) + self._v3
        v3_dot = -self._k3 * _py_sign(self._v3 - v2_dot)
        self._v1 += dt * v1_dot
        self._v2 += dt * v2_dot
        self._v3 += dt * v3_dot
        estimate = -self._inertia * (self._v3 + self._l2 * self._v1 + self._l1 * self._v2)
        speed = self._z2 + self._v2 + self._l1 * self._v1
        motor_speed = self._i * speed
        u = (
            motor_torque
            - (self._viscous * motor_speed + self._coulomb * _py_sign(motor_speed))
            - self._gravity * math.sin(theta) / self._i
        )
        z1_dot = self._z2 + self._l1 * error
        z2_dot = self._b * u + self._l2 * error
        self._z1 += dt * z1_dot
        self._z2 += dt * z2_dot
        return estimate, speed
