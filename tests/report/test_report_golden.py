"""Golden-report tests: ``analyze`` on the committed ``sample_logs/`` against ``tests/golden/``.

What is compared, and how:
- ``metrics.json`` numbers with tolerances (``num_regression``): per trial, per impact and
  observer, per region and overall. The analysis is deterministic on one machine (the same bytes
  twice, see test_cli.py); the tolerance only absorbs last-bit differences of libm, BLAS and
  numba across machines: 1e-6 relative (numbers are printed with at most 5 significant digits,
  so a changed number that matters is far above it) and 1e-9 absolute for values near zero.
- Verdicts, rejected files and statuses exactly (``data_regression``).
- The HTML as a normalised golden (``file_regression``): the output path, the dependency versions
  and the SVG drawing commands are normalised (the SVG keeps its text: titles, axis labels and
  legends with the marked speeds), so the golden shows every printed number and word.
- The PDF by page count and extracted text: every region name with its verdict, the page
  numbers, the rejected files.

Regenerate every golden in one command (after a deliberate change, review the diff)::

    python3 -m pytest tests/report/test_report_golden.py --regen-all
"""

from __future__ import annotations

import contextlib
import html as html_lib
import io
import json
import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from iso15066_report.cli import main
from iso15066_report.assessment.record import RegionPlan
from iso15066_report.report.plan_words import confirmation_basis_words

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "sample_logs"
CSV_CAMPAIGN = REPO / "tests" / "csv_campaign"  # CSV pairs: the "not measured" test cuts one
GOLDEN = Path(__file__).resolve().parents[1] / "golden"



@pytest.fixture
def original_datadir() -> Path:
    """Goldens live in tests/golden/ (pytest-regressions' default would be per module)."""
    return GOLDEN


@pytest.fixture(scope="module")
def sample_report(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """Run the README's command once: ``iso15066-report analyze sample_logs -o OUT --force``."""
    out = tmp_path_factory.mktemp("golden") / "report"
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.chdir(REPO), contextlib.redirect_stdout(stdout), \
            contextlib.redirect_stderr(stderr):
        code = main(["analyze", "sample_logs", "-o", str(out), "--force", "--jobs", "2"])
    return {"code": code, "out": out, "stdout": stdout.getvalue(), "stderr": stderr.getvalue(),
            "metrics": json.loads((out / "metrics.json").read_text(encoding="utf-8"))}


def _numbers(rows: list[dict[str, Any]], key: str) -> np.ndarray:
    return np.array([np.nan if r.get(key) is None else float(r[key]) for r in rows])


def _speed(bound: dict[str, Any]) -> float:
    return np.nan if bound["speed_rpm"] is None else float(bound["speed_rpm"])


def test_sample_metrics_numbers_match_the_golden(sample_report: dict[str, Any],
                                                 num_regression: Any) -> None:
    m = sample_report["metrics"]
    trials = m["trials"]
    impacts = [i for t in trials for i in t["impacts"]]
    data: dict[str, np.ndarray] = {
        "trial_speed_rpm": _numbers(trials, "speed_rpm"),
        "trial_peak_force_N": _numbers(trials, "peak_force"),
        "trial_margin_N": _numbers(trials, "margin"),
        "trial_clock_offset_s": _numbers(trials, "clock_offset"),
        "impact_peak_force_N": _numbers(impacts, "peak_force"),
        "impact_duration_s": _numbers(impacts, "duration"),
    }
    for name in ("simple", "hosm"):
        # An impact may have no observer metrics (a bounce too short to judge): NaN there.
        per = [next((o for o in i["observers"] if o["observer"] == name), {}) for i in impacts]
        for key in ("nu", "half_width", "peak_lag", "integral_error"):
            data[f"impact_{name}_{key}"] = _numbers(per, key)
    regions = m["regions"]
    for model in ("intercept", "origin"):
        fits = [next(f for f in r["fits"] if f["model"] == model) for r in regions]
        data[f"region_{model}_slope_N_per_rpm"] = _numbers(fits, "slope")
        data[f"region_{model}_intercept_N"] = _numbers(fits, "intercept")
        data[f"region_{model}_residual_std_error_N"] = _numbers(fits, "residual_std_error")
        data[f"region_{model}_allowed_rpm"] = np.array([_speed(f["allowed_speed"]) for f in fits])
        data[f"region_{model}_conservative_rpm"] = np.array(
            [_speed(f["conservative_speed"]) for f in fits])
        data[f"region_{model}_tolerance_rpm"] = np.array(
            [_speed(f["tolerance_speed"]) for f in fits])
        data[f"region_{model}_lack_of_fit_p"] = np.array(
            [np.nan if f["lack_of_fit"]["p_value"] is None else f["lack_of_fit"]["p_value"]
             for f in fits])
    data["region_permissible_rpm"] = np.array([_speed(r["permissible_speed"]) for r in regions])
    data["trial_first_impact_N"] = _numbers(trials, "first_impact_force")
    data["region_energy_model_rpm"] = np.array(
        [r["energy_model"]["motor_speed_rpm"] for r in regions])
    data["region_gamma"] = np.array([np.nan if r["observers"]["gamma"]["value"] is None
                                     else r["observers"]["gamma"]["value"] for r in regions])
    overall = m["overall"]
    data["overall_speeds"] = np.array([np.nan if overall[k] is None else overall[k] for k in (
        "motor_speed_rpm", "load_speed_rpm", "contact_speed", "point_motor_speed_rpm")])
    num_regression.check(data, basename="sample_metrics", default_tolerance={
        "rtol": 1e-6, "atol": 1e-9})


def test_sample_verdicts_match_the_golden_exactly(sample_report: dict[str, Any],
                                                  data_regression: Any) -> None:
    m = sample_report["metrics"]
    data = {
        "exit_code": sample_report["code"],
        "overall": {k: m["overall"][k] for k in ("verdict", "status", "limiting_region",
                                                  "regions_not_assessed")},
        "regions": {r["key"]: {"verdict": r["verdict"], "n_trials": r["n_trials"],
                               "chosen_model": r["chosen_model"],
                               "allowed": r["allowed_speed"]["status"],
                               "conservative": r["conservative_speed"]["status"],
                               "permissible": r["permissible_speed"]["status"],
                               "lack_of_fit_passed": [f["lack_of_fit"]["passed"]
                                                      for f in r["fits"]]}
                    for r in m["regions"]},
        "trials": {t["trial_id"]: f'{t["verdict"]} {len(t["impacts"])} impact(s)'
                   for t in m["trials"]},
        "rejected": [r["path"] for r in m["rejected"]],
        "inputs": {f["path"]: f["sha256"] for f in m["inputs"]},
    }
    data_regression.check(data, basename="sample_verdicts")


def normalise_html(text: str, outdir: str) -> str:
    """The report HTML with what legitimately varies between machines replaced.

    - the output folder of this run (a temporary path) by ``OUTDIR``;
    - the dependency versions in the Software table by ``VERSION`` (the package's own stays);
    - each inline SVG by its text elements only (drawing commands depend on the matplotlib and
      FreeType versions; the words and numbers in titles, axes and legends do not).
    """
    text = text.replace(outdir, "OUTDIR")

    def svg_texts(match: re.Match[str]) -> str:
        words = [html_lib.unescape(re.sub(r"<[^>]+>", "", t)).strip()
                 for t in re.findall(r"<text\b[^>]*>(.*?)</text>", match.group(0), re.DOTALL)]
        return "<svg>\n" + "\n".join(w for w in words if w) + "\n</svg>"

    text = re.sub(r"<svg\b.*?</svg>", svg_texts, text, flags=re.DOTALL)
    software = re.search(r"<h3>Software</h3>.*?</table>", text, re.DOTALL)
    if software:
        block = re.sub(r"(<tr><th scope=\"row\">(?!iso15066-report)[^<]+</th><td>)[^<]*(</td>)",
                       r"\1VERSION\2", software.group(0))
        text = text[:software.start()] + block + text[software.end():]
    return text


def test_sample_html_matches_the_normalised_golden(sample_report: dict[str, Any],
                                                   file_regression: Any) -> None:
    # Both reports: the certificate (report.html) and the engineering report.
    for name, basename in (("report.html", "sample_report"),
                           ("engineering.html", "sample_engineering")):
        text = (sample_report["out"] / name).read_text(encoding="utf-8")
        file_regression.check(normalise_html(text, str(sample_report["out"])),
                              basename=basename, extension=".html", encoding="utf-8")


def _pdf_pages(path: Path) -> list[str]:
    from pypdf import PdfReader

    return [" ".join((p.extract_text() or "").replace("\u00a0", " ").split())
            for p in PdfReader(str(path)).pages]


def test_sample_pdf_pages_and_text(sample_report: dict[str, Any], data_regression: Any) -> None:
    pages = _pdf_pages(sample_report["out"] / "report.pdf")
    n = len(pages)
    assert n <= 14  # issue 23: a certificate, not a 35-page research report
    for k, page in enumerate(pages, start=1):
        assert f"Page {k} of {n}" in page
    text = " ".join(pages)
    m = sample_report["metrics"]
    for region in m["regions"]:
        # The contact point's heading with its verdict word.
        assert f'Contact point: {region["name"]} {region["verdict"]}' in text
    for rejected in m["rejected"]:
        assert rejected["path"] in text
    assert m["overall"]["verdict"] in pages[0]
    # The README's screenshots are the pages its caption names, showing what it says they show.
    readme = (REPO / "docs" / "report.md").read_text(encoding="utf-8")
    caption = re.search(r"\(Pages 1 and (\d+) of the sample certificate: (.*?)\)\n", readme,
                        re.DOTALL)
    assert caption is not None
    region_page = pages[int(caption.group(1)) - 1]
    words = " ".join(caption.group(2).split())
    assert "pressure map" in words and "peak force against speed" in words
    # the chest: the contact point that sets the sample's maximum (issue 22)
    assert "Contact point: Chest" in region_page and "chest contact point" in words
    assert "Chest: peak force against speed" in region_page
    engineering = _pdf_pages(sample_report["out"] / "engineering.pdf")
    for k, page in enumerate(engineering, start=1):
        assert f"Page {k} of {len(engineering)}" in page
    data_regression.check({"pages": n, "engineering_pages": len(engineering)},
                          basename="sample_pdf")


def test_sample_speeds_are_established_not_provisional(sample_report: dict[str, Any]) -> None:
    # Every listed trial is present and analysed and nothing blocks the PASS: no speed is
    # provisional (tests/assessment/test_missing_trial_speed.py deletes one trial to see the mark).
    m = sample_report["metrics"]
    assert m["overall"]["verdict"] == "PASS" and m["missing_trials"] == []
    assert not m["overall"]["provisional"] and m["overall"]["provisional_reasons"] == []
    for region in m["regions"]:
        assert not region["permissible_speed"]["provisional"]
        assert region["unanalysed_trials"] == [] and region["speed_without_unanalysed"] is None
    assert "provisional" not in (sample_report["out"] / "report.html").read_text(encoding="utf-8")


def test_sample_maximum_speed_is_bracketed_by_tested_speeds_in_every_region(
        sample_report: dict[str, Any]) -> None:
    """The sample is designed as a lab runs it (issue 11): in every region, the limiting one
    first, the permissible speed lies between the lowest and the highest tested speed (not
    extrapolated), at least one tested speed passes below it, and every point has 3 trials.
    Since issue 22 a speed capped at a tested speed may be the lowest tested speed: the chest's
    highest peaks (re-impacts at 2450 rpm) fail lack of fit, so its speed stands on 2450 rpm."""
    m = sample_report["metrics"]
    overall = m["overall"]
    assert overall["motor_speed_rpm"] is not None and not overall["extrapolated"]
    for region in m["regions"]:
        tested = [t["speed_rpm"] for t in m["trials"] if t["body_region"] == region["key"]]
        speed = region["permissible_speed"]["speed_rpm"]
        capped = region["permissible_speed"]["basis"] == "capped_at_tested_speed"
        assert speed is not None and min(tested) * 0.96 <= speed < max(tested), region["key"]
        # a cap stands on a tested speed, at the lowest speed its trials were driven at (the
        # skull's encoder runs up to 3.3 % slow: 400 rpm tested, 392 rpm driven; issue 22 p. 5)
        cap_at = region["permissible_speed"]["tested_speed_rpm"]
        assert capped == (cap_at in tested), region["key"]
        if capped:
            assert 0.96 * cap_at <= speed <= cap_at, region["key"]
        if not capped:
            assert min(tested) < speed, region["key"]
        assert not region["permissible_speed"]["extrapolated"]
        assert all(tested.count(v) == 3 for v in tested)
        below = [t for t in m["trials"] if t["body_region"] == region["key"]
                 and t["speed_rpm"] <= speed]
        assert below and all(t["verdict"] == "PASS" for t in below), region["key"]
    limiting = next(r for r in m["regions"] if r["key"] == overall["limiting_region"])
    # the skull is for information (head contact prevented by design, issue 22 point 4)
    assert limiting["key"] == "chest"
    assert overall["motor_speed_rpm"] == limiting["permissible_speed"]["speed_rpm"]
    # [application] sets each region's operating speed at a tested speed at or below its
    # permissible speed: its 3 trials are the confirmation set, and the README's first command
    # shows a validated verdict (issue 16).
    for region in m["regions"]:
        tested = [t["speed_rpm"] for t in m["trials"] if t["body_region"] == region["key"]]
        assert region["operating_speed_rpm"] in tested
        # compared as driven: the operating speed scaled as its trials were driven (the
        # skull's 400 rpm trials at 391.8-398 rpm, the lowest the cap's speed)
        driven = min(min(t["speed_rpm"], t["contact_speed_rpm"]) / t["speed_rpm"]
                     for t in m["trials"] if t["body_region"] == region["key"]
                     and t["speed_rpm"] == region["operating_speed_rpm"])
        assert region["operating_speed_rpm"] * driven <= \
            region["permissible_speed"]["speed_rpm"] * (1 + 1e-12)
        assert tested.count(region["operating_speed_rpm"]) == 3
        assert region["verdict"] == ("CHARACTERISED" if region["information_only"] else "PASS")
        assert region["information_only"] == (region["key"] == "skull_and_forehead")
    assert overall["verdict"] == "PASS" and sample_report["code"] == 0
    # The planner targets the operating speed and finds its confirmation set done (3 trials,
    # all PASS): it plans no other confirmation (issue 16, last point).
    operating = {r["key"]: r["operating_speed_rpm"] for r in m["regions"]}
    for plan in m["plan"]["regions"]:
        assert plan["confirmation_speed_rpm"] == operating[plan["key"]]
        assert plan["confirmation_reason"] == {"code": "operating_speed", "done": 3}
        assert "done: 3 trials" in confirmation_basis_words(RegionPlan.from_dict(plan))
        assert "confirmation" not in {p["purpose"] for p in plan["points"]}


def test_terminal_summary_lists_every_region(sample_report: dict[str, Any]) -> None:
    out = sample_report["stdout"]
    for region in sample_report["metrics"]["regions"]:
        line = next(l for l in out.splitlines() if l.startswith(region["name"] + " "))
        assert line.split()[-1] == region["verdict"].split()[-1]
        assert f'{region["n_trials"]} ' in line
    assert f'Overall verdict: {sample_report["metrics"]["overall"]["verdict"]}' in out


def _cut_csv(path: Path, last_time: float) -> None:
    """Keep the header and the rows of a trial CSV up to ``last_time`` [s] (its own clock)."""
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    kept = [line for line in lines[1:] if float(line.split(",", 1)[0]) <= last_time]
    path.write_text(lines[0] + "".join(kept), encoding="utf-8")


def test_not_measured_quasi_static_force_is_explained_under_the_trial_table(
        tmp_path: Path) -> None:
    """Every "not measured" cell of a report's trial tables has its explanation in the note
    under the same table (a reader must not guess why a trial is NOT ASSESSED).

    The CSV campaign's records all end free of contact, so one is cut as a logger stopped too early
    would: the device record 0.05 s after the re-impact's first force above 50 N (inside that
    contact, well within the 0.5 s the quasi-static check needs), the control record 0.2 s later.
    The re-impact comes 0.64 s after the first onset, so the record is long enough to support
    the first impact's check (issue 27: a record ending within 0.6 s of the first onset is cut
    short as a whole and shows no "not measured" cell).
    """
    campaign = tmp_path / "campaign"
    shutil.copytree(CSV_CAMPAIGN, campaign)
    stem = campaign / "abdomen_05000rpm_r1"
    force_lines = (stem.with_suffix(".force.csv")).read_text(encoding="utf-8").splitlines()[1:]
    samples = [(float(t), float(f)) for t, f in (line.split(",") for line in force_lines)]
    onset = next(t for t, f in samples if f > 50)
    reimpact = next(t for t, f in samples if f > 50 and t > onset + 0.4)
    _cut_csv(stem.with_suffix(".force.csv"), reimpact + 0.05)
    _cut_csv(stem.with_suffix(".csv"), reimpact + 0.25)
    out = tmp_path / "out"
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        code = main(["analyze", str(campaign), "-o", str(out), "--format", "html"])
    # No region fails: without an operating speed they are characterised (issue 16); the cut
    # trial is NOT ASSESSED, not rejected, so the campaign is INCOMPLETE (exit 4).
    assert code == 4
    html_text = (out / "engineering.html").read_text(encoding="utf-8")
    sections = html_text.split('<section class="region"')[1:]
    with_cell = [s for s in sections if ">not measured<" in s or ", then not measured<" in s]
    assert with_cell  # the cut abdomen trial's force record ends inside a contact
    for section in with_cell:
        assert '"not measured": the force record ends in contact within 0.5 s' in " ".join(
            section.split())


def test_sample_metrics_json_validates_against_the_published_schema(
        sample_report: dict[str, Any]) -> None:
    """The committed metrics.schema.json (README) accepts the sample's metrics.json, and refuses
    it once a field a consumer relies on has the wrong type."""
    import jsonschema

    from iso15066_report.assessment.record import SCHEMA_FILE

    validator = jsonschema.Draft202012Validator(json.loads(SCHEMA_FILE.read_text("utf-8")))
    validator.validate(sample_report["metrics"])
    broken = json.loads(json.dumps(sample_report["metrics"]))
    broken["overall"]["motor_speed_rpm"] = "fast"
    assert not validator.is_valid(broken)
