"""One step of each disturbance observer (the equations: :mod:`.estimators`), compiled by numba.

Each observer's equations are written once, in a step function that advances its state by one
sample: :func:`simple_step` (Eq. 18) and :func:`hosm_step` (Eq. 16, 19, 20). The streaming
objects of :mod:`.streaming` call the step once per sample (what a 1 kHz controller runs); the
whole-log loops :func:`simple_log` and :func:`hosm_log` call it for every sample of a log. All
four are ``numba.njit(cache=True)`` (no ``fastmath``: the same IEEE double operations in the same
order as the plain function); where numba is not installed they run as plain Python, with the
same bits.

State and parameters are float64 arrays (see :func:`simple_parameters`,
:func:`hosm_parameters`, :func:`simple_state`, :func:`hosm_state`), so one compiled signature
serves every actuator and gain.

Importing this module imports numba: :mod:`.estimators` and :mod:`.streaming` import it when an
observer first runs.
"""

from __future__ import annotations

import math

import numpy as np

try:
    from numba import njit
except ImportError:  # numba not installed: the same functions as plain Python

    def njit(**_options):  # type: ignore[no-redef]
        return lambda function: function


# ---------------------------------------------------------------------------------------------
# Simple DOB, Eq. 18
# ---------------------------------------------------------------------------------------------

#: Indices of the simple DOB's parameter array.
S_DT, S_I, S_J, S_NU, S_TAU_C, S_G, S_GAIN = range(7)
#: Indices of its state: theta_M,k-1 [rad], low-passed speed [rad/s], tau_M,k-1, tau_M,k-2
#: [N m], low-passed drive i tau_M - tau_g [N m], 1.0 once the first sample started the filters.
S_POSITION, S_SPEED, S_TORQUE_1, S_TORQUE_2, S_DRIVE, S_STARTED = range(6)


def simple_parameters(dt: float, gear_ratio: float, inertia: float, viscous: float,
                      coulomb: float, gravity: float, lowpass_gain: float) -> np.ndarray:
    """[s, -, kg m^2, N m s/rad, N m, N m, -] the simple DOB's parameter array."""
    return np.array([dt, gear_ratio, inertia, viscous, coulomb, gravity, lowpass_gain],
                    dtype=np.float64)


def simple_state(initial_motor_position: float) -> np.ndarray:
    """The simple DOB at rest at encoder angle ``initial_motor_position`` [rad]."""
    state = np.zeros(6)
    state[S_POSITION] = initial_motor_position
    return state


@njit(cache=True)
def simple_step(state: np.ndarray, p: np.ndarray, motor_position: float,
                motor_torque: float) -> tuple[float, float]:
    """Sample k of the simple DOB: (estimate [N m], load speed [rad/s]); ``state`` advanced.

    The estimate uses positions up to k and torques up to k - 1 (sample 0 also uses
    ``motor_torque``, to start the filters)."""
    dt, i, inertia, gravity, gain = p[S_DT], p[S_I], p[S_J], p[S_G], p[S_GAIN]
    if state[S_STARTED] == 0.0:
        state[S_STARTED] = 1.0
        state[S_TORQUE_1] = motor_torque
        state[S_TORQUE_2] = motor_torque
        state[S_DRIVE] = i * motor_torque - gravity * math.sin(state[S_POSITION] / i)
    previous_position = state[S_POSITION]
    speed = state[S_SPEED]
    raw_speed = (motor_position - previous_position) / dt
    new_speed = speed + gain * (raw_speed - speed)
    acceleration = (new_speed - speed) / dt  # low-passed second difference, motor side
    speed = new_speed
    # i tau_M - tau_g at the centre of the second-difference stencil, low-passed alike
    raw_drive = i * 0.5 * (state[S_TORQUE_1] + state[S_TORQUE_2]) - gravity * math.sin(
        previous_position / i
    )
    drive = state[S_DRIVE] + gain * (raw_drive - state[S_DRIVE])
    sign = 1.0 if speed > 0.0 else (-1.0 if speed < 0.0 else 0.0)
    friction = p[S_NU] * speed + p[S_TAU_C] * sign  # Eq. 6, motor side
    # Eq. 18 with load-side friction i tau_f (erratum 4) and gravity Eq. 22
    estimate = drive - i * friction - inertia * acceleration / i
    state[S_POSITION] = motor_position
    state[S_SPEED] = speed
    state[S_DRIVE] = drive
    state[S_TORQUE_2] = state[S_TORQUE_1]
    state[S_TORQUE_1] = motor_torque
    return estimate, speed / i


@njit(cache=True)
def simple_log(state: np.ndarray, p: np.ndarray, motor_position: np.ndarray,
               motor_torque: np.ndarray, estimate: np.ndarray,
               load_velocity: np.ndarray) -> None:
    """:func:`simple_step` over every sample of a log, into ``estimate``, ``load_velocity``."""
    for k in range(motor_position.shape[0]):
        estimate[k], load_velocity[k] = simple_step(state, p, motor_position[k], motor_torque[k])


# ---------------------------------------------------------------------------------------------
# HOSM DOB, Eq. 16, 19, 20
# ---------------------------------------------------------------------------------------------

#: Indices of the HOSM DOB's parameter array: k1..k3 are Eq. 19's alpha_3 N^(1/3),
#: alpha_2 N^(1/2), alpha_1 N.
H_DT, H_I, H_J, H_NU, H_TAU_C, H_G, H_L1, H_L2, H_K1, H_K2, H_K3 = range(11)
#: Indices of its state: Luenberger z1 [rad], z2 [rad/s] (load side), differentiator v1..v3.
H_Z1, H_Z2, H_V1, H_V2, H_V3 = range(5)


def hosm_parameters(dt: float, gear_ratio: float, inertia: float, viscous: float,
                    coulomb: float, gravity: float, l1: float, l2: float, gain: float,
                    alpha1: float, alpha2: float, alpha3: float) -> np.ndarray:
    """The HOSM DOB's parameter array (Eq. 19's gains from N and alpha_1..3)."""
    return np.array([dt, gear_ratio, inertia, viscous, coulomb, gravity, l1, l2,
                     alpha3 * gain ** (1.0 / 3.0), alpha2 * gain**0.5, alpha1 * gain],
                    dtype=np.float64)


def hosm_state(initial_motor_position: float, gear_ratio: float) -> np.ndarray:
    """The HOSM DOB at ``initial_motor_position / i`` [rad], zero speed, differentiator at 0."""
    state = np.zeros(5)
    state[H_Z1] = initial_motor_position / gear_ratio
    return state


@njit(cache=True)
def hosm_step(state: np.ndarray, p: np.ndarray, motor_position: float,
              motor_torque: float) -> tuple[float, float]:
    """Sample k of the HOSM DOB: (estimate [N m], load speed [rad/s]); ``state`` advanced."""
    dt, i, inertia, l1, l2 = p[H_DT], p[H_I], p[H_J], p[H_L1], p[H_L2]
    z1, z2, v1, v2, v3 = state[H_Z1], state[H_Z2], state[H_V1], state[H_V2], state[H_V3]
    theta = motor_position / i
    error = theta - z1  # output error theta_L - C z
    # Levant differentiator, Eq. 19 with the 1/2 exponent of erratum 2
    x = v1 - error  # |x|^(2/3) sign(x)
    power = x ** (2.0 / 3.0) if x > 0.0 else (-((-x) ** (2.0 / 3.0)) if x < 0.0 else 0.0)
    v1_dot = -p[H_K1] * power + v2
    x = v2 - v1_dot  # |x|^(1/2) sign(x), correctly rounded sqrt in numba and Python
    root = math.sqrt(x) if x > 0.0 else (-math.sqrt(-x) if x < 0.0 else 0.0)
    v2_dot = -p[H_K2] * root + v3
    x = v3 - v2_dot
    v3_dot = -p[H_K3] * (1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0))
    v1 += dt * v1_dot
    v2 += dt * v2_dot
    v3 += dt * v3_dot
    estimate = -inertia * (v3 + l2 * v1 + l1 * v2)  # Eq. 20
    speed = z2 + v2 + l1 * v1  # corrected load speed x2 = z2 + e1' + l1 e1
    motor_speed = i * speed
    sign = 1.0 if motor_speed > 0.0 else (-1.0 if motor_speed < 0.0 else 0.0)
    u = motor_torque - (p[H_NU] * motor_speed + p[H_TAU_C] * sign) - p[H_G] * math.sin(theta) / i
    z1_dot = z2 + l1 * error
    z2_dot = (i / inertia) * u + l2 * error
    state[H_Z1] = z1 + dt * z1_dot
    state[H_Z2] = z2 + dt * z2_dot
    state[H_V1] = v1
    state[H_V2] = v2
    state[H_V3] = v3
    return estimate, speed


@njit(cache=True)
def hosm_log(state: np.ndarray, p: np.ndarray, motor_position: np.ndarray,
             motor_torque: np.ndarray, estimate: np.ndarray, load_velocity: np.ndarray) -> None:
    """:func:`hosm_step` over every sample of a log, into ``estimate``, ``load_velocity``."""
    for k in range(motor_position.shape[0]):
        estimate[k], load_velocity[k] = hosm_step(state, p, motor_position[k], motor_torque[k])
