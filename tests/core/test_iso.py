"""ISO/TS 15066 table and energy model against the source paper.

Seed Table 1, Eq. 1-3 and 27, and the numbers of Section 5.5 (DESIGN.md "Numbers from the paper").
"""

from __future__ import annotations

import math

import pytest

from iso15066_report.core.standard import iso
from iso15066_report.core.actuator.model import RPM, ActuatorParams
from iso15066_report.errors import ReportError, UnknownBodyRegionError

ACT = ActuatorParams()

#: Seed Table 1: body part -> (K [N/mm], F_max transient [N]).
SEED_TABLE_1 = {
    "Skull and forehead": (150, 260),
    "Face": (75, 130),
    "Neck": (50, 300),
    "Back and shoulders": (35, 420),
    "Chest": (25, 280),
    "Abdomen": (10, 220),
    "Pelvis": (25, 360),
    "Upper arms and elbow joints": (30, 300),
    "Lower arms and wrist joints": (40, 320),
    "Hands and fingers": (75, 280),
    "Thighs and knees": (50, 440),
    "Lower legs": (60, 260),
}


def test_table_has_exactly_the_papers_twelve_regions() -> None:
    assert [r.name for r in iso.BODY_REGIONS.values()] == list(SEED_TABLE_1)


@pytest.mark.parametrize("name", list(SEED_TABLE_1))
def test_transient_limit_is_twice_quasi_static_and_matches_seed_table1(name: str) -> None:
    """Seed Table 1 F_max (transient) = 2 x ISO/TS 15066 Table A.2 quasi-static force; K as in
    Table 1, stored in N/m. Exact equality: these are integers."""
    stiffness_n_per_mm, transient = SEED_TABLE_1[name]
    region = iso.body_region(name)
    assert region.transient_force_limit == transient
    assert region.transient_force_limit == 2 * region.quasi_static_force_limit
    assert region.spring_constant == stiffness_n_per_mm * 1000.0
    assert region.spring_constant_n_per_mm == stiffness_n_per_mm
    for area in region.areas:  # pressures: transient = 2 x quasi-static too
        assert area.transient_pressure_limit == 2 * area.quasi_static_pressure_limit


#: DESIGN.md body-region table (ISO/TS 15066 Table A.3): effective human mass m_H [kg].
DESIGN_HUMAN_MASS = {
    "Skull and forehead": 4.4, "Face": 4.4, "Neck": 1.2, "Back and shoulders": 40.0,
    "Chest": 40.0, "Abdomen": 40.0, "Pelvis": 40.0, "Upper arms and elbow joints": 3.0,
    "Lower arms and wrist joints": 2.0, "Hands and fingers": 0.6, "Thighs and knees": 75.0,
    "Lower legs": 75.0,
}


@pytest.mark.parametrize("name", list(DESIGN_HUMAN_MASS))
def test_human_mass_matches_the_design_table(name: str) -> None:
    """m_H sets mu (Eq. 1) and so every energy-model speed (Eq. 3); only the abdomen's was
    pinned (through the 0.450 m/s figure). Exact: the table's decimal literals."""
    assert iso.body_region(name).human_mass == DESIGN_HUMAN_MASS[name]


def test_abdomen_energy_model_numbers_of_design() -> None:
    """DESIGN.md "Numbers from the paper": J_hat = 1.2445 kg m^2, l = 0.145 m give
    m_R = J/l^2 = 59.19 kg, mu = (1/40 + 1/59.19)^-1 = 23.87 kg, v_max = 220 / sqrt(mu 10 N/mm)
    = 0.450 m/s, i.e. 0.450 / 0.145 rad/s at the load = 6580 rpm at the motor (to 10 rpm)."""
    speed = iso.energy_model_speed("abdomen", ACT.reflected_inertia, ACT.lever_arm, ACT.gear_ratio)
    assert speed.robot_mass == pytest.approx(1.2445 / 0.145**2, rel=1e-12)
    assert round(speed.robot_mass, 1) == 59.2
    assert round(speed.reduced_mass, 1) == 23.9
    assert speed.contact_speed == pytest.approx(0.450, abs=5e-4)
    assert speed.motor_speed_rpm == pytest.approx(6580, abs=10)
    assert speed.load_speed_rpm * ACT.gear_ratio == pytest.approx(speed.motor_speed_rpm, rel=1e-12)


def test_eq27_slope_reaches_the_limit_at_the_energy_model_speed() -> None:
    """Eq. 27 and Eq. 3 are the same model: slope x v_max-speed at the motor = F_max (220 N),
    to rounding; slope = (0.145 / 222) sqrt(23.87 x 1e4) = 0.319 N per rad/s."""
    region = iso.body_region("abdomen")
    speed = iso.energy_model_speed(region, ACT.reflected_inertia, ACT.lever_arm, ACT.gear_ratio)
    slope = iso.force_per_motor_speed(
        ACT.lever_arm, ACT.gear_ratio, speed.reduced_mass, region.spring_constant
    )
    assert slope == pytest.approx(0.319, abs=5e-4)
    assert slope * speed.motor_speed_rpm * RPM == pytest.approx(220.0, rel=1e-12)


def test_eq1_eq2_and_eq3_by_hand() -> None:
    """Eq. 1: (1/40 + 1/60)^-1 = 24 kg; Eq. 2: 10/2 + 1 = 6 kg; Eq. 3: 220^2 / (2 x 1e4) =
    2.42 J = mu v^2 / 2 at v_max."""
    assert iso.reduced_mass(40.0, 60.0) == pytest.approx(24.0, rel=1e-15)
    assert iso.robot_mass(10.0, 1.0) == 6.0
    energy = iso.max_impact_energy(220.0, 1.0e4)
    assert energy == pytest.approx(2.42, rel=1e-15)
    v = iso.max_relative_speed(220.0, 1.0e4, 24.0)
    assert 0.5 * 24.0 * v**2 == pytest.approx(energy, rel=1e-12)


def test_load_speed_figures_of_section_5_5() -> None:
    """7000 rpm at the motor is 7000 / 222 = 31.5 rpm at the load (the paper rounds to 32);
    28 rpm is (30 - 28) / 30 = 6.7 % below the UR base joint's 30 rpm (the paper prints 6.5 %)."""
    assert 7000 / ACT.gear_ratio == pytest.approx(31.53, abs=5e-3)
    assert (30 - 28) / 30 == pytest.approx(0.0667, abs=5e-5)


def test_transient_contact_advised_against_only_for_head_regions() -> None:
    advised = {r.key for r in iso.BODY_REGIONS.values() if r.transient_contact_advised_against}
    assert advised == {"skull_and_forehead", "face"}


@pytest.mark.parametrize(
    ("alias", "key"),
    [
        ("Abdomen", "abdomen"),
        ("belly", "abdomen"),
        ("  Lower legs ", "lower_legs"),
        ("shin", "lower_legs"),
        ("skull-and-forehead", "skull_and_forehead"),
        ("Forehead", "skull_and_forehead"),
        ("UPPER_ARMS_AND_ELBOW_JOINTS", "upper_arms_and_elbow_joints"),
        ("wrist", "lower_arms_and_wrist_joints"),
        ("knee", "thighs_and_knees"),
    ],
)
def test_aliases_resolve_to_canonical_key(alias: str, key: str) -> None:
    assert iso.region_key(alias) == key
    assert iso.body_region(alias) is iso.BODY_REGIONS[key]


def test_unknown_region_error_lists_known_regions() -> None:
    """A name not in the table raises UnknownBodyRegionError (a ReportError and a KeyError) whose
    message names the bad input and every canonical key."""
    with pytest.raises(UnknownBodyRegionError) as info:
        iso.body_region("elbow pit")
    message = str(info.value)
    assert "'elbow pit'" in message
    for key in iso.BODY_REGIONS:
        assert key in message
    assert isinstance(info.value, ReportError) and isinstance(info.value, KeyError)


def test_unknown_area_error_lists_the_regions_areas() -> None:
    region = iso.body_region("abdomen")
    assert region.area(10).name == "Abdominal muscle"
    assert region.area("abdominal muscle").quasi_static_pressure_limit == 140 * 1e4
    with pytest.raises(UnknownBodyRegionError, match="10 Abdominal muscle"):
        region.area(3)


def test_energy_model_rejects_non_physical_inputs() -> None:
    with pytest.raises(ValueError):
        iso.reduced_mass(0.0, 59.2)
    with pytest.raises(ValueError):
        iso.robot_mass_from_inertia(1.2445, 0.0)
    assert math.isfinite(iso.max_relative_speed(220.0, 1e4, 23.87))
