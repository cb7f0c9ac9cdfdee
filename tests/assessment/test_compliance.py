"""Verdict logic: limit checks, pressure, region verdicts and the maximum permissible speed."""

from __future__ import annotations

import math

import dataclasses

import pytest

from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.check_words import check_words
from iso15066_report.assessment.verdicts.head_contact import head_contact_rule

from iso15066_report.assessment.verdicts import compliance
from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.verdicts.overall import overall_result
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.record import (CheckReason, Gamma, ObserverComparison, SpeedBound,
                                               TrialResult)
from iso15066_report.core.standard.iso import BODY_REGIONS, body_region
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402

ACTUATOR = ActuatorParams()
NO_OBSERVERS = ObserverComparison((), Gamma(None, 0), None)


def _row(region: str, speed: float, peak: float, *, verdict: str | None = None,
         rep: int = 1) -> TrialResult:
    limit = body_region(region).transient_force_limit
    check = limit_checks.force_check(limit_checks.TRANSIENT_FORCE, peak, limit)
    if verdict == "NOT ASSESSED":  # a trial without contact: no check made (as the pipeline)
        check = limit_checks.not_assessed_check(limit_checks.TRANSIENT_FORCE, limit, "N",
                                                (CheckReason("no_impact"),))
    quasi = limit_checks.force_check(limit_checks.QUASI_STATIC_FORCE, None,
                                     body_region(region).quasi_static_force_limit)
    return TrialResult(
        trial_id=f"{region}_{speed:g}_{rep}", source_file=f"{region}_{speed:g}_{rep}.mcap",
        sha256="", body_region=region, speed_rpm=speed, repetition=rep, online_observer="none",
        start_time_ns=None, clock_offset=None, sample_rate=1000.0, device_sample_rate=2000.0,
        noise_std=0.1, peak_force=peak, quasi_static_force=None, transient=check,
        quasi_static=quasi, pressures=(), margin=limit - peak,
        margin_percent=100 * (limit - peak) / limit,
        verdict=verdict or check.verdict, impacts=())


def _region(key: str, rows: list[TrialResult]):
    return compliance.region_assessment(body_region(key), rows, NO_OBSERVERS,
                                        actuator=ACTUATOR, controller=ControllerParams(),
                                        alpha=0.1)


def test_force_check_margin_in_newton_and_percent() -> None:
    c = limit_checks.force_check("transient force", 198.0, 220.0)
    assert (c.verdict, c.margin, c.margin_percent) == ("PASS", 22.0, pytest.approx(10.0))
    # Exactly at the limit passes: ISO/TS 15066 limits are maximum permissible values.
    assert limit_checks.force_check("transient force", 220.0, 220.0).verdict == "PASS"
    over = limit_checks.force_check("transient force", 231.0, 220.0)
    assert over.verdict == "FAIL" and over.margin_percent == pytest.approx(-5.0)


def test_pressure_uses_the_most_conservative_location_of_the_region() -> None:
    # Hands: lowest Table A.2 quasi-static pressure is 190 N/cm^2 (back of the hand ND), so the
    # transient limit is 380 N/cm^2 = 3.8e6 Pa. 200 N on 0.5 cm^2 = 4e6 Pa fails it.
    hands = body_region("hands_and_fingers")
    area, why = limit_checks.resolve_location(hands, None)
    assert area.number == 25 and why == "most_conservative"
    checks = limit_checks.pressure_checks(area, 200.0 / 0.5e-4, None)
    transient = checks[0]
    assert transient.limit == pytest.approx(3.8e6)
    assert transient.value == pytest.approx(4.0e6)
    assert transient.verdict == "FAIL" and transient.unit == "Pa"
    assert checks[1].value is None and checks[1].verdict == "PASS"
    # Without any pressure input both checks are NOT ASSESSED, never a pass (issue 10).
    missing = limit_checks.pressure_checks(area, None, None)
    assert [c.verdict for c in missing] == ["NOT ASSESSED", "NOT ASSESSED"]
    assert [r.code for r in missing[0].reasons] == ["no_pressure_input"]
    assert "pressure not assessed" in check_words(missing[0])


def test_one_failing_trial_fails_the_region() -> None:
    rows = [_row("abdomen", s, 0.03 * s) for s in (1000.0, 2000.0, 3000.0)]
    rows.append(_row("abdomen", 8000.0, 240.0))
    region = _region("abdomen", rows)
    # At their own speeds the 8000 rpm trial fails; without an operating speed the region is
    # characterised (issue 16), the failing trial named in the reason.
    assert region.trials_verdict == "FAIL" and region.verdict == "CHARACTERISED"
    assert "1 of 4 trials" in verdict_words(region.verdict_reason, region.validation) and "abdomen_8000_1" in verdict_words(region.verdict_reason, region.validation)


def test_region_with_only_trials_without_contact_is_not_assessed() -> None:
    rows = [_row("chest", s, 1.0, verdict="NOT ASSESSED") for s in (1e3, 2e3, 3e3)]
    region = _region("chest", rows)
    assert region.verdict == "NOT ASSESSED"
    # No assessed trial, no fit: the speeds say so instead of giving a number.
    assert region.conservative_speed.status == "insufficient data"
    overall = overall_result([region], ACTUATOR)
    assert overall.verdict == "NOT ASSESSED" and overall.motor_speed_rpm is None
    assert "chest" in overall.regions_not_assessed  # not assessed is never pass


def test_overall_speed_is_the_minimum_over_regions_with_units() -> None:
    a = _region("abdomen", [_row("abdomen", s, 0.03 * s + d, rep=r)
                            for s in (1e3, 2e3, 3e3, 4e3) for r, d in ((1, -2.0), (2, 2.0))])
    b = _region("lower_legs", [_row("lower_legs", s, 0.02 * s + d, rep=r)
                               for s in (1e3, 2e3, 3e3, 4e3) for r, d in ((1, -2.0), (2, 2.0))])
    overall = overall_result([a, b], ACTUATOR)
    assert overall.limiting_region == "abdomen"
    # The basis is the tolerance bound's speed of each region's chosen model (issue 9).
    assert overall.basis == "tolerance_speed"
    assert a.permissible_speed.speed_rpm == a.tolerance_speed.speed_rpm == a.fit(
        a.chosen_model).tolerance_speed.speed_rpm
    assert a.tolerance_speed == a.fit(a.chosen_model).tolerance_speed
    # A line's speed: basis "tolerance_bound" (issue 22), from the first impacts (no re-impact).
    assert (a.permissible_speed.basis, a.permissible_speed.response) == (
        "tolerance_bound", "first_impact")
    assert overall.motor_speed_rpm == min(a.permissible_speed.speed_rpm,
                                          b.permissible_speed.speed_rpm)
    # 95 % of contacts at 90 % confidence is stricter than one new test: a lower speed.
    assert overall.motor_speed_rpm < a.conservative_speed.speed_rpm
    # 7000 rpm at the motor is 31.5 rpm at the load for i = 222 (DESIGN.md numbers).
    assert 7000.0 / ACTUATOR.gear_ratio == pytest.approx(31.53, abs=0.01)
    assert overall.load_speed_rpm == pytest.approx(overall.motor_speed_rpm / 222.0, rel=1e-12)
    assert overall.contact_speed == pytest.approx(
        overall.load_speed_rpm * 2 * math.pi / 60 * 0.145, rel=1e-12)
    assert overall.point_motor_speed_rpm == min(a.allowed_speed.speed_rpm,
                                                b.allowed_speed.speed_rpm)
    assert overall.point_motor_speed_rpm > overall.motor_speed_rpm  # the band is conservative
    assert len(overall.regions_not_assessed) == len(BODY_REGIONS) - 2


def test_a_region_without_a_speed_makes_the_maximum_not_determined() -> None:
    # Issue 9 point 2: the region with two tested speeds has no permissible speed, so the
    # campaign's maximum is not determined (it must not silently be the abdomen's), the region
    # is named, and a speed_not_determined blocker makes the campaign INCOMPLETE (exit 4).
    a = _region("abdomen", [_row("abdomen", s, 0.03 * s + d, rep=r)
                            for s in (1e3, 2e3, 3e3) for r, d in ((1, -1.0), (2, 1.0))])
    few = _region("neck", [_row("neck", 2000.0, 60.0), _row("neck", 3000.0, 90.0)])
    overall = overall_result([a, few], ACTUATOR)
    assert few.permissible_speed == SpeedBound(
        "insufficient data", None, few.permissible_speed.reasons, basis="not_determined",
        response="first_impact")
    assert a.permissible_speed.speed_rpm is not None
    assert overall.motor_speed_rpm is None and overall.limiting_region is None
    assert overall.status == "not determined"
    assert overall.regions_without_bound == ("neck",)
    assert [b.kind for b in overall.blockers] == ["speed_not_determined", "no_operating_speed"]
    assert "Neck" in blocker_words(overall.blockers[0])
    # the words come from the blocker's speed (its status and reasons), in the report layer
    assert overall.blockers[0].speed == few.permissible_speed
    assert "insufficient data (2 distinct speeds" in blocker_words(overall.blockers[0])
    assert overall.verdict == "INCOMPLETE"
    # Without the neck the abdomen's speed is the maximum.
    assert overall_result([a], ACTUATOR).motor_speed_rpm == pytest.approx(
        a.permissible_speed.speed_rpm, rel=1e-12)


def test_skull_and_face_are_flagged_whatever_the_numbers() -> None:
    for key in ("skull_and_forehead", "face"):
        region = _region(key, [_row(key, s, 10.0) for s in (1e3, 2e3, 3e3)])
        assert region.trials_verdict == "PASS" and region.verdict == "CHARACTERISED"
        assert region.transient_contact_advised_against
        # the head rule (issue 22 point 4): no operating speed, no statement: characterised,
        # with the standard's words
        region = head_contact_rule(region, None)
        assert region.verdict == "CHARACTERISED" and not region.information_only
        assert "is not permissible (ISO/TS 15066 A.3.2)" in verdict_words(region.verdict_reason, region.validation)
        # an operating speed without the statement: NOT PERMISSIBLE; with it: for information
        at_speed = dataclasses.replace(region, operating_speed_rpm=2000.0)
        assert head_contact_rule(at_speed, None).verdict == "NOT PERMISSIBLE"
        info = head_contact_rule(at_speed, "a fixed guard")
        assert info.information_only and "for information" in verdict_words(info.verdict_reason, info.validation)
        assert overall_result([info], ACTUATOR).verdict == "NOT ASSESSED"
    assert not _region("chest", [_row("chest", s, 10.0) for s in (1e3, 2e3, 3e3)]
                       ).transient_contact_advised_against


def test_combine_precedence() -> None:
    assert limit_checks.combine(["PASS", "NOT ASSESSED", "FAIL"]) == "FAIL"
    assert limit_checks.combine(["NOT ASSESSED", "PASS"]) == "PASS"
    assert limit_checks.combine(["NOT ASSESSED"]) == "NOT ASSESSED"


def test_region_result_holds_the_iso_table_values() -> None:
    region = _region("abdomen", [_row("abdomen", s, 0.03 * s) for s in (1e3, 2e3, 3e3)])
    # ISO/TS 15066 Table A.2/A.3 via seed Table 1: abdomen 110 N, 220 N, 10 N/mm, 40 kg.
    assert (region.quasi_static_force_limit, region.transient_force_limit) == (110.0, 220.0)
    assert region.spring_constant == 10_000.0 and region.human_mass == 40.0
    assert region.max_peak_force == pytest.approx(90.0)


def test_perfect_fit_gives_no_nan_and_serialises() -> None:
    # Exactly proportional data: zero residuals, statsmodels' intercept p-value is NaN; the
    # result says "cannot be tested" instead of carrying a NaN into metrics.json.
    region = _region("abdomen", [_row("abdomen", s, 0.03 * s) for s in (1e3, 2e3, 3e3)])
    fit = region.fit("intercept")
    assert fit.intercept_p_value is None
    # No repetitions: the lack-of-fit test cannot be made, both models stay candidates.
    assert all(f.lack_of_fit.passed is None for f in region.fits)
    assert region.allowed_speed.speed_rpm == pytest.approx(220.0 / 0.03, rel=1e-9)
    # Zero residual variance: all four speeds coincide with the point estimate.
    assert region.conservative_speed.speed_rpm == pytest.approx(220.0 / 0.03, rel=1e-6)
    assert region.permissible_speed.speed_rpm == pytest.approx(220.0 / 0.03, rel=1e-6)
    assert type(region).from_dict(region.to_dict()) == region
