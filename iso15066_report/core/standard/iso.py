"""ISO/TS 15066 body-region limits and the standard's impact-energy model.

The body-region table holds, for every body region of ISO/TS 15066:2016 Annex A, the
quasi-static force limit (Table A.2), the transient force limit (twice the quasi-static one, as in
Table 1 of the source paper), the effective spring constant K and the effective human mass m_H
(Table A.3), and the 29 body locations of Table A.2 with their force and pressure limits. The
values live in one cited data file, ``data/iso_ts_15066_2016.toml``, loaded by
:mod:`iso15066_report.core.standard.limits`; a lab's own table in the same format replaces it
(:func:`load_limits`).

The energy model is Eq. 1-3 of the source paper (ISO/TS 15066 Annex A.3):

- Eq. 1: reduced mass ``mu = (1/m_H + 1/m_R)^-1``;
- Eq. 2: robot mass ``m_R = M/2 + m_L``;
- Eq. 3: ``E_max = F_max^2 / (2 K) = mu v_rel,max^2 / 2``, so ``v_rel,max = F_max / sqrt(mu K)``;
- Eq. 27: force per motor speed ``F_max / theta_dot_M = (l / i) sqrt(mu K)``.

All values are SI inside (N, N/m, kg, m/s, Pa); the table also keeps the standard's own units
(N/mm, N/cm^2) for display.

Examples
--------
>>> from iso15066_report import iso
>>> region = iso.body_region("Abdomen")
>>> region.transient_force_limit
220.0
>>> round(iso.max_relative_speed(region.transient_force_limit, region.spring_constant,
...                              iso.reduced_mass(region.human_mass, 59.19)), 3)
0.45
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from ...errors import UnknownBodyRegionError
from .limits import (
    N_PER_M_PER_N_PER_MM,
    PA_PER_N_PER_CM2,
    BodyArea,
    BodyRegion,
    LimitsFileError,
    LimitsTable,
)
from .limits_file import default_limits, load_limits

__all__ = [
    "BODY_REGIONS", "BodyArea", "BodyRegion", "EnergyModelSpeed", "LIMITS", "LimitsFileError",
    "LimitsTable", "N_PER_M_PER_N_PER_MM", "PA_PER_N_PER_CM2",
    "TRANSIENT_FACTOR", "body_region", "energy_model_speed", "force_per_motor_speed",
    "load_limits", "max_impact_energy", "max_impact_energy_from_pressure", "max_relative_speed",
    "reduced_mass", "region_key", "robot_mass", "robot_mass_from_inertia",
]

#: The package's limits table: ISO/TS 15066:2016 Tables A.2 and A.3, read from the cited data
#: file ``iso15066_report/core/standard/data/iso_ts_15066_2016.toml`` (see :mod:`iso15066_report.core.standard.limits`).
LIMITS: LimitsTable = default_limits()
#: Transient force and pressure limits are this multiple of the quasi-static ones (Table A.2,
#: seed Table 1), as the default table gives it.
TRANSIENT_FACTOR = LIMITS.transient_multiplier

#: The body-region table, canonical key -> region, in the standard's order (head to feet).
BODY_REGIONS: Mapping[str, BodyRegion] = MappingProxyType({r.key: r for r in LIMITS.regions})

_ALIASES: Mapping[str, str] = MappingProxyType(
    {
        "skull": "skull_and_forehead",
        "forehead": "skull_and_forehead",
        "head": "skull_and_forehead",
        "back": "back_and_shoulders",
        "shoulders": "back_and_shoulders",
        "shoulder": "back_and_shoulders",
        "belly": "abdomen",
        "stomach": "abdomen",
        "hip": "pelvis",
        "upper_arm": "upper_arms_and_elbow_joints",
        "upper_arms": "upper_arms_and_elbow_joints",
        "elbow": "upper_arms_and_elbow_joints",
        "lower_arm": "lower_arms_and_wrist_joints",
        "lower_arms": "lower_arms_and_wrist_joints",
        "forearm": "lower_arms_and_wrist_joints",
        "wrist": "lower_arms_and_wrist_joints",
        "hand": "hands_and_fingers",
        "hands": "hands_and_fingers",
        "fingers": "hands_and_fingers",
        "thigh": "thighs_and_knees",
        "thighs": "thighs_and_knees",
        "knee": "thighs_and_knees",
        "knees": "thighs_and_knees",
        "lower_leg": "lower_legs",
        "shin": "lower_legs",
        "calf": "lower_legs",
    }
)


def _normalise(name: str) -> str:
    return "_".join(name.strip().lower().replace("-", " ").replace("_", " ").split())


def region_key(name: str) -> str:
    """Canonical key of a body region given its key, printed name or a friendly alias.

    >>> region_key("Lower legs"), region_key("shin"), region_key("skull-and-forehead")
    ('lower_legs', 'lower_legs', 'skull_and_forehead')
    """
    normalised = _normalise(name)
    if normalised in BODY_REGIONS:
        return normalised
    if normalised in _ALIASES:
        return _ALIASES[normalised]
    raise UnknownBodyRegionError(
        f"unknown body region {name!r}; known regions: {', '.join(BODY_REGIONS)}"
    )


def body_region(name: str, limits: LimitsTable | None = None) -> BodyRegion:
    """The :class:`BodyRegion` for a key, printed name or alias (see :func:`region_key`), from
    ``limits`` (default: the package's table)."""
    key = region_key(name)
    return BODY_REGIONS[key] if limits is None else limits.region(key)


def reduced_mass(human_mass: float, robot_mass: float) -> float:
    """Reduced mass of the two-body collision, Eq. 1.

    Parameters
    ----------
    human_mass : float
        [kg] effective mass of the human body region m_H.
    robot_mass : float
        [kg] effective robot mass m_R at the contact point.

    Returns
    -------
    float
        [kg] ``mu = (1/m_H + 1/m_R)^-1``.

    >>> round(reduced_mass(40.0, 59.19), 2)
    23.87
    """
    if human_mass <= 0 or robot_mass <= 0:
        raise ValueError(f"masses must be positive, got m_H={human_mass}, m_R={robot_mass}")
    return 1.0 / (1.0 / human_mass + 1.0 / robot_mass)


def robot_mass(moving_mass: float, payload: float = 0.0) -> float:
    """Effective robot mass of ISO/TS 15066, Eq. 2: ``m_R = M/2 + m_L``.

    Parameters
    ----------
    moving_mass : float
        [kg] total mass M of the moving parts of the robot.
    payload : float
        [kg] payload m_L.
    """
    if moving_mass < 0 or payload < 0:
        raise ValueError(f"masses must not be negative, got M={moving_mass}, m_L={payload}")
    return moving_mass / 2.0 + payload


def robot_mass_from_inertia(inertia: float, lever_arm: float) -> float:
    """Effective robot mass at the contact point of a single rotating link ``m_R = J / l^2``.

    This is the mass that, moving at the contact speed ``l * theta_dot_L``, carries the link's
    kinetic energy ``J theta_dot_L^2 / 2``; the energy model uses it with J_hat (or J_d) in Eq. 1-3.

    Parameters
    ----------
    inertia : float
        [kg m^2] load-side inertia about the joint (J_hat, or the virtual inertia J_d).
    lever_arm : float
        [m] distance l from the joint axis to the contact point.

    >>> round(robot_mass_from_inertia(1.2445, 0.145), 1)
    59.2
    """
    if inertia <= 0 or lever_arm <= 0:
        raise ValueError(f"inertia and lever arm must be positive, got {inertia}, {lever_arm}")
    return inertia / lever_arm**2


def max_impact_energy(force_limit: float, spring_constant: float) -> float:
    """Maximum impact energy of Eq. 3: ``E_max = F_max^2 / (2 K)``.

    Parameters
    ----------
    force_limit : float
        [N] the permissible force F_max.
    spring_constant : float
        [N/m] the effective spring constant K of the body region.

    Returns
    -------
    float
        [J]

    >>> max_impact_energy(220.0, 10_000.0)
    2.42
    """
    if spring_constant <= 0:
        raise ValueError(f"spring constant must be positive, got {spring_constant}")
    return force_limit**2 / (2.0 * spring_constant)


def max_impact_energy_from_pressure(
    pressure_limit: float, contact_area: float, spring_constant: float
) -> float:
    """Maximum impact energy of Eq. 3 from pressure: ``E_max = A_c^2 p_max^2 / (2 K)``.

    Parameters
    ----------
    pressure_limit : float
        [Pa] permissible pressure p_max.
    contact_area : float
        [m^2] contact surface A_c.
    spring_constant : float
        [N/m] effective spring constant K.
    """
    return max_impact_energy(pressure_limit * contact_area, spring_constant)


def max_relative_speed(force_limit: float, spring_constant: float, reduced_mass: float) -> float:
    """Maximum relative speed from Eq. 3: ``v_rel,max = F_max / sqrt(mu K)``.

    Parameters
    ----------
    force_limit : float
        [N] permissible force F_max.
    spring_constant : float
        [N/m] effective spring constant K.
    reduced_mass : float
        [kg] reduced mass mu of Eq. 1.

    Returns
    -------
    float
        [m/s]

    >>> round(max_relative_speed(220.0, 10_000.0, 23.87), 3)
    0.45
    """
    if spring_constant <= 0 or reduced_mass <= 0:
        raise ValueError(f"K and mu must be positive, got K={spring_constant}, mu={reduced_mass}")
    return force_limit / math.sqrt(reduced_mass * spring_constant)


def force_per_motor_speed(
    lever_arm: float, gear_ratio: float, reduced_mass: float, spring_constant: float
) -> float:
    """Slope of peak force against motor speed, Eq. 27: ``F_max / theta_dot_M = (l/i) sqrt(mu K)``.

    Parameters
    ----------
    lever_arm : float
        [m] link length l to the contact point.
    gear_ratio : float
        [-] i, motor speed over load speed.
    reduced_mass : float
        [kg] mu of Eq. 1.
    spring_constant : float
        [N/m] K of the body region.

    Returns
    -------
    float
        [N s/rad] force per motor speed in rad/s.
    """
    return lever_arm / gear_ratio * math.sqrt(reduced_mass * spring_constant)


@dataclass(frozen=True)
class EnergyModelSpeed:
    """Allowed speeds of the ISO/TS 15066 energy model for one body region (Eq. 1-3).

    Attributes
    ----------
    robot_mass : float
        [kg] m_R used.
    reduced_mass : float
        [kg] mu of Eq. 1.
    contact_speed : float
        [m/s] v_rel,max of Eq. 3 at the contact point.
    load_speed_rpm : float
        [rpm] the same speed at the joint, ``v / l``.
    motor_speed_rpm : float
        [rpm] the same speed at the motor, ``i v / l``.
    """

    #: metrics.json reads this record strictly: an unknown key is an error (pydantic).
    __pydantic_config__ = {"extra": "forbid"}

    robot_mass: float
    reduced_mass: float
    contact_speed: float
    load_speed_rpm: float
    motor_speed_rpm: float


RAD_PER_S_PER_RPM = 2.0 * math.pi / 60.0


def energy_model_speed(
    region: BodyRegion | str,
    inertia: float,
    lever_arm: float,
    gear_ratio: float,
    *,
    force_limit: float | None = None,
) -> EnergyModelSpeed:
    """Maximum speed of a single link by the energy model Eq. 1-3, with ``m_R = J / l^2``.

    Parameters
    ----------
    region : BodyRegion or str
        Body region (or its name).
    inertia : float
        [kg m^2] load-side inertia (J_hat, or the virtual inertia J_d under inertia shaping).
    lever_arm : float
        [m] contact radius l.
    gear_ratio : float
        [-] i.
    force_limit : float, optional
        [N] defaults to the region's transient force limit.

    >>> speed = energy_model_speed("abdomen", 1.2445, 0.145, 222)
    >>> round(speed.robot_mass, 1), round(speed.reduced_mass, 1), round(speed.contact_speed, 3)
    (59.2, 23.9, 0.45)
    >>> round(speed.motor_speed_rpm, -1)
    6580.0
    """
    region = body_region(region) if isinstance(region, str) else region
    limit = region.transient_force_limit if force_limit is None else force_limit
    m_r = robot_mass_from_inertia(inertia, lever_arm)
    mu = reduced_mass(region.human_mass, m_r)
    v = max_relative_speed(limit, region.spring_constant, mu)
    load_rpm = v / lever_arm / RAD_PER_S_PER_RPM
    return EnergyModelSpeed(
        robot_mass=m_r,
        reduced_mass=mu,
        contact_speed=v,
        load_speed_rpm=load_rpm,
        motor_speed_rpm=load_rpm * gear_ratio,
    )
