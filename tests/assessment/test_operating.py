"""Issue 16: the verdict is about the application's operating speed.

A bracketing abdomen campaign (hand-made rows, no simulation): 1000 to 8000 rpm, peak force
0.03 N/rpm x speed +- 2 N, so the trials at 8000 rpm (240 N) exceed the 220 N transient limit by
design, and the permissible speed (tolerance bound) lies near 7100 rpm, below the 7333 rpm where
the line reaches 220 N.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.assessment.verdicts import compliance
from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.verdicts.overall import overall_result
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.record import Gamma, ObserverComparison, TrialResult
from iso15066_report.cli import main
from iso15066_report.core.standard.iso import body_region
from iso15066_report.io.campaign.application import ApplicationSection
from iso15066_report.io.campaign.campaign import campaign_config_from_dict
from iso15066_report.errors import CampaignConfigError
from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.plan_words import notes_words
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402

ACTUATOR = ActuatorParams()
NO_OBSERVERS = ObserverComparison((), Gamma(None, 0), None)
SAMPLE = Path(__file__).resolve().parents[2] / "sample_logs"


def _row(speed: float, peak: float, rep: int) -> TrialResult:
    region = body_region("abdomen")
    limit = region.transient_force_limit
    check = limit_checks.force_check(limit_checks.TRANSIENT_FORCE, peak, limit)
    quasi = limit_checks.force_check(limit_checks.QUASI_STATIC_FORCE, None,
                                     region.quasi_static_force_limit)
    tid = f"abdomen_{speed:.0f}_{rep}"
    return TrialResult(
        trial_id=tid, source_file=f"{tid}.mcap", sha256="", body_region="abdomen",
        speed_rpm=speed, repetition=rep, online_observer="none", start_time_ns=None,
        clock_offset=None, sample_rate=1000.0, device_sample_rate=2000.0, noise_std=0.1,
        peak_force=peak, quasi_static_force=None, transient=check, quasi_static=quasi,
        pressures=(), margin=limit - peak, margin_percent=100 * (limit - peak) / limit,
        verdict=check.verdict, impacts=(), first_impact_force=peak)


ROWS = [_row(s, 0.03 * s + d, r) for s in (1000.0, 2000.0, 4000.0, 6000.0, 8000.0)
        for r, d in ((1, -2.0), (2, 2.0))]


def _region(operating_speed_rpm: float | None):
    return compliance.region_assessment(body_region("abdomen"), ROWS, NO_OBSERVERS,
                                        actuator=ACTUATOR, controller=ControllerParams(),
                                        alpha=0.1, operating_speed_rpm=operating_speed_rpm)


def test_bracketing_campaign_is_characterised_without_an_operating_speed() -> None:
    region = _region(None)
    permissible = region.permissible_speed.speed_rpm
    assert 6000.0 < permissible < 220.0 / 0.03  # the crossing is bracketed by 6000 and 8000
    assert region.trials_verdict == "FAIL"  # the 8000 rpm trials exceed 220 N by design
    # Neither PASS nor FAIL: "permissible up to X rpm", and the campaign is CHARACTERISED.
    assert region.verdict == "CHARACTERISED"
    assert f"permissible up to {permissible:.0f} rpm" in verdict_words(region.verdict_reason, region.validation)
    overall = overall_result([region], ACTUATOR)
    assert overall.verdict == "CHARACTERISED"
    assert [b.kind for b in overall.blockers] == ["no_operating_speed"]
    assert f"Abdomen permissible up to {permissible:.0f} rpm" in blocker_words(overall.blockers[0])


def test_operating_speed_below_the_crossing_passes_and_trials_above_are_characterisation():
    # Issue 22 point 6: the confirmation trials are the ones at the operating speed (4000 rpm,
    # two trials); 5000 rpm, where no trial ran, would not be confirmed by the lower ones.
    assert _region(5000.0).verdict == "CHARACTERISED"
    region = _region(4000.0)
    assert region.verdict == "PASS"
    # The trials at 6000 and 8000 rpm are characterisation (the 8000 rpm ones fail) ...
    assert region.characterisation_trials == ("abdomen_6000_1", "abdomen_6000_2",
                                              "abdomen_8000_1", "abdomen_8000_2")
    assert "4 trials above it are characterisation" in verdict_words(region.verdict_reason, region.validation)
    assert "all 2 trials at it pass" in verdict_words(region.verdict_reason, region.validation)
    # ... and do not fail the campaign: PASS with no blocker.
    overall = overall_result([region], ACTUATOR)
    assert overall.verdict == "PASS" and overall.blockers == ()


def test_operating_speed_above_the_permissible_speed_fails_naming_both_speeds() -> None:
    permissible = _region(None).permissible_speed.speed_rpm
    region = _region(7200.0)  # between the permissible speed and the 7333 rpm crossing
    assert permissible < 7200.0
    assert region.verdict == "FAIL"
    assert (f"the operating speed 7200 rpm is above the maximum permissible speed "
            f"{permissible:.0f} rpm") in verdict_words(region.verdict_reason, region.validation)
    assert overall_result([region], ACTUATOR).verdict == "FAIL"


def test_a_failing_trial_at_or_below_the_operating_speed_fails_the_region() -> None:
    rows = [*ROWS, _row(4000.0, 230.0, 3)]  # a 230 N trial at 4000 rpm, below v_op
    region = compliance.region_assessment(body_region("abdomen"), rows, NO_OBSERVERS,
                                          actuator=ACTUATOR, controller=ControllerParams(),
                                          alpha=0.1, operating_speed_rpm=5000.0)
    assert region.verdict == "FAIL"
    assert "abdomen_4000_3 at 4000 rpm" in verdict_words(region.verdict_reason, region.validation)


def test_fit_speeds_at_or_above_a_failing_tested_speed_are_marked_unsupported() -> None:
    """The rows' line reaches 220 N at 7333 rpm, but a 230 N trial at 4000 rpm fails: every
    speed of the fit at or above 4000 rpm is refuted by that trial. The permissible speed is
    capped at 2000 rpm (the highest tested speed below 4000 rpm where every trial passes); the
    point estimate, confidence and prediction bounds keep their fitted numbers but are marked
    unsupported, their notes name the failing speed and drop the "confirm by a test" advice,
    and so does the campaign's point estimate."""
    rows = [*ROWS, _row(4000.0, 230.0, 3)]
    region = compliance.region_assessment(body_region("abdomen"), rows, NO_OBSERVERS,
                                          actuator=ACTUATOR, controller=ControllerParams(),
                                          alpha=0.1, operating_speed_rpm=2000.0)
    assert region.permissible_speed.speed_rpm == 2000.0
    for bound in (region.allowed_speed, region.confidence_speed, region.conservative_speed):
        assert bound.speed_rpm is not None and bound.speed_rpm > 4000.0
        assert bound.unsupported
        assert "trials fail at 4000 rpm, at or below this speed" in note_words(bound)
        assert "confirm" not in note_words(bound)
        assert "extrapolated" not in [r.code for r in bound.reasons]
    for fit in region.fits:  # both models' rows in the fit table
        assert fit.allowed_speed.unsupported
    assert not region.permissible_speed.unsupported  # 2000 rpm < 4000 rpm
    overall = overall_result([region], ACTUATOR, rows)
    assert overall.point_motor_speed_rpm == region.allowed_speed.speed_rpm
    assert overall.point_unsupported
    assert reasons_words(overall.point_reasons).startswith("Abdomen: trials fail at 4000 rpm")
    assert [(r.code, r.speed_rpm) for r in overall.point_reasons] == [
        ("refuted_by_failing_trials", 4000.0)]
    # Without the failing trial nothing is refuted: the line's 8000 rpm trials fail above it.
    plain = _region(None)
    assert not any(b.unsupported for b in (plain.allowed_speed, plain.confidence_speed,
                                            plain.conservative_speed))


def test_an_operating_speed_no_trial_confirms_is_not_a_pass() -> None:
    # 500 rpm is below every tested speed: permissible, but no trial at or below it.
    region = _region(500.0)
    assert region.verdict == "CHARACTERISED"
    overall = overall_result([region], ACTUATOR)
    assert overall.verdict == "INCOMPLETE"
    assert [b.kind for b in overall.blockers] == ["operating_speed_not_confirmed"]


def test_an_operating_speed_above_every_tested_speed_is_not_a_pass() -> None:
    # Tested up to 6000 rpm (180 N): the permissible speed near 7000 rpm is the fit's
    # extrapolation, and 6500 rpm below it was a PASS (exit 0) with every trial below it
    # passing, although the report said "confirm by a test at this speed".
    rows = [r for r in ROWS if r.speed_rpm <= 6000.0]
    region = compliance.region_assessment(body_region("abdomen"), rows, NO_OBSERVERS,
                                          actuator=ACTUATOR, controller=ControllerParams(),
                                          alpha=0.1, operating_speed_rpm=6500.0)
    assert region.permissible_speed.speed_rpm > 6500.0 and region.permissible_speed.extrapolated
    assert region.verdict == "CHARACTERISED"
    # (issue 22: no trial at 6500 rpm confirms it; the lower ones do not)
    assert "no assessed trial at the operating speed confirms it" in verdict_words(region.verdict_reason, region.validation)
    overall = overall_result([region], ACTUATOR)
    assert overall.verdict == "INCOMPLETE"
    assert [b.kind for b in overall.blockers] == ["operating_speed_not_confirmed"]
    # At the highest tested speed itself the trials confirm it: PASS.
    at_tested = compliance.region_assessment(body_region("abdomen"), rows, NO_OBSERVERS,
                                             actuator=ACTUATOR, controller=ControllerParams(),
                                             alpha=0.1, operating_speed_rpm=6000.0)
    assert at_tested.verdict == "PASS"


def test_application_section_contact_speed_and_per_region_speeds() -> None:
    # 0.2 m/s at the contact point with l = 0.145 m and i = 222: 0.2 / 0.145 rad/s at the
    # load = 13.17 rpm, x 222 = 2924.1 rpm at the motor.
    config = campaign_config_from_dict({"application": {
        "description": "cell", "operating_contact_speed": 0.2,
        "regions": {"Chest": {"operating_speed_rpm": 2500.0}}}})
    application = config.application
    assert isinstance(application, ApplicationSection)
    assert application.region_motor_rpm("abdomen", 222.0, 0.145) == pytest.approx(2924.1,
                                                                                  abs=0.05)
    assert application.region_motor_rpm("chest", 222.0, 0.145) == 2500.0  # alias resolved
    with pytest.raises(CampaignConfigError, match="not both"):
        campaign_config_from_dict({"application": {"operating_speed_rpm": 1.0,
                                                   "operating_contact_speed": 0.1}})
    with pytest.raises(CampaignConfigError, match="application"):
        campaign_config_from_dict({"application": {"operating_speed_rpm": -3.0}})


def test_sample_campaign_with_an_application_section_is_validated_per_region(tmp_path) -> None:
    # The sample path with [application]: the chest at 2450 rpm (its lowest tested speed, all
    # trials there pass, permissible speed about 3470 rpm) is PASS; the other regions have no
    # operating speed, so the campaign is CHARACTERISED (exit 5), and the title page prints the
    # application.
    folder = tmp_path / "c"
    shutil.copytree(SAMPLE, folder)
    # The sample sets an operating speed for every region; this copy keeps only the chest's.
    import tomllib

    import tomli_w

    data = tomllib.loads((folder / "campaign.toml").read_text(encoding="utf-8"))
    data["application"] = {"description": "test cell, chest contact",
                           "regions": {"chest": {"operating_speed_rpm": 2450.0}}}
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    out = tmp_path / "out"
    code = main(["analyze", str(folder), "-o", str(out), "--format", "html", "--quiet"])
    from iso15066_report.assessment.record import Analysis

    analysis = Analysis.from_json((out / "metrics.json").read_text(encoding="utf-8"))
    chest = analysis.region("chest")
    # capped at its lowest tested speed: the highest-peak line fails lack of fit (issue 22)
    assert chest.permissible_speed.speed_rpm == 2450.0
    assert chest.operating_speed_rpm == 2450.0 and chest.verdict == "PASS"
    assert chest.characterisation_trials  # the chest trials at 3500 and 4550 rpm
    assert all(r.verdict == "CHARACTERISED" for r in analysis.regions if r.key != "chest")
    assert analysis.overall.verdict == "CHARACTERISED" and code == 5
    assert analysis.application.description == "test cell, chest contact"
    html = (out / "engineering.html").read_text(encoding="utf-8")
    assert "test cell, chest contact" in html and "2450\u00a0rpm motor" in html
    assert "characterisation</span>" in html  # the chest trials above 2450 rpm are marked


def test_a_trial_failing_below_the_fitted_bound_caps_the_permissible_speed(tmp_path) -> None:
    """Skull and forehead in the sample: the fit of first impacts reaches 130 N - U near
    650 rpm, but at 500 rpm the re-impacts (about 1.35 x the first impact, 122-126 N) plus
    U = 5 N exceed the 130 N quasi-static limit, and the highest-peak line fails lack of fit
    (issue 22): the speed stands on tested speeds only, 400 rpm, where every trial passes and
    the one-sample tolerance bound of the highest peaks is 115.2 N <= 125 N. The sample states
    head contact is prevented by design, so the skull is for information (issue 22 point 4)
    and the campaign's maximum is the chest's 2450 rpm."""
    out = tmp_path / "out"
    code = main(["analyze", str(SAMPLE), "-o", str(out), "--format", "html", "--quiet"])
    from iso15066_report.assessment.record import Analysis

    analysis = Analysis.from_json((out / "metrics.json").read_text(encoding="utf-8"))
    skull = analysis.region("skull_and_forehead")
    fitted = skull.tolerance_speed.speed_rpm
    assert fitted is not None and fitted > 500.0
    failing = [t for t in analysis.trials_of(skull.key) if t.verdict == "FAIL"]
    assert failing and min(t.speed_rpm for t in failing) == 500.0
    # capped at the tested 400 rpm, at the lowest encoder contact speed of its trials there
    # (issue 22 point 5), 391.8 rpm
    driven = min(min(t.contact_speed_rpm, 400.0) for t in analysis.trials_of(skull.key)
                 if t.speed_rpm == 400.0)
    assert skull.permissible_speed.speed_rpm == driven == pytest.approx(391.846, abs=1e-3)
    assert ("capped at the tested speed 400 rpm, driven at 392 rpm (the lowest measured contact "
            "speed there) (all trials pass; one-sample tolerance bound 115.2 N <= 125 N)"
            ) in note_words(skull.permissible_speed)
    assert skull.operating_speed_rpm == 400.0 and skull.information_only
    assert skull.verdict == "CHARACTERISED"
    chest = analysis.region("chest")
    assert analysis.overall.motor_speed_rpm == 2450.0 == chest.permissible_speed.speed_rpm
    assert analysis.overall.limiting_region == "chest"
    assert analysis.overall.verdict == "PASS" and code == 0
    # The fit's point estimate (about 670 rpm) is refuted by the failing 500 rpm trials: it is
    # marked unsupported instead of asking for a confirming test at that speed.
    assert skull.allowed_speed.speed_rpm > 500.0 and skull.allowed_speed.unsupported
    # The planner does not propose tests above the failing 500 rpm (they cannot raise a capped
    # speed): one point midway between the cap and the failing speed, 450 rpm, which raises the
    # cap only if every trial there passes.
    plans = {r.key: r for r in analysis.plan.regions}
    skull_plan = plans[skull.key]
    assert skull_plan.status == "capped" and skull_plan.bracketed
    assert [(p.speed_rpm, p.purpose) for p in skull_plan.points] == [(450.0, "bracket")]
    assert skull_plan.expected_bound_speed_rpm == 450.0
    assert skull_plan.notes[-1].code == "capped" and skull_plan.notes[-1].middle_rpm == 450.0
    assert "cannot raise it" in notes_words(skull_plan)
    # The chest's trials fail at 3500 rpm too, above its first-impact bound (3408 rpm): the fit
    # explains them, so nothing is marked.
    assert chest.first_impact_speed.speed_rpm < 3500.0 and not chest.allowed_speed.unsupported


def test_simulate_writes_the_operating_speeds_into_campaign_toml(tmp_path) -> None:
    folder = tmp_path / "c"
    assert main(["simulate", str(folder), "--points", "chest:2000:1", "--operating-speed",
                 "chest:1800", "--application", "press-fit cell", "--format", "csv",
                 "--quiet"]) == 0
    from iso15066_report.io import load_campaign_config

    config = load_campaign_config(folder / "campaign.toml")
    assert config.application is not None
    assert config.application.description == "press-fit cell"
    assert config.application.regions["chest"].operating_speed_rpm == 1800.0
    # The regeneration command in the first comment carries them too.
    assert "--operating-speed chest:1800 --application 'press-fit cell'" in (
        folder / "campaign.toml").read_text(encoding="utf-8").splitlines()[1]
