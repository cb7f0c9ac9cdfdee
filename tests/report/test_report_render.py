"""The report renderers on a hand-built Analysis: escaping, content, reproducibility, A4 PDF.

The Analysis below is built by hand from the schema's dataclasses (no simulation, no fitting),
so every number the report must print is known here. PDF rendering is slow (about 2 s): it runs
once per module (``pdf_file`` fixture).
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import math
import re
import subprocess
from pathlib import Path

import pytest

from iso15066_report.assessment import record as an
from iso15066_report.core.standard import iso
from iso15066_report.core.actuator.model import ActuatorParams, ControllerParams
from iso15066_report.assessment.campaign.actuator_design import actuator_design
from iso15066_report.core.observers.estimators import ObserverParams
from iso15066_report.report import render_html, render_pdf
from iso15066_report.report.tables import IMPACT_COLUMNS, REGION_COLUMNS, impacts_csv, regions_csv

from example_analysis import ALPHA, SCRIPT, _band, _check, _region, _trial, example_analysis  # noqa: E402


# --------------------------------------------------------------------------- fixtures


@pytest.fixture(scope="module")
def analysis() -> an.Analysis:
    return example_analysis()


@pytest.fixture(scope="module")
def html_text(analysis: an.Analysis, tmp_path_factory: pytest.TempPathFactory) -> str:
    # The engineering report: every section (the certificate: tests/report/test_certificate.py).
    path = tmp_path_factory.mktemp("html") / "engineering.html"
    render_html(analysis, path, report="engineering")
    return path.read_text(encoding="utf-8")


@pytest.fixture(scope="module")
def pdf_file(analysis: an.Analysis, tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("pdf") / "engineering.pdf"
    render_pdf(analysis, path, report="engineering")
    return path


def _pdf_pages(path: Path) -> list[str]:
    from pypdf import PdfReader

    return [page.extract_text() or "" for page in PdfReader(str(path)).pages]


def _squash(text: str) -> str:
    return " ".join(text.replace("\u00a0", " ").split())


def _html_words(html_text: str) -> str:
    """The visible text of the HTML body, entities decoded, whitespace squashed."""
    import html

    body = html_text[html_text.index("<body>"):]
    return _squash(html.unescape(re.sub(r"<[^>]+>", " ", body)))


# --------------------------------------------------------------------------- HTML


def test_html_escapes_every_string_from_the_logs(html_text: str) -> None:
    # The campaign id, an operator name, a trial id, a warning and a rejection reason all hold
    # a <script> element; autoescape must print each as text. The report has no script at all.
    assert "<script" not in html_text.lower()
    escaped = "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt;"
    # campaign id (title, running header, title page), operator, trial id (region table and
    # appendix), warning, rejection reason (appendix and warnings): at least 7 places.
    assert html_text.count(escaped) >= 7


def test_html_is_self_contained_without_network_references(html_text: str) -> None:
    # Only the SVG/XLink namespace URIs may look like URLs; nothing is fetched.
    urls = set(re.findall(r"https?://[^\s\"')<>]+", html_text))
    assert urls <= {"http://www.w3.org/2000/svg", "http://www.w3.org/1999/xlink"}
    assert not re.search(r"""\b(src|href)=["'](?!#)""", html_text)
    assert "@import" not in html_text
    # One inline SVG per figure: 3 regions x (force-speed, observers) + Figure 3.
    assert html_text.count("<svg ") == 7


def test_inline_svg_ids_are_unique_in_the_page(html_text: str) -> None:
    # Several matplotlib figures in one HTML page: a repeated id would make one figure's
    # clip path or marker resolve to another's. Each figure has its own hash salt.
    ids = re.findall(r'\bid="([^"]+)"', html_text)
    assert len(ids) == len(set(ids)), sorted({i for i in ids if ids.count(i) > 1})[:5]


def test_html_prints_the_numbers_of_the_analysis(html_text: str) -> None:
    text = _html_words(html_text)
    # Overall: 4900 rpm motor, 4900/222 = 22.07 rpm load, 22.07 rpm x 2 pi/60 x 0.145 m
    # = 0.335 m/s at the contact point (hand computation).
    assert "Motor speed 4900 rpm" in text
    assert "Load (joint) speed 22.07 rpm" in text
    assert "Contact-point speed 0.335 m/s" in text
    assert "Limiting region: Face" in text
    # The chest trial at 8000 rpm: first (only) impact 0.036 x 8000 + 1 = 289.0 N against the
    # 280 N transient limit, no re-impact, margin -9.0 N = -3.2 % of the limit, FAIL; no
    # pressure input: "not assessed"; the hand-made row has no measured-to-model ratio: a dash.
    assert "289.0 N \u2014 none (< 0.5 s) -9.0 N -3.2 % not assessed \u2014 FAIL" in text
    # Summary row of the abdomen: 6 trials, max 0.03 x 6000 + 2 = 182.0 N, limit 220 N, then
    # the permissible (tolerance bound), point-estimate and prediction-bound speeds.
    assert "Abdomen 6 182.0 N 220 N 6600 rpm 7333 rpm 6900 rpm" in text
    # Regions without trials are NOT ASSESSED, never PASS (12 ISO regions, 3 assessed).
    assert text.count("NOT ASSESSED") >= 9
    # gamma in the positive convention, as a percentage.
    assert "+35.0 %" in text
    # Skull/forehead and face: transient contact is not permissible (ISO/TS 15066 A.3.2).
    assert text.count("Transient contact with the skull, forehead and face is not permissible") == 1


def test_html_lists_rejected_files_with_their_reasons(html_text: str) -> None:
    text = _html_words(html_text)
    assert "broken.mcap truncated MCAP: record at byte 1234 ends early" in text
    assert "elbow_bad_region.mcap unknown body region 'elbw' <script>" in text


def test_html_is_byte_identical_for_the_same_analysis(analysis: an.Analysis,
                                                      html_text: str, tmp_path: Path) -> None:
    again = tmp_path / "again.html"
    render_html(an.Analysis.from_json(analysis.to_json()), again, report="engineering")
    assert again.read_text(encoding="utf-8") == html_text
    # Nothing from the wall clock: the only dates are the campaign's, from the logs.
    years = set(re.findall(r"\b(20\d\d)-\d\d-\d\d\b", html_text))
    assert years == {"2025"}


# --------------------------------------------------------------------------- PDF


def test_pdf_is_a4_with_page_numbers_and_every_region(pdf_file: Path) -> None:
    from pypdf import PdfReader

    reader = PdfReader(str(pdf_file))
    pages = [_squash(p) for p in _pdf_pages(pdf_file)]
    n = len(pages)
    # Title (2 with the decision rule and limits), summary, 2-3 pages per region (3), actuator,
    # Method (1), appendix (2): about 15; bounded so an overflowing table (one row per page)
    # or a lost section shows.
    assert 7 <= n <= 17
    for page in reader.pages:
        # A4 is 210 x 297 mm = 595.28 x 841.89 pt (1 pt = 25.4/72 mm); 0.5 pt rounding.
        assert float(page.mediabox.width) == pytest.approx(595.28, abs=0.5)
        assert float(page.mediabox.height) == pytest.approx(841.89, abs=0.5)
    for k, text in enumerate(pages, start=1):
        assert f"Page {k} of {n}" in text
    everything = " ".join(pages)
    for name in ("Face", "Chest", "Abdomen"):
        assert f"{name} PASS" in everything or f"{name} FAIL" in everything
    assert "Chest FAIL" in everything and "Abdomen PASS" in everything
    assert "<script>" in everything  # printed as text, not swallowed


def test_pdf_is_byte_identical_with_source_date_epoch(analysis: an.Analysis, pdf_file: Path,
                                                      tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    # render_pdf sets SOURCE_DATE_EPOCH from the campaign start when the caller did not;
    # a second run with it set explicitly to the same value gives the same bytes.
    monkeypatch.setenv("SOURCE_DATE_EPOCH", str(1_765_000_000))
    again = tmp_path / "again.pdf"
    render_pdf(analysis, again, report="engineering")
    assert again.read_bytes() == pdf_file.read_bytes()


# --------------------------------------------------------------------------- CSV


def test_impacts_csv_round_trips_every_float(analysis: an.Analysis) -> None:
    import csv

    rows = list(csv.DictReader(io.StringIO(impacts_csv(analysis))))
    assert tuple(rows[0].keys()) == IMPACT_COLUMNS
    impacts = [(t, i) for t in analysis.trials for i in t.impacts]
    assert len(rows) == len(impacts) == 15
    for row, (trial, impact) in zip(rows, impacts):
        assert row["trial_id"] == trial.trial_id
        assert float(row["peak_force_N"]) == impact.peak_force  # repr round-trips exactly
        assert float(row["hosm_nu"]) == impact.observers[1].nu
        assert row["quasi_static_force_N"] == ""  # None is an empty cell, never "nan"


def test_regions_csv_has_every_iso_region(analysis: an.Analysis) -> None:
    import csv

    rows = list(csv.DictReader(io.StringIO(regions_csv(analysis))))
    assert tuple(rows[0].keys()) == REGION_COLUMNS
    assert [r["body_region"] for r in rows] == list(iso.BODY_REGIONS)
    by_key = {r["body_region"]: r for r in rows}
    assert by_key["chest"]["verdict"] == "FAIL"
    assert float(by_key["chest"]["conservative_speed_rpm"]) == 7400.0
    # Issue 9: both models with lack of fit and tolerance speed, the basis and why.
    assert float(by_key["chest"]["permissible_speed_rpm"]) == 7100.0
    assert by_key["chest"]["basis"] == "tolerance_speed"
    # worded from the reason's code and the two fits (both pass lack of fit, p = 0.52)
    assert by_key["chest"]["basis_reason"] == (
        "the lower upper tolerance bound (95 % of contacts, 90 % confidence) speed of the two "
        "models (with intercept 7100 rpm, through the origin 7100 rpm); with intercept passes "
        "lack of fit (p = 0.52); through the origin passes lack of fit (p = 0.52)")
    for model in ("intercept", "origin"):
        assert float(by_key["chest"][f"{model}_tolerance_speed_rpm"]) == 7100.0
        assert float(by_key["chest"][f"{model}_lack_of_fit_p"]) == 0.52
        assert by_key["chest"][f"{model}_lack_of_fit_passed"] == "true"
    assert by_key["chest"]["tolerance_coverage"] == "0.95"
    assert by_key["neck"]["verdict"] == "NOT ASSESSED" and by_key["neck"]["n_trials"] == "0"
    assert by_key["face"]["transient_contact_advised_against"] == "true"


# --------------------------------------------------------------------------- browser

CHROMIUM = Path("/usr/bin/chromium")


def _chromium(url: str, profile: Path, screenshot: Path) -> str:
    result = subprocess.run(
        [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
         "--no-first-run", "--disable-background-networking", "--disable-component-update",
         "--disable-sync", f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0",
         "--window-size=1000,1400", f"--screenshot={screenshot}", url],
        capture_output=True, text=True, timeout=120, check=False,
    )
    return result.stderr


def test_html_renders_in_headless_chromium_without_console_errors(
        analysis: an.Analysis, tmp_path: Path) -> None:
    # A missing browser must fail, not skip: .ci/run installs Debian's chromium.
    assert CHROMIUM.exists(), f"{CHROMIUM} not found: install Debian's chromium (.ci/run does)"
    from PIL import Image

    report = tmp_path / "report.html"
    render_html(analysis, report)
    # Control: a page that logs an error proves console messages reach stderr here.
    control = tmp_path / "control.html"
    control.write_text("<html><body><script>console.error('control-error')</script></body></html>")
    log = _chromium(control.as_uri(), tmp_path / "profile", tmp_path / "control.png")
    assert "CONSOLE" in log and "control-error" in log

    shot = tmp_path / "report.png"
    log = _chromium(report.as_uri(), tmp_path / "profile", shot)
    console = [line for line in log.splitlines() if ":CONSOLE" in line]
    assert console == []
    # The screenshot shows the page: the requested size, and not blank (the red FAIL box and
    # black text make well over 1 % of the pixels non-white).
    image = Image.open(shot).convert("L")
    assert image.size == (1000, 1400)
    histogram = image.histogram()
    non_white = sum(histogram[:200]) / (image.size[0] * image.size[1])
    assert non_white > 0.01


def test_dollar_signs_from_logs_are_printed_not_parsed_as_mathtext() -> None:
    # "$\\foo$" would make matplotlib's mathtext raise; a trial id is printed literally.
    from iso15066_report.report import figures

    svg = figures.observer_comparison_svg(figure_id="f", title=r"trial $\foo$ 1", t=[0.0, 1.0],
                                          measured=[0.0, 1.0], estimates={"hosm": [0.0, 1.0]})
    assert r"trial $\foo$ 1" in svg


def test_speeds_without_a_bound_print_the_reason_never_a_number(analysis: an.Analysis,
                                                                 tmp_path: Path) -> None:
    # DESIGN.md: when the band cannot bound the speed, say so, never print a number.
    chest = analysis.region("chest")
    none = an.SpeedBound("not bounded", None, (an.SpeedReason("band_not_rising"),))
    short = an.SpeedBound("insufficient data", None, (an.SpeedReason(
        "too_few_speeds", distinct_speeds=2, needed_speeds=3),))
    fits = tuple(dataclasses.replace(f, status="insufficient data", slope=None, intercept=None,
                                     r_squared=None, residual_std_error=None, band=None,
                                     allowed_speed=short, confidence_speed=short,
                                     conservative_speed=short) for f in chest.fits)
    changed = dataclasses.replace(chest, fits=fits, allowed_speed=short, confidence_speed=none,
                                  conservative_speed=none, tolerance_speed=short,
                                  permissible_speed=short, chosen_model_reasons=(
                                      an.ModelReason("too_few_speeds_for_fit", model="origin"),))
    regions = tuple(changed if r.key == "chest" else r for r in analysis.regions)
    path = tmp_path / "report.html"
    render_html(dataclasses.replace(analysis, regions=regions), path, report="engineering")
    text = _html_words(path.read_text(encoding="utf-8"))
    # Summary row: permissible speed and point estimate "insufficient data", prediction bound
    # "not bounded".
    assert "Chest 6 289.0 N 280 N insufficient data insufficient data not bounded" in text
    # the reason's words (report layer), on the page
    assert "the upper bound falls with speed (b1 + t sqrt(V11) <= 0)" in text
    assert "7777" not in text and "7778" not in text  # the old numbers are gone everywhere


def test_not_assessed_region_and_trial_are_never_counted_or_printed_as_passing(
        analysis: an.Analysis) -> None:
    """A region whose trials have no impact is NOT ASSESSED: the title page must not count it
    among the "assessed body regions [that] pass", and its trials print no margin (a positive
    margin would read as a pass although no check was made)."""
    from iso15066_report.report.assemble import build_view

    face = next(r for r in analysis.regions if r.key == "face")
    no_check = an.Check("transient force", an.NOT_ASSESSED, None, 130.0, "N", None, None,
                        (an.CheckReason("no_impact_detected", threshold=1.5,
                                        min_duration=0.01),))
    trials = tuple(dataclasses.replace(t, verdict=an.NOT_ASSESSED, transient=no_check,
                                       impacts=())
                   if t.body_region == "face" else t for t in analysis.trials)
    regions = tuple(dataclasses.replace(r, verdict=an.NOT_ASSESSED) if r is face
                    else dataclasses.replace(r, verdict=an.PASS) for r in analysis.regions)
    view = build_view(dataclasses.replace(analysis, trials=trials, regions=regions))
    assert view.overall_statement == "All 2 assessed body regions pass."
    face_rows = next(r for r in view.regions if r.key == "face").trials
    assert face_rows and all(row.margin == row.margin_percent == "\u2014" for row in face_rows)
    abdomen_rows = next(r for r in view.regions if r.key == "abdomen").trials
    assert all(row.margin.endswith("\u00a0N") for row in abdomen_rows)
    none_assessed = tuple(dataclasses.replace(r, verdict=an.NOT_ASSESSED) for r in regions)
    view = build_view(dataclasses.replace(analysis, trials=trials, regions=none_assessed))
    assert view.overall_statement == "No body region was assessed: no trial has an impact."


def test_appendix_says_in_words_what_the_maximum_speed_stands_on(html_text: str) -> None:
    """The basis of the maximum permissible speed is printed as the bound it is, with its
    levels and sidedness (p = 0.95, 1 - alpha = 0.90), not only as the field name."""
    words = _html_words(html_text)
    assert ("Maximum permissible speed stands on one-sided upper tolerance bound (95 % of "
            "contacts, 90 % confidence)") in words
    assert "(tolerance_speed)" in words
    # Every printed prediction bound says it is the one-sided 95 % end of the two-sided band.
    assert "one-sided 95 % upper prediction bound of one new test (upper end of the two-sided" \
        " 90 % band)" in words


def test_speed_figure_draws_each_impact_in_its_own_verdict_and_reads_at_a_glance() -> None:
    """Issue 23: a trial that fails on a re-impact is a failing re-impact (red open triangle
    above the limit) over a passing first impact (green, under it), never a red "failing first
    impact" under the line; a measured peak of a NOT ASSESSED trial is drawn (grey); the
    legend has at most 6 entries; the energy-model speed beyond the tested speeds is a number,
    not an axis stretched to it."""
    import re

    from iso15066_report.report import speed_figure
    from iso15066_report.report.figures import VERDICT_COLOURS

    grid = [0.0, 1000.0, 2000.0, 3000.0]
    svg = speed_figure.contact_speed_svg(
        figure_id="t", title="Abdomen: peak force against speed",
        first=[(1000.0, 30.0, "PASS"), (2000.0, 60.0, "NOT ASSESSED"), (3000.0, 90.0, "PASS")],
        highest=[(3000.0, 240.0, "FAIL")], limit=220.0, limit_label="transient limit",
        grid=grid, fit_mean=[0.03 * x for x in grid], band_label="fit",
        tolerance_upper=[0.035 * x for x in grid], tolerance_label="bound",
        permissible=2500.0, operating=2000.0, energy_model=9000.0)
    fills = re.findall(r"fill: ?(#[0-9a-f]{6})", svg)
    assert VERDICT_COLOURS["PASS"] in fills and VERDICT_COLOURS["NOT ASSESSED"] in fills
    # the only red marker is the open re-impact (stroke, no fill)
    assert re.search(r"fill: ?none; ?stroke: ?" + VERDICT_COLOURS["FAIL"], svg)
    legend = svg[svg.index('id="t-legend_1"'):]
    # fit, bound, limit, first impact, re-impact (the colours are the caption's)
    assert legend.count("<text") == 5
    assert "energy model: 9000 rpm (off scale)" in svg
    assert "permissible 2500 rpm" in svg and "operating 2000 rpm" in svg
    # with the highest-peak line's bound (issue 22: the second response), dashed: six entries
    svg = speed_figure.contact_speed_svg(
        figure_id="u", title="Abdomen: peak force against speed",
        first=[(1000.0, 30.0, "PASS"), (3000.0, 90.0, "PASS")], highest=[(3000.0, 240.0, "FAIL")],
        limit=220.0, limit_label="transient limit", grid=grid,
        fit_mean=[0.03 * x for x in grid], band_label="fit",
        tolerance_upper=[0.035 * x for x in grid], highest_grid=grid,
        highest_tolerance_upper=[0.08 * x for x in grid], tolerance_label="bound",
        permissible=2500.0, permissible_suffix=" (capped at a tested speed)", operating=2000.0,
        energy_model=2800.0)
    legend = svg[svg.index('id="u-legend_1"'):]
    assert legend.count("<text") == 6
    assert "bound, first impacts" in legend and "bound, highest peaks" in legend
    assert "permissible 2500 rpm (capped at a tested speed)" in svg
    assert "energy model 2800 rpm" in svg and "off scale" not in svg  # on the axis, named
