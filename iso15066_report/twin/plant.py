"""Plant of the virtual twin: the double-inertia actuator of Eq. 4a-c hitting a contact pad.

State ``x = [theta_M, omega_M, theta_L, omega_L]`` ([rad], [rad/s], motor and load side). The
equations, with everything the source paper lumps into Eq. 4 written out:

- gearbox torque (Eq. 4c plus a small structural damping, see below)
  ``tau_s = K_s (theta_M / i - theta_L) + c_s (omega_M / i - omega_L)``;
- motor side (Eq. 4a) ``J_M omega_M' = tau_M - tau_f - tau_s / i`` with the Coulomb-viscous
  friction of Eq. 6, its sign smoothed: ``tau_f = nu omega_M + tau_c tanh(omega_M / omega_s)``;
- load side (Eq. 4b) ``J_L omega_L' = tau_s - tau_g - tau_d`` with gravity Eq. 22
  ``tau_g = G sin(theta_L)`` (0 = link down) and the contact torque ``tau_d = F l``;
- contact pad at load angle ``theta_pad`` in the positive direction of motion: compression
  ``delta = l (theta_L - theta_pad)``, Hunt-Crossley force ``F = max(0, K delta (1 + lambda
  delta'))`` while ``delta > 0`` and 0 otherwise: a spring of the body region's constant K with
  a damping that grows with the compression, so the force starts from 0 at touch-down (no
  Kelvin-Voigt jump), never pulls, and the link can bounce off and come back.

The structural damping ``c_s`` is not in the paper (Eq. 4c is a pure spring); without it the
gearbox mode (about 160 Hz for the default parameters) would ring for ever after each impact.
It is set from a damping ratio of the gearbox mode, :func:`gearbox_damping`.

Integration: classical fourth-order Runge-Kutta with a fixed sub-step (default 10 per 1 ms
control period, 100 us: 0.1 rad of the gearbox mode per step), the motor torque held constant
over the control period (zero-order hold, the drive's current loop taken as ideal). The kernel is
numba-compiled and runs unchanged under ``NUMBA_DISABLE_JIT=1``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..core.actuator.model import ActuatorParams

#: Indices of the state vector.
MOTOR_ANGLE, MOTOR_SPEED, LOAD_ANGLE, LOAD_SPEED = 0, 1, 2, 3

#: ``theta_pad`` meaning "no pad".
NO_PAD = math.inf


@dataclass(frozen=True)
class PlantParams:
    """Numbers of the twin's plant (all SI).

    Attributes
    ----------
    gear_ratio : float
        [-] i.
    motor_inertia, load_inertia : float
        [kg m^2] J_M and J_L of Eq. 4a-b.
    gearbox_stiffness, gearbox_damping : float
        [N m/rad], [N m s/rad] K_s and c_s of Eq. 4c, load side.
    viscous_friction, coulomb_friction : float
        [N m s/rad], [N m] nu and tau_c of Eq. 6, motor side.
    friction_smoothing_speed : float
        [rad/s] omega_s of the smoothed sign ``tanh(omega_M / omega_s)``, motor side.
    gravity_torque : float
        [N m] G of Eq. 22.
    lever_arm : float
        [m] l, joint axis to contact point.
    pad_angle : float
        [rad] load angle where the pad surface is touched (``NO_PAD``: no pad).
    pad_stiffness : float
        [N/m] K of the pad.
    pad_damping : float
        [s/m] Hunt-Crossley damping lambda, ``F = K delta (1 + lambda delta')``; the coefficient
        of restitution is about ``1 - 2/3 lambda v`` at impact speed v.
    """

    gear_ratio: float
    motor_inertia: float
    load_inertia: float
    gearbox_stiffness: float
    gearbox_damping: float
    viscous_friction: float
    coulomb_friction: float
    friction_smoothing_speed: float
    gravity_torque: float
    lever_arm: float
    pad_angle: float = NO_PAD
    pad_stiffness: float = 0.0
    pad_damping: float = 0.0

    def as_array(self) -> np.ndarray:
        """The parameters in the order :func:`integrate_period` expects."""
        return np.array(
            [
                self.gear_ratio,
                self.motor_inertia,
                self.load_inertia,
                self.gearbox_stiffness,
                self.gearbox_damping,
                self.viscous_friction,
                self.coulomb_friction,
                self.friction_smoothing_speed,
                self.gravity_torque,
                self.lever_arm,
                self.pad_angle,
                self.pad_stiffness,
                self.pad_damping,
            ],
            dtype=np.float64,
        )


def gearbox_damping(actuator: ActuatorParams, damping_ratio: float) -> float:
    """Structural damping c_s [N m s/rad] giving the gearbox mode the damping ratio ``zeta``.

    The mode of the two inertias coupled by K_s (Eq. 4, no friction, no gravity) has the modal
    inertia ``J_e = J_L i^2 J_M / (J_L + i^2 J_M)``, so ``c_s = 2 zeta sqrt(K_s J_e)``.

    >>> round(gearbox_damping(ActuatorParams(), 0.05), 2)
    3.02
    """
    j_motor = actuator.gear_ratio**2 * actuator.motor_inertia
    j_modal = actuator.load_inertia * j_motor / (actuator.load_inertia + j_motor)
    return 2.0 * damping_ratio * math.sqrt(actuator.gearbox_stiffness * j_modal)


def gearbox_mode_frequency(actuator: ActuatorParams) -> float:
    """[rad/s] undamped gearbox mode ``sqrt(K_s (1/J_L + 1/(i^2 J_M)))`` (Eq. 12b's pole).

    >>> round(gearbox_mode_frequency(ActuatorParams()))
    994
    """
    j_motor = actuator.gear_ratio**2 * actuator.motor_inertia
    return math.sqrt(actuator.gearbox_stiffness * (1.0 / actuator.load_inertia + 1.0 / j_motor))


@njit(cache=True)
def contact_force(load_angle: float, load_speed: float, p: np.ndarray) -> float:
    """[N] pad force, compression only (see the module docstring)."""
    lever_arm = p[9]
    compression = lever_arm * (load_angle - p[10])
    if not compression > 0.0:  # also False for the NO_PAD angle (inf) and NaN
        return 0.0
    force = p[11] * compression * (1.0 + p[12] * lever_arm * load_speed)  # Hunt-Crossley
    return force if force > 0.0 else 0.0


@njit(cache=True)
def _derivative(x: np.ndarray, motor_torque: float, p: np.ndarray, out: np.ndarray) -> None:
    i = p[0]
    gearbox = p[3] * (x[0] / i - x[2]) + p[4] * (x[1] / i - x[3])  # Eq. 4c (+ c_s)
    friction = p[5] * x[1] + p[6] * math.tanh(x[1] / p[7])  # Eq. 6, smoothed sign
    gravity = p[8] * math.sin(x[2])  # Eq. 22
    disturbance = contact_force(x[2], x[3], p) * p[9]
    out[0] = x[1]
    out[1] = (motor_torque - friction - gearbox / i) / p[1]  # Eq. 4a
    out[2] = x[3]
    out[3] = (gearbox - gravity - disturbance) / p[2]  # Eq. 4b


@njit(cache=True)
def integrate_period(
    state: np.ndarray,
    motor_torque: float,
    substeps: int,
    dt: float,
    p: np.ndarray,
    force_out: np.ndarray,
) -> None:
    """Advance ``state`` in place by ``substeps`` RK4 steps of ``dt`` [s] at constant tau_M.

    ``force_out[j]`` receives the pad force [N] at the start of sub-step ``j``.
    """
    k1 = np.empty(4)
    k2 = np.empty(4)
    k3 = np.empty(4)
    k4 = np.empty(4)
    y = np.empty(4)
    for j in range(substeps):
        force_out[j] = contact_force(state[2], state[3], p)
        _derivative(state, motor_torque, p, k1)
        for n in range(4):
            y[n] = state[n] + 0.5 * dt * k1[n]
        _derivative(y, motor_torque, p, k2)
        for n in range(4):
            y[n] = state[n] + 0.5 * dt * k2[n]
        _derivative(y, motor_torque, p, k3)
        for n in range(4):
            y[n] = state[n] + dt * k3[n]
        _derivative(y, motor_torque, p, k4)
        for n in range(4):
            state[n] += dt / 6.0 * (k1[n] + 2.0 * k2[n] + 2.0 * k3[n] + k4[n])
