"""Verdict rules of a test lab (issue 10): ILAC-G8:2019 decision rules with the device's
expanded uncertainty, pressure as part of every verdict, the head rule, the location.

Hand numbers throughout: limits of ISO/TS 15066:2016 Table A.2 (abdomen 110 N quasi-static,
220 N transient; abdominal muscle 140 N/cm^2), U as given.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.record import DeviceInfo
from iso15066_report.core.standard.iso import body_region
from iso15066_report.assessment.trials.trial_analysis import analyze_trial
from iso15066_report.report.check_words import check_words

from synthetic_trial import make_trial  # noqa: E402


@pytest.mark.parametrize(("value", "u", "guarded", "simple", "decision"), [
    (210.0, 15.0, "FAIL", "PASS", "not proven"),     # F < L < F + U
    (225.0, 15.0, "FAIL", "FAIL", "not proven"),     # F - U <= L < F: not proven either
    (200.0, 15.0, "PASS", "PASS", "conforming"),     # F + U <= L
    (205.0, 15.0, "PASS", "PASS", "conforming"),     # exactly F + U = L passes
    (240.0, 15.0, "FAIL", "FAIL", "nonconforming"),  # F - U > L
])
def test_guarded_acceptance_against_simple_acceptance(value: float, u: float, guarded: str,
                                                      simple: str, decision: str) -> None:
    """ILAC-G8:2019: guarded acceptance passes only F + U <= L and fails F - U > L; in
    between it is "not proven", counted as FAIL; simple acceptance compares F with L."""
    g = limit_checks.force_check("transient force", value, 220.0, uncertainty=u,
                                 rule=limit_checks.GUARDED)
    s = limit_checks.force_check("transient force", value, 220.0, uncertainty=u,
                                 rule=limit_checks.SIMPLE)
    assert (g.verdict, g.decision) == (guarded, decision)
    assert s.verdict == simple
    # Margins after U under guarded acceptance (L - F - U), without it under simple.
    assert g.margin == pytest.approx(220.0 - value - u, abs=1e-12)
    assert s.margin == pytest.approx(220.0 - value, abs=1e-12)
    assert g.uncertainty == u


def test_a_trial_inside_the_guard_band_is_not_proven_and_fails_its_region_check() -> None:
    """Peak 210 N on the abdomen (limit 220 N) with U = 15 N: not proven under the default
    guarded acceptance (the trial FAILs), PASS under simple acceptance."""
    trial = make_trial("abdomen", 3000.0, 1, 210.0, noise=0.0)
    trial = trial.replace(meta=dataclasses.replace(trial.meta, peak_pressure=100.0e4))
    device = DeviceInfo(force_uncertainty_N=15.0)
    guarded = analyze_trial(trial, device=device).result
    assert guarded.transient.decision == "not proven" and guarded.verdict == "FAIL"
    assert guarded.margin == pytest.approx(220.0 - 210.0 - 15.0, abs=1e-3)
    from iso15066_report.assessment.record import AnalysisSettings

    simple = analyze_trial(trial, settings=AnalysisSettings(decision_rule="simple acceptance"),
                           device=device).result
    assert simple.transient.verdict == "PASS" and simple.verdict == "PASS"
    assert simple.margin == pytest.approx(10.0, abs=1e-3)


def test_uncertainty_as_percent_of_reading() -> None:
    """U = 5 % of 210 N = 10.5 N: 210 + 10.5 > 220, not proven."""
    device = DeviceInfo(force_uncertainty_percent=5.0)
    assert device.force_u(210.0) == pytest.approx(10.5)
    assert DeviceInfo(pressure_uncertainty_percent=10.0).pressure_u(2.0e6) == pytest.approx(2e5)
    assert DeviceInfo().force_u(210.0) == 0.0


def test_a_trial_without_pressure_says_so_and_its_verdict_covers_force_only() -> None:
    row = analyze_trial(make_trial("abdomen", 3000.0, 1, 150.0, noise=0.0)).result
    assert row.force_verdict == "PASS" and row.pressure_verdict == "NOT ASSESSED"
    assert [c.verdict for c in row.pressures] == ["NOT ASSESSED", "NOT ASSESSED"]
    assert row.pressure_source == ""


def test_a_measured_peak_pressure_is_judged_at_the_named_location() -> None:
    """Abdominal muscle (location 10): 140 N/cm^2 quasi-static, 280 transient. 300 N/cm^2
    exceeds the transient limit: the trial FAILs on pressure while force passes."""
    trial = make_trial("abdomen", 3000.0, 1, 150.0, noise=0.0)
    trial = trial.replace(meta=dataclasses.replace(trial.meta, peak_pressure=300.0e4,
                                                   location=10))
    row = analyze_trial(trial).result
    assert (row.location, row.location_name) == (10, "Abdominal muscle")
    assert row.location_source == "named"
    assert row.pressures[0].limit == pytest.approx(280.0e4)
    assert row.force_verdict == "PASS" and row.pressure_verdict == "FAIL"
    assert row.verdict == "FAIL"


def test_the_head_is_judged_at_the_quasi_static_limit_unless_asked() -> None:
    skull = body_region("skull_and_forehead")
    assert limit_checks.speed_force_limit(skull) == (130.0, "quasi-static")
    assert limit_checks.speed_force_limit(skull, "transient") == (260.0, "transient")
    with pytest.raises(ValueError, match="head_transient_limit"):
        limit_checks.speed_force_limit(skull, "half")


def _passing_campaign(peak_pressure: float | None, device=None):
    from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
    from iso15066_report.assessment.record import (AnalysisParameters, AnalysisSettings,
                                                   CampaignInfo, DeviceInfo)
    from iso15066_report.core.observers.estimators import ObserverParams
    from iso15066_report.assessment.campaign.aggregate import assemble

    trials = []
    for speed in (1000.0, 2000.0, 3000.0):
        for rep in (1, 2, 3):
            trial = make_trial("abdomen", speed, rep, 0.03 * speed, seed=rep)
            trials.append(trial.replace(meta=dataclasses.replace(trial.meta,
                                                                 peak_pressure=peak_pressure)))
    # hand-made forces are exact: U = 0 stated (issue 21: never silently 0)
    device = device if device is not None else DeviceInfo(
        force_uncertainty_N=0.0, force_uncertainty_reason="hand-made trials, exact forces")
    return assemble([analyze_trial(t) for t in trials], [],
                    parameters=AnalysisParameters(ActuatorParams(), ControllerParams(),
                                                  ObserverParams(), AnalysisSettings(), device),
                    campaign=CampaignInfo("C", "dev", (), "logs", None, None, None))


def test_a_campaign_without_pressure_is_never_pass() -> None:
    """Every force check passes (peaks 30 to 90 N against 220 N), but no trial has a pressure
    input: the campaign is INCOMPLETE (exit code 4) with a pressure_not_assessed blocker."""
    from iso15066_report.report.terminal import exit_code

    analysis = _passing_campaign(None)
    region = analysis.region("abdomen")
    assert region.force_verdict == "PASS" and region.pressure_verdict == "NOT ASSESSED"
    assert analysis.overall.verdict == "INCOMPLETE"
    assert "pressure_not_assessed" in [b.kind for b in analysis.overall.blockers]
    assert exit_code(analysis) == 4
    # The same campaign with a measured peak pressure of 100 N/cm^2 (abdominal muscle: 140
    # quasi-static, 280 transient) has its pressure assessed: that blocker is gone.
    measured = _passing_campaign(100.0e4)
    assert measured.region("abdomen").pressure_verdict == "PASS"
    assert "pressure_not_assessed" not in [b.kind for b in measured.overall.blockers]
    assert measured.overall.verdict in ("PASS", "CHARACTERISED"), measured.overall.blockers


def test_the_report_states_coverage_rule_edition_device_and_method(tmp_path: Path) -> None:
    """What a lab signs, printed: the title page's "force: PASS, pressure: not assessed", the
    decision rule, the edition and SHA-256 of the limits, the Method section with its sources,
    and the trial table's pressure column."""
    from iso15066_report.core.standard.limits_file import default_limits
    from iso15066_report.report import render_html

    from iso15066_report.assessment.record import DeviceInfo

    analysis = _passing_campaign(None, device=DeviceInfo())  # no [device] U given
    path = tmp_path / "engineering.html"  # the engineering report's statement of its rules
    render_html(analysis, path, report="engineering")
    html = path.read_text(encoding="utf-8")
    assert "force: PASS, pressure: not assessed" in html
    assert "guarded acceptance (ILAC-G8:2019)" in html
    assert f"ISO/TS 15066:2016 (iso_ts_15066_2016.toml, SHA-256 {default_limits().sha256})" in html
    assert '<section class="method" id="method">' in html
    assert "ISO/PAS 5672:2023" in html and "Abdominal muscle" in html
    # no [device] uncertainty: said so on the device page and as the title page's guard band
    assert "Expanded uncertainty of force</th><td>not stated" in html
    assert "measurement uncertainty not stated: no guard band, the campaign cannot pass" in html
    assert "fewer than 3 repetitions" not in html  # 3 per speed here
    measured = _passing_campaign(100.0e4)
    render_html(measured, path, report="engineering")
    html = path.read_text(encoding="utf-8")
    assert "100.0\u00a0N/cm\u00b2 (PASS)" in html  # the trial table's pressure column
    assert "force: PASS, pressure: PASS" in html


def test_energy_model_correction_is_off_by_default_and_printed_when_on() -> None:
    """Device spring 30 N/mm on the chest (K = 25 N/mm, Table A.3): F_body = F sqrt(25/30)
    = 0.91287 F. Off by default (the measured 250 N is judged); on, 228.2 N is judged and the
    check's note names both values."""
    from iso15066_report.assessment.record import AnalysisSettings

    trial = make_trial("chest", 3000.0, 1, 250.0, noise=0.0)
    device = DeviceInfo(spring_rates=(("chest", 30.0e3),))
    off = analyze_trial(trial, device=device).result
    assert off.transient.value == pytest.approx(250.0, rel=1e-5) and off.transient.reasons == ()
    on = analyze_trial(trial, settings=AnalysisSettings(energy_model_correction=True),
                       device=device).result
    assert on.transient.value == pytest.approx(250.0 * (25 / 30) ** 0.5, rel=1e-5)
    assert [r.code for r in on.transient.reasons] == ["energy_model_correction"]
    assert "250.0 N measured x sqrt(K / k_device)" in check_words(on.transient)
    assert on.peak_force == off.peak_force  # the fit's data stay the measured forces


def test_an_mcap_metadata_record_carries_location_and_peak_pressure() -> None:
    """The ``iso15066`` record holds every TrialMeta field: a location by number or by name
    and a peak pressure [Pa] round-trip (a name is not an integer)."""
    from iso15066_report.io.recordings.metadata import meta_from_record, metadata_record
    from iso15066_report.io.recordings.trial import TrialMeta

    for location in (8, "Sternum"):
        meta = TrialMeta("t", "chest", 3000.0, location=location, peak_pressure=1.5e6)
        back = meta_from_record(metadata_record(meta, 0), "t")
        assert back.location == location and back.peak_pressure == 1.5e6
