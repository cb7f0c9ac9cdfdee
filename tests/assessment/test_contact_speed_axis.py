"""Issue 21, "Two kinds of campaign": the speed axis is the unit the campaign sets. A robot arm
whose motor signals are not recorded is swept at contact speeds in mm/s (``[trials]
speed_mm_s``); its fit, tolerance bounds, permissible speed, operating-speed comparison and plan
are in mm/s, with no rpm and no conversion anywhere.

The campaign (tests/contact_speed_campaign.py): chest (L = 280 N transient, U = 5 N, so the
speed is derived against 275 N), 100 / 150 / 200 / 250 mm/s x 3 repetitions, force-only MCAP
bags written by rosbags, peak forces F = 20 N + 0.98 N/(mm/s) v + (-6, +1, +5) N.
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from scipy import stats

from contact_speed_campaign import (
    FORCE_U_N, SWEEP_MM_S, peak_force, trial_name, write_campaign,
)

from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.cli import main
from iso15066_report.errors import CampaignConfigError
from iso15066_report.io import load_campaign_config
from iso15066_report.assessment.record import SCHEMA_VERSION, Analysis
from iso15066_report.core.standard import speed_axis
from iso15066_report.report.verdict_reasons import verdict_words
from speed_rules22_cases import independent_tolerance_speed  # statsmodels + scipy nct, not ours

LIMIT_N = 280.0  # chest, transient (ISO/TS 15066 Table A.2: 2 x 140 N)
STERNUM = {"contact_points": {"sternum": {"body_region": "chest",
                                          "operating_contact_speed_mm_s": 200.0}}}



def _words(region) -> str:
    """The region's verdict reason as the report words it on this campaign's axis (mm/s)."""
    with speed_axis.using("contact_speed_mm_s"):
        return verdict_words(region.verdict_reason, region.validation)

def lack_of_fit_p(x, y, intercept: bool) -> float:
    """The F test of the line against the means of the repeated speeds (pure error)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    exog = np.column_stack([np.ones_like(x), x]) if intercept else x[:, None]
    beta, *_ = np.linalg.lstsq(exog, y, rcond=None)
    sse = float(np.sum((y - exog @ beta) ** 2))
    levels = np.unique(x)
    pure = float(sum(np.sum((y[x == v] - y[x == v].mean()) ** 2) for v in levels))
    df_pure, df_lof = x.size - levels.size, levels.size - exog.shape[1]
    return float(stats.f.sf(((sse - pure) / df_lof) / (pure / df_pure), df_lof, df_pure))


def _sweep():
    x = [v for v in SWEEP_MM_S for _ in (1, 2, 3)]
    y = [peak_force(v, r) for v in SWEEP_MM_S for r in (1, 2, 3)]
    return x, y


def _run(folder: Path, out: Path, capsys) -> tuple[int, str, Analysis]:
    code = main(["analyze", str(folder), "-o", str(out), "--format", "html"])
    printed = capsys.readouterr().out
    return code, printed, Analysis.from_json((out / "metrics.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """The sweep with the sternum contact point operating at 200 mm/s, analysed by the CLI."""
    root = tmp_path_factory.mktemp("contact")
    folder = write_campaign(root / "c", application=STERNUM)
    code = main(["analyze", str(folder), "-o", str(root / "out"), "--format", "html"])
    analysis = Analysis.from_json((root / "out" / "metrics.json").read_text(encoding="utf-8"))
    return folder, root / "out", code, analysis


def test_the_permissible_speed_in_mm_s_is_the_independent_tolerance_computation(sweep) -> None:
    folder, out, code, analysis = sweep
    assert analysis.speed_axis == "contact_speed_mm_s"
    assert load_campaign_config(folder / "campaign.toml").speed_axis == "contact_speed_mm_s"
    # the bags' peaks are the stated law to the sample (the crest is a sample)
    peaks = {t.trial_id: t.peak_force for t in analysis.trials}
    assert peaks == {trial_name(v, r): pytest.approx(peak_force(v, r), abs=1e-12)
                     for v in SWEEP_MM_S for r in (1, 2, 3)}
    assert [t.fit_speed_rpm for t in analysis.trials] == [v for v in SWEEP_MM_S
                                                         for _ in (1, 2, 3)]
    x, y = _sweep()
    # the group means lie on the line (offsets sum to 0): the line with intercept passes lack
    # of fit (p = 1); the line through the origin misses the 20 N intercept and fails it at
    # alpha = 0.1 (p = 0.034), so it is left out and the speed is the intercept line's
    assert lack_of_fit_p(x, y, True) == pytest.approx(1.0)
    assert lack_of_fit_p(x, y, False) < 0.1
    region = analysis.regions[0]
    assert region.chosen_model == "intercept"
    expected = independent_tolerance_speed(x, y, LIMIT_N - FORCE_U_N, intercept=True)
    assert expected == pytest.approx(247.0, abs=0.5)  # between the tested 200 and 250 mm/s
    assert region.permissible_speed.speed_rpm == pytest.approx(expected, rel=1e-7)
    assert analysis.overall.motor_speed_rpm == pytest.approx(expected, rel=1e-7)
    # no actuator: nothing converted from it, no energy model, no actuator design
    assert analysis.overall.load_speed_rpm is None and analysis.overall.contact_speed is None
    assert region.energy_model is None and region.energy_model_reflected is None
    assert analysis.actuator_design is None
    data = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert data["speed_axis"] == "contact_speed_mm_s"
    assert data["schema_version"] == SCHEMA_VERSION


def test_the_same_forces_on_the_motor_axis_give_the_same_number_in_rpm(tmp_path,
                                                                       capsys) -> None:
    # The axis is a unit, not a model: the same 12 peaks at the same numbers given as
    # speed_rpm (an actuator rig's device-only trials) give the same permissible speed to
    # 1e-9, printed in rpm; doubling the mm/s speeds doubles it exactly (OLS and the tolerance
    # factor k are equivariant under x -> 2 x: the leverages h0 do not change).
    rpm = write_campaign(tmp_path / "rpm", axis_key="speed_rpm")
    on_rpm = analyze(rpm)
    on_mm_s = analyze(write_campaign(tmp_path / "mm_s"))
    doubled = analyze(write_campaign(tmp_path / "x2", scale=2.0,
                                     force=lambda v, r: peak_force(v, r)))
    assert on_rpm.speed_axis == "motor_rpm"
    v = on_mm_s.regions[0].permissible_speed.speed_rpm
    assert on_rpm.regions[0].permissible_speed.speed_rpm == pytest.approx(v, rel=1e-9)
    assert doubled.regions[0].permissible_speed.speed_rpm == pytest.approx(2.0 * v, rel=1e-9)
    assert on_rpm.regions[0].energy_model is not None  # the rig has its actuator
    main(["analyze", str(rpm), "-o", str(tmp_path / "out"), "--format", "html"])
    assert f"{v:.0f} rpm" in capsys.readouterr().out


def test_no_motor_unit_is_printed_and_the_operating_speed_passes_in_mm_s(sweep, tmp_path,
                                                                   capsys) -> None:
    folder, _, code, analysis = sweep
    # 200 mm/s, at or below 247 mm/s, its three trials pass: PASS, exit 0
    region = analysis.regions[0]
    assert region.operating_speed_rpm == 200.0
    assert region.verdict == "PASS" and analysis.overall.verdict == "PASS" and code == 0
    assert "the operating speed 200 mm/s is at or below the maximum permissible speed " \
           "247 mm/s" in _words(region)
    code2, printed, _ = _run(folder, tmp_path / "out", capsys)
    assert code2 == 0
    assert "Maximum permissible speed: 247 mm/s at the contact point" in printed
    assert "200 mm/s at the contact point" in printed
    report = (tmp_path / "out" / "report.html").read_text(encoding="utf-8")  # the certificate
    engineering = (tmp_path / "out" / "engineering.html").read_text(encoding="utf-8")
    regions_csv = (tmp_path / "out" / "regions.csv").read_text(encoding="utf-8")
    plan_csv = (tmp_path / "out" / "plan.csv").read_text(encoding="utf-8")
    for text in (printed, report, engineering, regions_csv, plan_csv,
                 (tmp_path / "out" / "impacts.csv").read_text(encoding="utf-8")):
        assert "rpm" not in text.replace(str(tmp_path), "")
        assert " m/s" not in text.replace("\u00a0", " ").replace(" mm/s", "")
    assert "permissible_speed_mm_s" in regions_csv.splitlines()[0]
    assert "not available: no actuator" in report and "not available: no actuator" in engineering
    # the certificate's maximum and the contact page in mm/s, the figure's axis too
    assert "Maximum permissible speed 247\u00a0mm/s at the contact point" in report
    assert "contact speed of the robot at the contact point [mm/s]" in report
    assert "200\u00a0mm/s" in report and "200\u00a0mm/s" in engineering
    assert "mm/s" in plan_csv.splitlines()[0] or "speed_mm_s" in plan_csv.splitlines()[0]
    # the plan's next speeds are on the same axis: near the 260 mm/s crossing, not thousands
    speeds = [p.speed_rpm for r in analysis.plan.regions for p in r.points]
    assert speeds and all(100.0 <= s <= 400.0 for s in speeds)
    # the same operating speed in m/s is the same verdict (x 1000, no actuator)
    metres = write_campaign(tmp_path / "m", application={"contact_points": {"sternum": {
        "body_region": "chest", "operating_contact_speed": 0.2}}})
    same = analyze(metres).regions[0]
    assert same.operating_speed_rpm == pytest.approx(200.0) and same.verdict == "PASS"
    # 260 mm/s is above the permissible 247 mm/s: FAIL, exit 1, naming both in mm/s
    above = write_campaign(tmp_path / "above", application={"contact_points": {"sternum": {
        "body_region": "chest", "operating_contact_speed_mm_s": 260.0}}})
    code3, _, failed = _run(above, tmp_path / "out3", capsys)
    assert code3 == 1 and failed.regions[0].verdict == "FAIL"
    assert "the operating speed 260 mm/s is above the maximum permissible speed 247 mm/s" \
        in _words(failed.regions[0])


def test_a_validation_contact_point_passes_at_its_contact_speed(tmp_path, capsys) -> None:
    # Three repetitions at 180 mm/s only, the contact point operating there: a validation (no
    # fit), every repetition passes (190.4 / 197.4 / 201.4 N peaks + U 5 N <= 280 N): PASS, 0.
    folder = write_campaign(tmp_path / "v", (180.0,), application={"contact_points": {
        "sternum": {"body_region": "chest", "operating_contact_speed_mm_s": 180.0}}})
    code, printed, analysis = _run(folder, tmp_path / "out", capsys)
    region = analysis.regions[0]
    assert region.campaign_kind == "validation"
    assert region.verdict == "PASS" and code == 0
    assert "180 mm/s" in _words(region) and "rpm" not in printed
    assert sorted(t.peak_force for t in analysis.trials) == pytest.approx([190.4, 197.4, 201.4])


def _toml(folder: Path) -> dict:
    return tomllib.loads((folder / "campaign.toml").read_text(encoding="utf-8"))


def _rewrite(folder: Path, data: dict) -> Path:
    (folder / "campaign.toml").write_text(tomli_w.dumps(data), encoding="utf-8")
    return folder / "campaign.toml"


def test_mixed_axes_an_rpm_operating_speed_and_an_actuator_are_errors(tmp_path,
                                                                      capsys) -> None:
    folder = write_campaign(tmp_path / "c", (100.0, 150.0), repetitions=(1,))
    # the written campaign.toml loads back to an equal config, on the same axis (round trip)
    from iso15066_report.io.campaign.campaign import campaign_config_from_dict
    from iso15066_report.io.campaign.campaign_text import campaign_toml_text
    config = load_campaign_config(folder / "campaign.toml")
    again = campaign_config_from_dict(tomllib.loads(campaign_toml_text(config)))
    assert again == config and again.speed_axis == "contact_speed_mm_s"
    data = _toml(folder)
    row = data["trials"][trial_name(150.0, 1)]
    row["speed_rpm"] = row.pop("speed_mm_s")
    path = _rewrite(folder, data)
    with pytest.raises(CampaignConfigError) as mixed:
        load_campaign_config(path)
    message = str(mixed.value)
    assert str(path) in message and "mix two speed axes" in message
    assert f"'{trial_name(100.0, 1)}' gives speed_mm_s" in message
    assert f"'{trial_name(150.0, 1)}' gives speed_rpm" in message
    # the CLI: exit 2, the file and the problem on one line
    assert main(["analyze", str(folder), "-o", str(tmp_path / "out")]) == 2
    assert "mix two speed axes" in capsys.readouterr().err
    # both speeds in one row
    row["speed_mm_s"] = 150.0
    with pytest.raises(CampaignConfigError, match="give the trial's speed once.*not both"):
        load_campaign_config(_rewrite(folder, data))
    del row["speed_rpm"]
    # an operating speed in rpm on the mm/s axis: no actuator converts it
    data["application"] = {"regions": {"chest": {"operating_speed_rpm": 2450.0}}}
    with pytest.raises(CampaignConfigError) as rpm:
        load_campaign_config(_rewrite(folder, data))
    assert str(path) in str(rpm.value)
    assert "'application.regions.chest.operating_speed_rpm': an operating speed in rpm" \
        in str(rpm.value)
    assert "operating_contact_speed_mm_s" in str(rpm.value)
    data["application"] = {"contact_points": {"sternum": {
        "body_region": "chest", "operating_speed_rpm": 2450.0}}}
    with pytest.raises(CampaignConfigError, match="contact_points.sternum.operating_speed_rpm"):
        load_campaign_config(_rewrite(folder, data))
    # an [actuator] on a contact-speed campaign
    data["application"] = STERNUM
    data["actuator"] = {"gear_ratio": 100.0}
    with pytest.raises(CampaignConfigError, match=r"contact speeds \(speed_mm_s\), but the "
                                                  r"campaign has \[actuator\]"):
        load_campaign_config(_rewrite(folder, data))
    # a misspelt key is refused with a did-you-mean, like every key
    del data["actuator"]
    data["trials"][trial_name(100.0, 1)]["speed_mm_sec"] = 100.0
    with pytest.raises(CampaignConfigError, match="did you mean 'speed_mm_s'"):
        load_campaign_config(_rewrite(folder, data))


def test_a_trial_with_motor_signals_on_the_mm_s_axis_is_rejected_naming_it(tmp_path) -> None:
    # Motor signals are an actuator rig's: the fit's x would be the lower of the commanded and
    # the encoder speed (issue 22), which a contact speed cannot be compared with without the
    # actuator. Conservative: the trial is rejected, naming it; the campaign cannot PASS.
    from bag_writer import write_bag
    from iso15066_report.io import read_trial

    sample = Path(__file__).resolve().parents[2] / "sample_logs"
    folder = write_campaign(tmp_path / "c", (100.0, 150.0), repetitions=(1,))
    trial = read_trial(sample / "chest_02450rpm_r1.mcap",
                       load_campaign_config(sample / "campaign.toml"), align=False)
    write_bag(folder / "rig_trial", trial, storage="mcap", motor=True)
    data = _toml(folder)
    data["trials"]["rig_trial"] = {"body_region": "chest", "speed_mm_s": 200.0,
                                   "repetition": 1}
    _rewrite(folder, data)
    analysis = analyze(folder)
    assert [r.path for r in analysis.rejected] == ["rig_trial"]
    assert "records motor signals" in analysis.rejected[0].reason
    assert "contact speeds (speed_mm_s)" in analysis.rejected[0].reason
    assert analysis.overall.verdict != "PASS"


def test_plan_gives_the_next_contact_speeds_in_mm_s_and_no_twin_command(sweep, tmp_path,
                                                                        capsys) -> None:
    # The crossing is extrapolated above 250 mm/s (point estimate 260 mm/s): the planner asks
    # for a bracket above it, in mm/s; the twin is an actuator rig and cannot rehearse it.
    folder = sweep[0]
    assert main(["plan", str(folder), "-o", str(tmp_path / "plan")]) == 0
    printed = capsys.readouterr().out
    table = (tmp_path / "plan" / "plan.csv").read_text(encoding="utf-8")
    assert "rpm" not in printed.replace(str(tmp_path), "") and "rpm" not in table
    assert table.splitlines()[0].startswith("body_region,purpose,speed_mm_s,")
    assert "above the point estimate 260 mm/s" in printed
    assert "Rehearsal on the virtual twin: not available" in printed
    assert "simulate " not in printed
    assert sweep[3].plan.simulate_command == ""


def test_without_an_operating_speed_the_sweep_is_characterised_in_mm_s(tmp_path,
                                                                       capsys) -> None:
    # No [application]: characterised, exit 5; what to give is named in the campaign's unit.
    folder = write_campaign(tmp_path / "c")
    code, printed, analysis = _run(folder, tmp_path / "out", capsys)
    assert code == 5 and analysis.overall.verdict == "CHARACTERISED"
    assert "permissible up to 247 mm/s" in printed
    assert "operating_contact_speed_mm_s" in printed
    for name in ("report.html", "engineering.html"):
        assert "rpm" not in (tmp_path / "out" / name).read_text(encoding="utf-8"), name
    assert "rpm" not in printed.replace(str(tmp_path), "")


def test_calibrate_refuses_a_contact_speed_campaign_in_one_line(sweep, tmp_path,
                                                                capsys) -> None:
    # calibrate fits the twin of an actuator rig: no actuator, no motor signals here
    assert main(["calibrate", str(sweep[0]), "-o", str(tmp_path / "cal")]) == 2
    err = capsys.readouterr().err
    assert "campaign.toml: the [trials] rows give contact speeds (speed_mm_s)" in err


def test_the_pdf_certificate_and_engineering_report_print_mm_s(sweep, tmp_path) -> None:
    # The PDFs a lab signs and files: the same words as the HTML, read back with pypdf.
    from pypdf import PdfReader

    assert main(["analyze", str(sweep[0]), "-o", str(tmp_path / "out"), "--format", "pdf"]) == 0
    for name in ("report.pdf", "engineering.pdf"):
        text = " ".join(page.extract_text() for page in PdfReader(tmp_path / "out" / name).pages)
        assert "rpm" not in text, name
        assert "247" in text and "mm/s" in text, name
