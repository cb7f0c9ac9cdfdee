"""A maximum permissible speed outside the tested speeds is said so, and every * is explained.

Hand-made campaign (no simulation): skull and forehead tested at 2000, 3000 and 4000 rpm with
peak forces 0.125 N/rpm x speed +- 5 N. Through the origin the fit reaches the 260 N transient
limit at 260 / 0.125 = 2080 rpm (inside the tested range), but the upper tolerance bound (the
maximum's basis, issue 9) reaches it earlier, below the lowest tested speed: the maximum
permissible speed is extrapolated, and the report must say so where it prints it (title page,
terminal). The head is judged here at its transient limit ([analysis] head_transient_limit =
"transient").
"""

from __future__ import annotations

from pathlib import Path

import pytest

from iso15066_report.report.speed_reasons import note_words, provisional_words, reasons_words
from iso15066_report.assessment.campaign import aggregate
from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.trials import trial_analysis
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.record import (AnalysisParameters, AnalysisSettings, CampaignInfo,
                                               DeviceInfo, TrialResult)
from iso15066_report.core.standard.iso import body_region
from iso15066_report.core.observers.estimators import ObserverParams
from iso15066_report.report import render_html, render_pdf
from iso15066_report.report.terminal import summary_table

REGION = "skull_and_forehead"
SENTENCE = ("extrapolated below the lowest tested speed of Skull and forehead (2000 rpm): "
            "confirm by a test at this speed")
LEGEND = "* The speed lies outside the tested speeds"


def _row(speed: float, peak: float, rep: int) -> TrialResult:
    region = body_region(REGION)
    limit = region.transient_force_limit
    check = limit_checks.force_check(limit_checks.TRANSIENT_FORCE, peak, limit)
    quasi = limit_checks.force_check(limit_checks.QUASI_STATIC_FORCE, None,
                                     region.quasi_static_force_limit)
    tid = f"skull_{speed:.0f}_{rep}"
    return TrialResult(
        trial_id=tid, source_file=f"{tid}.mcap", sha256="ab" * 32, body_region=REGION,
        speed_rpm=speed, repetition=rep, online_observer="hosm", start_time_ns=None,
        clock_offset=None, sample_rate=1000.0, device_sample_rate=2000.0, noise_std=0.1,
        peak_force=peak, quasi_static_force=None, transient=check, quasi_static=quasi,
        pressures=(), margin=limit - peak, margin_percent=100 * (limit - peak) / limit,
        verdict=check.verdict, impacts=())


def _parameters(device: DeviceInfo = DeviceInfo()) -> AnalysisParameters:
    """The default actuator, controller and observer; the head at its transient limit."""
    return AnalysisParameters(ActuatorParams(), ControllerParams(), ObserverParams(),
                              AnalysisSettings(head_transient_limit="transient"), device)


@pytest.fixture(scope="module")
def analysis():
    rows = [_row(s, 0.125 * s + d, r) for s in (2000.0, 3000.0, 4000.0)
            for r, d in ((1, -5.0), (2, 5.0))]
    return aggregate.assemble(
        [trial_analysis.TrialOutcome(row, None) for row in rows], [],
        # hand-made forces are exact: U = 0 stated (issue 21: never silently 0)
        parameters=_parameters(DeviceInfo(force_uncertainty_N=0.0,
                                          force_uncertainty_reason="hand-made rows")),
        campaign=CampaignInfo("EXTRAP", "bench", (), "logs", None, None, None))


def test_maximum_from_an_extrapolated_bound_is_flagged_with_the_tested_speed(analysis) -> None:
    overall = analysis.overall
    region = analysis.region(REGION)
    # The point estimate 260 N / 0.125 N/rpm = 2080 rpm lies inside [2000, 4000] rpm ...
    origin = region.fit("origin")
    assert origin.slope == pytest.approx(0.125, rel=1e-12)  # +-5 N cancel per speed
    assert origin.allowed_speed.speed_rpm == pytest.approx(2080.0, rel=1e-9)
    assert not origin.allowed_speed.extrapolated
    # ... the tolerance bound (the maximum's basis) lies below 2000 rpm: extrapolated. Both
    # models fit (the +-5 N cancel per speed), the lower tolerance speed is the basis.
    assert region.chosen_model == min(region.fits,
                                      key=lambda f: f.tolerance_speed.speed_rpm).model
    assert overall.motor_speed_rpm == region.permissible_speed.speed_rpm < 2000.0
    assert overall.extrapolated and reasons_words(overall.reasons) == SENTENCE
    assert [(r.code, r.side, r.speed_rpm) for r in overall.reasons] == [
        ("extrapolated", "below", 2000.0)]
    assert not overall.point_extrapolated and overall.point_reasons == ()  # 2080 rpm is inside
    # Inside the tested range nothing is flagged (same data shifted to lower forces).
    inside = aggregate.assemble(
        [trial_analysis.TrialOutcome(_row(s, 0.05 * s + d, r), None) for s in (2000.0, 4000.0, 6000.0)
         for r, d in ((1, -5.0), (2, 5.0))], [],
        parameters=_parameters(), campaign=analysis.campaign)
    # 260 / 0.05 = 5200 rpm, inside [2000, 6000]: no flag, no sentence.
    assert not inside.overall.extrapolated and inside.overall.reasons == ()


def test_point_estimate_beyond_the_tested_speeds_is_marked_and_explained_too() -> None:
    from iso15066_report.report.assemble import build_view

    # 0.14 N/rpm: the fit reaches 260 N at 260 / 0.14 = 1857 rpm, below the lowest test too.
    rows = [_row(s, 0.14 * s + d, r) for s in (2000.0, 3000.0, 4000.0)
            for r, d in ((1, -5.0), (2, 5.0))]
    analysis = aggregate.assemble(
        [trial_analysis.TrialOutcome(row, None) for row in rows], [],
        parameters=_parameters(), campaign=CampaignInfo("EXTRAP", "bench", (), "logs",
                                                        None, None, None))
    overall = analysis.overall
    assert overall.point_motor_speed_rpm == pytest.approx(260 / 0.14, rel=1e-9)
    assert overall.point_extrapolated and reasons_words(overall.point_reasons) == SENTENCE
    view = build_view(analysis)
    rows_ = dict(view.max_speed_rows)
    assert (rows_["Point estimate (fit reaches the limit; not a permissible speed)"]
            == "1857\u00a0rpm* (Skull and forehead)")
    # The trials carry no pressure input: pressure not assessed, the campaign INCOMPLETE, so
    # the maximum is provisional and says so between the two extrapolation sentences.
    assert analysis.overall.verdict == "INCOMPLETE" and analysis.overall.provisional
    assert view.max_speed_notes == (f"* The maximum permissible speed is {SENTENCE}.",
                                    provisional_words(analysis.overall),
                                    f"* The point estimate is {SENTENCE}.")
    assert "the campaign is INCOMPLETE" in provisional_words(analysis.overall)
    # The terminal prints no point estimate, so not its sentence either.
    assert "point estimate" not in summary_table(analysis)


def test_terminal_summary_marks_the_maximum_and_explains_the_mark(analysis) -> None:
    text = summary_table(analysis)
    line = next(x for x in text.splitlines() if x.startswith("Maximum permissible speed"))
    # marked extrapolated, and provisional: the campaign is INCOMPLETE (no pressure input)
    assert f"{analysis.overall.motor_speed_rpm:.0f} rpm* (provisional) motor" in line
    assert f"* The maximum permissible speed is {SENTENCE}." in text
    # The region row shows the marked prediction bound; the legend follows the table.
    assert "rpm*" in next(x for x in text.splitlines() if x.startswith("Skull and forehead"))
    assert LEGEND in text


def _words(text: str) -> str:
    import html
    import re

    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", text)).replace("\u00a0", " ").split())


def test_html_and_pdf_title_page_say_extrapolated_and_region_page_explains_star(
        analysis, tmp_path: Path) -> None:
    from pypdf import PdfReader

    # The engineering report's title page and region page (the certificate: below).
    render_html(analysis, tmp_path / "r.html", report="engineering")
    text = _words((tmp_path / "r.html").read_text(encoding="utf-8"))
    speed = f"{analysis.overall.motor_speed_rpm:.0f} rpm*"
    assert f"Motor speed {speed}" in text
    assert f"* The maximum permissible speed is {SENTENCE}." in text
    # Summary legend, the region's speed table legend with the tested range, and the fit
    # table's caption (both models' prediction bounds are below 2000 rpm).
    assert text.count("* The speed lies outside the tested speeds (2000 to 4000 rpm)") == 2
    assert "A speed marked * lies outside the tested speeds" in text
    render_pdf(analysis, tmp_path / "r.pdf", report="engineering")
    pages = [" ".join((p.extract_text() or "").replace("\u00a0", " ").split())
             for p in PdfReader(str(tmp_path / "r.pdf")).pages]
    assert f"Motor speed {speed}" in pages[0]
    assert "The maximum permissible speed is extrapolated below the lowest tested" in pages[0]
    region_page = next(p for p in pages if "Limits used" in p)
    assert "The speed lies outside the tested speeds (2000 to 4000 rpm)" in region_page
    # The certificate's page 1 carries the same mark and sentence beside its maximum.
    render_pdf(analysis, tmp_path / "c.pdf")
    first = " ".join((PdfReader(str(tmp_path / "c.pdf")).pages[0].extract_text() or "")
                     .replace("\u00a0", " ").split())
    assert f"Maximum permissible speed {speed} motor speed" in first
    assert "The maximum permissible speed is extrapolated below the lowest tested" in first
