"""Actuator model of the source paper: parameters, reflected inertia, sensitivities, impedance.

- Eq. 5 and 17: motor- and load-side inertias, total reflected inertia ``J = J_L / eta + i^2 J_M``
  (``eta = 1`` gives Eq. 17), the sensitivities S_JL and S_eta (erratum 5);
- Eq. 24: the open-loop period of the shaped impedance.

The Wolfrom gearbox (Eq. 7-10) is :mod:`.wolfrom`, the drive bandwidths (Eq. 11-15, Figure 3)
:mod:`.bandwidth`; ``from iso15066_report.core.actuator import ...`` gives all of them.

All SI: kg m^2, N m/rad (load-side stiffness K_s), rad/s.

Examples
--------
>>> act = ActuatorParams()
>>> round(load_inertia_sensitivity(act.load_inertia, act.motor_inertia, act.gear_ratio), 4)
0.025
>>> round(open_loop_period(act.reflected_inertia, 3.2), 2)          # Section 5.2
3.92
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
        [kg m^2] J_L of Eq. 5b, chosen so that S_JL = J_L / J_hat = 2.50 % (seed Section 5.5);
        J_M follows from Eq. 17 (:attr:`motor_inertia`). The paper's other two figures do not
        fit these (nor any one pair J_L, J_M): the corrected S_eta at eta = 0.85 is then
        -2.93 %, not "approximately 2.5 %" (2.49 % is eta times 2.93 %, i.e. J_L / (J_L / eta +
        i^2 J_M)), and at i = 10 with the same inertias it is -93.7 %, not 91.0 %. S_JL is kept
        because it is the one figure given to three digits.
    gearbox_stiffness : float
        [N m/rad] K_s of Eq. 4c, load side. Not given in the paper; a typical value for a
        compact planetary stage, used by the twin and the bandwidth analysis.
    gearbox_efficiency : float
        [-] eta, used for the efficiency sensitivity S_eta (seed Section 3.3: 85 %).
    max_motor_torque : float
        [N m] motor torque saturation used by the twin.
    """

    #: metrics.json reads this record strictly: an unknown key is an error (pydantic).
    __pydantic_config__ = {"extra": "forbid"}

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

    #: metrics.json reads this record strictly: an unknown key is an error (pydantic).
    __pydantic_config__ = {"extra": "forbid"}

    inertia_ratio: float = 2.0
    damping: float = 3.4
    stiffness: float = 5.0

    def virtual_inertia(self, reflected_inertia: float) -> float:
        """[kg m^2] J_d = J_hat / (J_hat / J_d)."""
        return reflected_inertia / self.inertia_ratio


RPM = 2.0 * math.pi / 60.0  # rad/s per rpm


# ---------------------------------------------------------------------------------------------
# Inertias, Eq. 5 and 17
# ---------------------------------------------------------------------------------------------


def motor_side_inertia(motor: float, motor_flange: float = 0.0) -> float:
    """[kg m^2] J_M of Eq. 5a: ``J_motor + J_motor-flange``."""
    return motor + motor_flange


def load_side_inertia(gearbox: float, load_flange: float = 0.0, robot: float = 0.0) -> float:
    """[kg m^2] J_L of Eq. 5b: ``J_G + J_load-flange + J_robot``.

    J_G is the reflected gearbox inertia of :func:`gearbox_inertia`.
    """
    return gearbox + load_flange + robot


def reflected_inertia(
    load_inertia: float, motor_inertia: float, gear_ratio: float, efficiency: float = 1.0
) -> float:
    """Total load-side reflected inertia, Eq. 17 with gearbox efficiency.

    Parameters
    ----------
    load_inertia : float
        [kg m^2] J_L.
    motor_inertia : float
        [kg m^2] J_M.
    gear_ratio : float
        [-] i.
    efficiency : float
        [-] eta; 1 gives Eq. 17 ``J = J_L + i^2 J_M``, otherwise ``J = J_L / eta + i^2 J_M``
        (Verstraten et al. 2015, seed Section 3.3).

    Returns
    -------
    float
        [kg m^2]

    >>> act = ActuatorParams()
    >>> round(reflected_inertia(act.load_inertia, act.motor_inertia, act.gear_ratio), 4)
    1.2445
    """
    if not 0.0 < efficiency <= 1.0:
        raise ValueError(f"efficiency must be in (0, 1], got {efficiency}")
    return load_inertia / efficiency + gear_ratio**2 * motor_inertia


def load_inertia_sensitivity(load_inertia: float, motor_inertia: float, gear_ratio: float) -> float:
    """S_JL = (J_L / J) dJ/dJ_L = J_L / (J_L + i^2 J_M) (seed Section 5.5) [-].

    Tends to 0 as i grows: the motor dominates the reflected inertia.
    """
    return load_inertia / (load_inertia + gear_ratio**2 * motor_inertia)


def efficiency_sensitivity(
    load_inertia: float, motor_inertia: float, gear_ratio: float, efficiency: float
) -> float:
    """S_eta = (eta / J) dJ/d eta of ``J = J_L / eta + i^2 J_M`` [-], erratum 5.

    ``dJ/d eta = -J_L / eta^2``, so ``S_eta = -J_L / (J_L + eta i^2 J_M)``; the form printed
    after Eq. 17, ``-J_L / (eta^2 J_M + J_L)``, lacks the i^2 (and has eta squared).

    >>> act = ActuatorParams()
    >>> round(efficiency_sensitivity(act.load_inertia, act.motor_inertia, 222, 0.85), 4)
    -0.0293
    """
    return -load_inertia / (load_inertia + efficiency * gear_ratio**2 * motor_inertia)


def open_loop_period(virtual_inertia: float, virtual_stiffness: float) -> float:
    """Period of the undamped shaped impedance, Eq. 24: ``T = 2 pi sqrt(J_d / K_d)`` [s].

    >>> round(open_loop_period(1.2445, 3.2), 2)
    3.92
    """
    if virtual_inertia <= 0 or virtual_stiffness <= 0:
        raise ValueError(
            f"J_d and K_d must be positive, got {virtual_inertia}, {virtual_stiffness}"
        )
    return 2.0 * math.pi * math.sqrt(virtual_inertia / virtual_stiffness)
