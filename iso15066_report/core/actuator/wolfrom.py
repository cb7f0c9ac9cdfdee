"""The Wolfrom gearbox of seed Figure 2: tooth counts, its ratios by the Willis equations
(Eq. 7-8) and its inertia reflected to the motor side (Eq. 9-10, the carrier reflected by
``i_w^2``, erratum 1, planet counts as parameters) [kg m^2].
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class WolfromTeeth:
    """Tooth counts Z_j of the Wolfrom gearbox of seed Figure 2.

    Attributes
    ----------
    sun, planet_sun, planet_a, ring_a, planet_b, ring_b : int
        Z_S, Z_Ps, Z_Pa, Z_Ra (fixed ring), Z_Pb, Z_Rb (output ring). The stepped planet Ps, Pa,
        Pb is one rigid body.
    """

    sun: int
    planet_sun: int
    planet_a: int
    ring_a: int
    planet_b: int
    ring_b: int


@dataclass(frozen=True)
class WolfromRatios:
    """Speed ratios of Eq. 10 [-]: i_a = omega_P / omega_C, i_0 = omega_S / omega_C,
    i_w = omega_C / omega_Rb and the total i = omega_S / omega_Rb = i_0 i_w."""

    i_a: float
    i_0: float
    i_w: float
    i: float


def wolfrom_ratios(teeth: WolfromTeeth) -> WolfromRatios:
    """Closed-form ratios of Eq. 10 (from Eq. 7 with the ring Ra fixed, omega_Ra = 0).

    Eq. 7b gives ``omega_P = (1 - Z_Ra / Z_Pa) omega_C = i_a omega_C``; Eq. 7a then
    ``omega_S = (1 + Z_Ra Z_Ps / (Z_Pa Z_S)) omega_C``; Eq. 7c
    ``omega_Rb = (1 - Z_Pb Z_Ra / (Z_Pa Z_Rb)) omega_C``.

    A set of tooth counts with the paper's i = 222:

    >>> r = wolfrom_ratios(WolfromTeeth(sun=13, planet_sun=13, planet_a=33, ring_a=39,
    ...                                 planet_b=31, ring_b=37))
    >>> round(r.i_a, 4), round(r.i_0, 4), round(r.i_w, 2), round(r.i, 6)
    (-0.1818, 2.1818, 101.75, 222.0)
    """
    t = teeth
    i_a = 1.0 - t.ring_a / t.planet_a
    i_0 = 1.0 + t.ring_a * t.planet_sun / (t.planet_a * t.sun)
    inverse_i_w = 1.0 - t.planet_b * t.ring_a / (t.planet_a * t.ring_b)
    if inverse_i_w == 0.0:
        raise ValueError(f"tooth counts {teeth} lock the output ring (Z_Pb Z_Ra = Z_Pa Z_Rb)")
    i_w = 1.0 / inverse_i_w
    return WolfromRatios(i_a=i_a, i_0=i_0, i_w=i_w, i=i_0 * i_w)


@dataclass(frozen=True)
class WolfromInertias:
    """Mass moments of inertia of the gearbox parts about their own axes [kg m^2] (from CAD).

    Attributes
    ----------
    carrier, sun, ring_b : float
        J_C (include the planets' orbital m r^2 here), J_S, J_Rb.
    planet_sun, planet_a, planet_b : float
        J_Ps, J_Pa, J_Pb of one planet.
    """

    carrier: float
    sun: float
    ring_b: float
    planet_sun: float
    planet_a: float
    planet_b: float


def gearbox_inertia(
    teeth: WolfromTeeth,
    inertias: WolfromInertias,
    planets_sun: int = 2,
    planets_ab: int = 4,
) -> float:
    """Load-side reflected gearbox inertia J_G, Eq. 8-9 with erratum 1 [kg m^2].

    ``J_G = i_w^2 J_C + (i_a i_w)^2 (n_s J_Ps + n_ab (J_Pa + J_Pb)) + i^2 J_S + J_Rb``: each part
    reflects with the square of its speed over the output speed (Eq. 8), and
    ``omega_C / omega_Rb = i_w`` (the printed Eq. 9 has i_0^2 for the carrier). The planet counts
    n_s, n_ab default to the paper's 2 and 4.
    """
    r = wolfrom_ratios(teeth)
    j = inertias
    planets = planets_sun * j.planet_sun + planets_ab * (j.planet_a + j.planet_b)
    return r.i_w**2 * j.carrier + (r.i_a * r.i_w) ** 2 * planets + r.i**2 * j.sun + j.ring_b
