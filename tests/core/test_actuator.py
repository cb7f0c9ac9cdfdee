"""Actuator model: inertias and sensitivities (Eq. 17), Wolfrom kinematics (Eq. 7-10), gearbox
inertia (Eq. 8-9), bandwidths (Eq. 11-15), open-loop period (Eq. 24)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iso15066_report.core.actuator.model import (ActuatorParams, ControllerParams,
                                                 efficiency_sensitivity, load_inertia_sensitivity,
                                                 open_loop_period, reflected_inertia)
from iso15066_report.core.actuator.wolfrom import (WolfromInertias, WolfromTeeth, gearbox_inertia,
                                                   wolfrom_ratios)
from iso15066_report.core.actuator.bandwidth import (backward_bandwidth, backward_drive_transfer,
                                                     forward_bandwidth, forward_drive_transfer,
                                                     solve_bandwidth)
from iso15066_report.assessment.campaign.actuator_design import bandwidth_grid

ACT = ActuatorParams()
J_L, J_M, I, K_S = ACT.load_inertia, ACT.motor_inertia, ACT.gear_ratio, ACT.gearbox_stiffness


# --- inertias and sensitivities ------------------------------------------------------------


def test_table2_defaults() -> None:
    """Seed Table 2: i = 222, J_hat = 1.2445 kg m^2, l = 0.145 m, nu = 0.1 uN m s,
    tau_c = 0.0065 N m, J_hat / J_d = 2, C_d = 3.4, K_d = 5."""
    assert (ACT.gear_ratio, ACT.reflected_inertia, ACT.lever_arm) == (222.0, 1.2445, 0.145)
    assert (ACT.viscous_friction, ACT.coulomb_friction) == (0.1e-6, 0.0065)
    ctl = ControllerParams()
    assert (ctl.inertia_ratio, ctl.damping, ctl.stiffness) == (2.0, 3.4, 5.0)
    assert ctl.virtual_inertia(ACT.reflected_inertia) == pytest.approx(1.2445 / 2, rel=1e-15)


def test_default_inertias_reproduce_j_hat_by_eq17() -> None:
    """J_L + i^2 J_M = J_hat (Eq. 17, eta = 1), to rounding."""
    assert reflected_inertia(J_L, J_M, I) == pytest.approx(1.2445, rel=1e-14)


def test_reflected_inertia_with_efficiency_divides_load_part_only() -> None:
    """J = J_L / eta + i^2 J_M (Verstraten et al., seed Section 3.3): at eta = 0.85 the load part
    0.0311125 kg m^2 grows by 1/0.85, +0.00549 kg m^2."""
    j = reflected_inertia(J_L, J_M, I, efficiency=0.85)
    assert j - 1.2445 == pytest.approx(0.0311125 * (1 / 0.85 - 1), rel=1e-10)
    with pytest.raises(ValueError, match="efficiency"):
        reflected_inertia(J_L, J_M, I, efficiency=1.2)


def test_load_inertia_sensitivity_is_the_papers_2p50_percent() -> None:
    """Seed Section 5.5: S_JL = 2.50 % for the actuator of Table 2."""
    assert load_inertia_sensitivity(J_L, J_M, I) == pytest.approx(0.0250, abs=5e-6)


def test_efficiency_sensitivity_is_logarithmic_derivative() -> None:
    """Erratum 5: S_eta = (eta / J) dJ/d eta of J = J_L / eta + i^2 J_M, checked by a central
    difference (step 1e-6, error O(h^2) ~ 1e-12); equals -J_L / (J_L + eta i^2 J_M). The form
    printed after Eq. 17, -J_L / (eta^2 J_M + J_L), is -99.9 % here, not a small number."""
    eta, h = 0.85, 1e-6
    numeric = eta / reflected_inertia(J_L, J_M, I, eta) * (
        reflected_inertia(J_L, J_M, I, eta + h) - reflected_inertia(J_L, J_M, I, eta - h)
    ) / (2 * h)
    corrected = efficiency_sensitivity(J_L, J_M, I, eta)
    assert corrected == pytest.approx(numeric, rel=1e-8)
    assert corrected == pytest.approx(-J_L / (J_L + eta * I**2 * J_M), rel=1e-14)
    printed = -J_L / (eta**2 * J_M + J_L)
    assert printed == pytest.approx(-0.9994, abs=1e-4)


def test_papers_efficiency_figures_do_not_fit_its_s_jl() -> None:
    """With S_JL = 2.50 % the corrected S_eta(0.85) is -2.93 %; the paper's "approximately
    2.5 %" is 0.85 x 2.93 % = 2.49 %. At i = 10 with the same J_L, J_M: -93.7 %, the paper says
    91.0 %. Documented in ActuatorParams.load_inertia."""
    assert efficiency_sensitivity(J_L, J_M, I, 0.85) == pytest.approx(-0.0293, abs=5e-5)
    assert -0.85 * efficiency_sensitivity(J_L, J_M, I, 0.85) == pytest.approx(0.0249, abs=5e-5)
    assert efficiency_sensitivity(J_L, J_M, 10.0, 0.85) == pytest.approx(-0.937, abs=5e-4)


def test_sensitivities_vanish_for_large_gear_ratio() -> None:
    """Both tend to 0 as i -> infinity (seed Sections 3.3 and 5.5): at i = 1e5, below 1e-6."""
    assert load_inertia_sensitivity(J_L, J_M, 1e5) < 1e-6
    assert abs(efficiency_sensitivity(J_L, J_M, 1e5, 0.85)) < 1e-6


# --- Wolfrom kinematics ---------------------------------------------------------------------


def _random_teeth(rng: np.random.Generator) -> WolfromTeeth:
    while True:
        sun, planet_sun, planet_a, planet_b = (int(z) for z in rng.integers(10, 40, size=4))
        ring_a = sun + 2 * planet_sun + int(rng.integers(-3, 4))
        ring_b = ring_a + int(rng.integers(-4, 5))
        if ring_b > planet_b and planet_b * ring_a != planet_a * ring_b:
            return WolfromTeeth(sun, planet_sun, planet_a, ring_a, planet_b, ring_b)


def _willis_speeds(t: WolfromTeeth, carrier_speed: float = 1.0) -> dict[str, float]:
    """Solve Eq. 7a-c numerically (omega_Ra = 0, one rigid stepped planet) for the other speeds.

    Unknowns x = (omega_S, omega_P, omega_Rb); each Willis ratio multiplied out is linear in x.
    """
    c = carrier_speed
    a = np.array(
        [
            [t.sun, t.planet_sun, 0.0],  # 7a: Z_S (w_S - w_C) = -Z_Ps (w_P - w_C)
            [0.0, t.planet_a, 0.0],  # 7b: Z_Pa (w_P - w_C) = Z_Ra (0 - w_C)
            [0.0, t.planet_b, -t.ring_b],  # 7c: Z_Pb (w_P - w_C) = Z_Rb (w_Rb - w_C)
        ]
    )
    b = np.array(
        [
            (t.sun + t.planet_sun) * c,
            (t.planet_a - t.ring_a) * c,
            (t.planet_b - t.ring_b) * c,
        ]
    )
    sun, planet, ring_b = np.linalg.solve(a, b)
    # the solution satisfies the Willis equations as printed (ratio form)
    assert (sun - c) / (planet - c) == pytest.approx(-t.planet_sun / t.sun, rel=1e-9)
    assert (planet - c) / (0.0 - c) == pytest.approx(t.ring_a / t.planet_a, rel=1e-9)
    assert (planet - c) / (ring_b - c) == pytest.approx(t.ring_b / t.planet_b, rel=1e-9)
    return {"sun": sun, "planet": planet, "ring_b": ring_b, "carrier": c}


def test_wolfrom_closed_forms_match_numerical_willis_solution() -> None:
    """Eq. 10a-d against Eq. 7 solved numerically for 200 random tooth counts (rel 1e-9: the
    solve is well conditioned, |i| up to ~1e3 loses about three digits)."""
    rng = np.random.default_rng(15066)
    for _ in range(200):
        teeth = _random_teeth(rng)
        w = _willis_speeds(teeth)
        r = wolfrom_ratios(teeth)
        assert r.i_a == pytest.approx(w["planet"] / w["carrier"], rel=1e-9)
        assert r.i_0 == pytest.approx(w["sun"] / w["carrier"], rel=1e-9)
        assert r.i_w == pytest.approx(w["carrier"] / w["ring_b"], rel=1e-9)
        assert r.i == pytest.approx(w["sun"] / w["ring_b"], rel=1e-9)


def test_gearbox_inertia_is_eq8_sum_with_carrier_by_i_w_squared() -> None:
    """Eq. 8 (sum of (omega_j / omega_Rb)^2 J_j over the parts, speeds from the numerical Willis
    solution) equals gearbox_inertia for random parts; the printed Eq. 9 (carrier by i_0^2)
    does not (erratum 1)."""
    rng = np.random.default_rng(9)
    for _ in range(50):
        teeth = _random_teeth(rng)
        j = WolfromInertias(*(float(x) for x in rng.uniform(1e-6, 1e-4, size=6)))
        n_s, n_ab = int(rng.integers(1, 6)), int(rng.integers(1, 6))
        w = _willis_speeds(teeth)
        out = w["ring_b"]
        energy_sum = (
            (w["carrier"] / out) ** 2 * j.carrier
            + (w["planet"] / out) ** 2 * (n_s * j.planet_sun + n_ab * (j.planet_a + j.planet_b))
            + (w["sun"] / out) ** 2 * j.sun
            + j.ring_b
        )
        assert gearbox_inertia(teeth, j, n_s, n_ab) == pytest.approx(energy_sum, rel=1e-9)
    r = wolfrom_ratios(teeth)
    carrier_only = WolfromInertias(1e-4, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert gearbox_inertia(teeth, carrier_only) == pytest.approx(r.i_w**2 * 1e-4, rel=1e-12)
    assert abs(r.i_w**2 - r.i_0**2) > 0.01 * r.i_w**2  # the printed form is a different number


# --- bandwidths -----------------------------------------------------------------------------


@pytest.mark.parametrize("gear_ratio", [5.0, 30.0, 222.0, 1000.0])
@pytest.mark.parametrize("inertia_ratio", [0.1, 1.0, 100.0])
def test_eq15_equals_numerical_solution_of_eq13_for_b(
    gear_ratio: float, inertia_ratio: float
) -> None:
    """Erratum 6: Eq. 15 is exact for the undamped B(s); Brent's solve of Eq. 13 to 1e-12 rel."""
    j_m = J_L / inertia_ratio
    numeric = solve_bandwidth(backward_drive_transfer, J_L, j_m, gear_ratio, K_S)
    assert backward_bandwidth(J_L, j_m, gear_ratio, K_S) == pytest.approx(numeric, rel=1e-10)
    # Eq. 14 in terms of alpha^2 = J_L / J_M is the same number
    eq14 = (1 + math.sqrt(2)) * K_S / J_L * (1 + inertia_ratio / gear_ratio**2)
    assert math.sqrt(eq14) == pytest.approx(numeric, rel=1e-10)


@pytest.mark.parametrize("gear_ratio", [5.0, 30.0, 222.0, 1000.0])
@pytest.mark.parametrize("inertia_ratio", [0.1, 1.0, 100.0])
def test_forward_closed_form_equals_numerical_solution_of_eq13(
    gear_ratio: float, inertia_ratio: float
) -> None:
    """F(s) falls from F(0) to its zero at the anti-resonance sqrt(K_s / J_L) (found here as a
    root of the numerator J_L s^2 + K_s); for large i the notch is narrower than any grid, so
    Eq. 13 is solved on [0, anti-resonance]."""
    j_m = J_L / inertia_ratio
    zero = float(np.max(np.abs(np.roots([J_L, 0.0, K_S]))))
    assert abs(forward_drive_transfer(1j * zero, J_L, j_m, gear_ratio, K_S)) < 1e-6 / j_m
    numeric = solve_bandwidth(
        forward_drive_transfer, J_L, j_m, gear_ratio, K_S, bracket=(0.0, zero)
    )
    assert forward_bandwidth(J_L, j_m, gear_ratio, K_S) == pytest.approx(numeric, rel=1e-10)


def test_transfers_at_dc_are_inverse_reflected_inertia_at_motor() -> None:
    """F(0) = B(0) = i^2 / (i^2 J_M + J_L) = 1 / (J_M + J_L / i^2): the rigid motor-side
    inertia, so Eq. 11 at DC is theta_M'' = (tau_M - tau_d / i) / (J_M + J_L / i^2)."""
    expected = 1.0 / (J_M + J_L / I**2)
    assert forward_drive_transfer(0.0, J_L, J_M, I, K_S) == pytest.approx(expected, rel=1e-14)
    assert backward_drive_transfer(0.0, J_L, J_M, I, K_S) == pytest.approx(expected, rel=1e-14)


def test_figure3_trends() -> None:
    """Seed Section 3.2: the backward drive bandwidth rises with lower gear ratio and higher
    inertia ratio; the forward drive bandwidth rises with higher gear ratio and lower inertia
    ratio (monotone along every row and column of the table)."""
    grid = bandwidth_grid((3, 10, 30, 100, 222, 1000), (1, 10, 100), J_L, K_S)
    forward, backward = np.array(grid.forward, dtype=float), np.array(grid.backward, dtype=float)
    assert forward.shape == backward.shape == (3, 6)
    assert np.all(np.diff(backward, axis=1) < 0)  # falls with i
    assert np.all(np.diff(backward, axis=0) > 0)  # rises with alpha^2
    assert np.all(np.diff(forward, axis=1) > 0)  # rises with i
    assert np.all(np.diff(forward, axis=0) < 0)  # falls with alpha^2
    assert backward[2, 4] == pytest.approx(backward_bandwidth(J_L, J_L / 100, 222, K_S))


# --- impedance ------------------------------------------------------------------------------


def test_open_loop_period_is_papers_3p92_s() -> None:
    """Seed Section 5.2: J_d = J_hat, K_d = 3.2 gives T_hat = 3.92 s; the measured 4.00 s is then
    2.04 % off."""
    period = open_loop_period(ACT.reflected_inertia, 3.2)
    assert period == pytest.approx(3.918, abs=5e-4)
    assert (4.00 - round(period, 2)) / round(period, 2) == pytest.approx(0.0204, abs=5e-5)
    with pytest.raises(ValueError):
        open_loop_period(0.0, 3.2)
