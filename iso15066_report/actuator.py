"""Actuator model of the source paper: parameters, reflected inertia, Wolfrom kinematics, bandwidth.

(Skeleton laid by the integrator; issue 2 fills in the functions. The parameter classes below are
the shared contract: other modules import them, so change field names only with everyone.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ActuatorParams:
    """Parameters of the single-joint Wolfrom actuator (defaults: seed Table 2).

    Attributes
    ----------
    gear_ratio : float
        [-] i, motor speed over load speed (Table 2: 222).
    reflected_inertia : float
        [kg m^2] J_hat, total load-side reflected inertia (Table 2: 1.2445), Eq. 17.
    lever_arm : float
        [m] l, link length from the joint axis to the contact point (Table 2: 0.145).
    viscous_friction : float
        [N m s/rad] nu of Eq. 6, motor side (Table 2: 0.1 uN m s).
    coulomb_friction : float
        [N m] tau_c of Eq. 6, motor side (Table 2: 0.0065).
    gravity_torque : float
        [N m] G of Eq. 22, load-side gravity torque of the link at theta_L = 90 deg. The paper
        gives no value; the default is a 1 kg link with its centre of mass at 0.145 m.
    torque_constant : float
        [N m/A] motor torque constant, to turn logged current into motor torque (Maxon EC45
        250 W, 24 V class).
    load_inertia : float
        [kg m^2] J_L of Eq. 5b, chosen so that S_JL = J_L / J_hat = 2.50 % (seed Section 5.5).
    gearbox_stiffness : float
        [N m/rad] K_s of Eq. 4c, load side. Not given in the paper; a typical value for a
        compact planetary stage, used by the twin and the bandwidth analysis.
    gearbox_efficiency : float
        [-] eta, used for the efficiency sensitivity S_eta (seed Section 3.3: 85 %).
    max_motor_torque : float
        [N m] motor torque saturation used by the twin.
    """

    gear_ratio: float = 222.0
    reflected_inertia: float = 1.2445
    lever_arm: float = 0.145
    viscous_friction: float = 0.1e-6
    coulomb_friction: float = 0.0065
    gravity_torque: float = 1.42
    torque_constant: float = 0.0302
    load_inertia: float = 0.025 * 1.2445
    gearbox_stiffness: float = 3.0e4
    gearbox_efficiency: float = 0.85
    max_motor_torque: float = 1.0

    @property
    def motor_inertia(self) -> float:
        """[kg m^2] J_M of Eq. 17 that makes ``J_L + i^2 J_M = J_hat``."""
        return (self.reflected_inertia - self.load_inertia) / self.gear_ratio**2


@dataclass(frozen=True)
class ControllerParams:
    """Impedance-controller parameters of Eq. 21 (defaults: seed Table 2).

    Attributes
    ----------
    inertia_ratio : float
        [-] J_hat / J_d, how much the observer-based controller shrinks the inertia (Table 2: 2).
    damping : float
        [N m s/rad] C_d, virtual damping (Table 2: 3.4).
    stiffness : float
        [N m/rad] K_d, virtual stiffness (Table 2: 5).
    """

    inertia_ratio: float = 2.0
    damping: float = 3.4
    stiffness: float = 5.0

    def virtual_inertia(self, reflected_inertia: float) -> float:
        """[kg m^2] J_d = J_hat / (J_hat / J_d)."""
        return reflected_inertia / self.inertia_ratio


RPM = 2.0 * math.pi / 60.0  # rad/s per rpm
