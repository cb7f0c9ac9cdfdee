"""The optional zero-phase low-pass of the measured force (``[analysis] force_filter``).

Expected values: the Butterworth magnitude law ``|H(f)|^2 = 1 / (1 + (f / f_c)^(2N))`` of a
forward-backward (zero-phase) pass, the symmetry of a half-sine about its peak (a zero-phase
filter keeps a symmetric pulse symmetric, so its peak stays at its time), and the package's
rules (force_filter.MAX_PEAK_REDUCTION = 2 %, cut-off >= 4 / half-width).
"""

from __future__ import annotations

import dataclasses
import json
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w

from iso15066_report.assessment.impacts import force_filter
from iso15066_report.assessment.verdicts.overall import overall_verdict
from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.assessment.trials.trial_analysis import analyze_trial
from iso15066_report.errors import CampaignConfigError
from iso15066_report.io.campaign.campaign import campaign_config_from_dict
from iso15066_report.assessment.record import AnalysisSettings
from iso15066_report.report.finding_words import filter_finding_words

from campaign_subset import subset_campaign  # noqa: E402
from synthetic_trial import make_trial  # noqa: E402

CSV_CAMPAIGN = Path(__file__).parents[1] / "csv_campaign"


def _butterworth(cutoff: float, order: int = 2) -> AnalysisSettings:
    return AnalysisSettings(force_filter="butterworth", force_filter_order=order,
                            force_filter_cutoff_hz=cutoff,
                            force_filter_source="campaign.toml [analysis]")


def _half_sine(t: np.ndarray, start: float, duration: float, peak: float) -> np.ndarray:
    inside = (t > start) & (t < start + duration)
    return np.where(inside, peak * np.sin(np.pi * (t - start) / duration), 0.0)


def test_filtered_peak_is_the_analytic_value_at_the_same_time() -> None:
    """A 200 N half-sine of 60 ms (half-width w = 40 ms) plus a 20 N cosine at 200 Hz crested
    at the pulse's peak, sampled at 2 kHz, through order 2 at f_c = 100 Hz (f_c w = 4). The
    digital Butterworth (bilinear transform, pre-warped at f_c) passed forward and backward
    has |H|^2 = 1 / (1 + (tan(pi f / f_s) / tan(pi f_c / f_s))^(2N)): at 200 Hz
    (tan(0.1 pi) / tan(0.05 pi))^4 = 17.71, so the cosine comes out x 0.0534 with its phase
    kept; the half-sine keeps its peak within 0.005 % (0.01 N, computed for f_c w = 4). Both
    are symmetric about the peak time, so the filtered maximum is 200 + 20 x 0.0534 =
    201.07 N at the same sample (zero phase); a causal filter would move it later."""
    rate = 2000.0
    t = np.arange(0.0, 2.0, 1.0 / rate)
    start, duration = 0.97, 0.06
    t_peak = start + duration / 2  # 1.000 s, a sample time
    raw = _half_sine(t, start, duration, 200.0) + 20.0 * np.cos(2 * np.pi * 200.0 * (t - t_peak))
    filtered = force_filter.lowpass(raw, rate, 2, 100.0)
    i_peak = int(round(t_peak * rate))
    assert int(np.argmax(raw)) == i_peak and raw.max() == pytest.approx(220.0)
    gain = 1.0 / (1.0 + (np.tan(np.pi * 200.0 / rate) / np.tan(np.pi * 100.0 / rate)) ** 4)
    assert gain == pytest.approx(0.05344, abs=1e-5)
    assert filtered.max() == pytest.approx(200.0 + 20.0 * gain, abs=0.02)
    assert int(np.argmax(filtered)) == i_peak  # zero phase: the peak keeps its time
    # Far from the pulse only the cosine is left, scaled by |H|^2 and in phase.
    quiet = (t > 0.3) & (t < 0.6)
    expected = 20.0 * gain * np.cos(2 * np.pi * 200.0 * (t[quiet] - t_peak))
    np.testing.assert_allclose(filtered[quiet], expected, atol=1e-3)


@pytest.mark.parametrize("order", range(1, 9))
def test_a_half_sine_keeps_its_peak_above_four_over_its_half_width(order: int) -> None:
    """The cut-off rule's basis: at f_c w >= 4 every order 1 to 8 changes a half-sine's peak by
    at most 0.7 % (order 1 is the binding one); at f_c w = 1 order 1 loses more than the
    2 % the peak rule allows, so the cut-off rule is not vacuous."""
    rate = 20_000.0
    t = np.arange(0.0, 0.6, 1.0 / rate)
    duration = 0.03
    pulse = _half_sine(t, 0.28, duration, 1.0)
    width = force_filter.half_width(pulse, rate, int(0.28 * rate), int(0.31 * rate))
    assert width == pytest.approx(2 * duration / 3, abs=2.0 / rate)  # FWHM of a half-sine
    for product in (4.0, 6.0, 10.0):
        y = force_filter.lowpass(pulse, rate, order, product / width)
        assert abs(y.max() - 1.0) <= 0.007
    if order == 1:
        assert 1.0 - force_filter.lowpass(pulse, rate, 1, 1.0 / width).max() > 0.02


def test_a_filter_within_the_rules_judges_the_filtered_peak_and_keeps_the_raw_one() -> None:
    """A 0.3 s half-sine of 180 N (half-width 0.2 s: the rule needs f_c >= 20 Hz) with 0.3 N
    device noise, order 2 at 100 Hz: the filtered peak is within the noise of 180 N, the raw
    one is the highest sample as recorded, no rule is broken, the transient check (abdomen,
    220 N) passes on the filtered peak, and the peak's time is unchanged."""
    trial = make_trial("abdomen", 3000.0, 1, 180.0, noise=0.3, seed=3)
    raw = analyze_trial(trial).result
    row = analyze_trial(trial, settings=_butterworth(100.0)).result
    assert raw.raw_peak_force is None and raw.impacts[0].raw_peak_force is None
    assert row.raw_peak_force == pytest.approx(float(np.max(trial.force)))
    assert row.raw_peak_force == raw.peak_force  # the same samples as the unfiltered run
    assert row.peak_force == pytest.approx(180.0, abs=1.0)
    assert row.peak_force < row.raw_peak_force  # the noise's excursion on the peak is gone
    assert row.force_filter_findings == ()
    assert row.transient.value == pytest.approx(row.peak_force)
    assert row.verdict == "PASS"
    assert row.impacts[0].peak_time == pytest.approx(raw.impacts[0].peak_time, abs=0.003)


def test_an_over_aggressive_cut_off_is_flagged_and_keeps_the_campaign_from_a_pass() -> None:
    """f_c = 3 Hz on a 0.2 s half-width (the rule needs 20 Hz; f_c w = 0.6, where order 2
    loses about 15 % of a half-sine's peak): the filtered peak falls far below the raw 180 N
    (more than 2 %); both rules are broken, each a blocker, and a campaign whose regions all
    pass is INCOMPLETE (exit 4), never PASS."""
    trial = make_trial("abdomen", 3000.0, 1, 180.0, noise=0.0)
    row = analyze_trial(trial, settings=_butterworth(3.0)).result
    kinds = {f.kind for f in row.force_filter_findings}
    assert kinds == {force_filter.LOWERS_PEAK, force_filter.CUTOFF_TOO_LOW}
    assert 0.05 < (row.raw_peak_force - row.peak_force) / row.raw_peak_force < 0.3
    assert any("below 4 / half-width = 20 Hz" in filter_finding_words(f)
               for f in row.force_filter_findings)
    blockers = force_filter.filter_blockers([row])
    assert {b.kind for b in blockers} == kinds
    assert overall_verdict(["PASS"], blockers) == "INCOMPLETE"


def test_a_filter_that_alone_brings_a_peak_under_the_limit_keeps_the_campaign_from_a_pass(
) -> None:
    """A 219.8 N half-sine on the abdomen (transient limit 220 N) with 0.3 N device noise:
    the recorded peak exceeds 220 N by the noise's excursion, the filtered one (order 2 at
    100 Hz) does not, lowered by well under 2 %, so no other rule is broken. Under simple
    acceptance the trial passes on the filtered peak; the measured samples exceed the limit,
    so the finding keeps the campaign INCOMPLETE (exit 4), never PASS."""
    trial = make_trial("abdomen", 3000.0, 1, 219.8, noise=0.3, seed=3)
    simple = dataclasses.replace(_butterworth(100.0), decision_rule="simple acceptance")
    row = analyze_trial(trial, settings=simple).result
    assert row.raw_peak_force > 220.0 >= row.peak_force  # the filter alone crosses the limit
    assert (row.raw_peak_force - row.peak_force) / row.raw_peak_force < 0.02
    assert row.verdict == "PASS"  # the trial's own check, on the filtered peak
    assert [f.kind for f in row.force_filter_findings] == [force_filter.HIDES_EXCEEDANCE]
    assert "exceeds the 220 N limit" in filter_finding_words(row.force_filter_findings[0])
    blockers = force_filter.filter_blockers([row])
    assert [b.kind for b in blockers] == [force_filter.HIDES_EXCEEDANCE]
    assert overall_verdict(["PASS"], blockers) == "INCOMPLETE"
    # Without the filter the same samples exceed the limit: the trial fails.
    plain = dataclasses.replace(simple, force_filter="none", force_filter_order=None,
                                force_filter_cutoff_hz=None)
    assert analyze_trial(trial, settings=plain).result.verdict == "FAIL"


def test_an_impact_too_short_for_the_devices_rate_has_no_admissible_cut_off() -> None:
    """A half-width of 3 ms at 2 kHz needs f_c >= 4 / 3 ms = 1333 Hz, above the 1 kHz Nyquist
    frequency: no low-pass keeps that peak on this device, whatever the cut-off."""
    findings = force_filter.impact_findings(100.0, 100.0, 0.003, 900.0, 2000.0, 0, 0.5)
    assert [f.kind for f in findings] == [force_filter.CUTOFF_TOO_LOW]
    assert findings[0].needed_cutoff == pytest.approx(4 / 0.003)
    assert findings[0].nyquist == 1000.0
    assert ("1333 Hz, not below the device's Nyquist frequency 1000 Hz"
            in filter_finding_words(findings[0]))


def test_only_the_peaks_a_verdict_stands_on_are_held_to_the_rules() -> None:
    """A 48 N re-impact lowered by 2.2 % (its noise) under a 220 N first impact changes no
    verdict (it is lower and judged against the same limit): not a finding; the first impact
    and the highest one are."""
    peaks = [(220.0, 219.0), (48.4, 47.3)]
    widths = [0.05, 0.05]
    impacts = [(0, 1.0), (1, 1.6)]
    assert force_filter.trial_findings(peaks, widths, impacts, 200.0, 2000.0) == ()
    peaks[0] = (220.0, 210.0)  # the verdict-setting peak lowered by 4.5 %
    found = force_filter.trial_findings(peaks, widths, impacts, 200.0, 2000.0)
    assert [(f.impact, f.time) for f in found] == [(0, 1.0)]
    assert [filter_finding_words(f).split(":")[0] for f in found] == [
        "impact 0 at 1.000 s (device clock)"]


def test_a_cut_off_at_or_above_nyquist_rejects_the_trial_naming_campaign_toml() -> None:
    trial = make_trial("abdomen", 3000.0, 1, 180.0)  # device at 2 kHz: Nyquist 1 kHz
    with pytest.raises(CampaignConfigError) as caught:
        analyze_trial(trial, settings=_butterworth(1000.0))
    message = str(caught.value)
    assert message.startswith("campaign.toml: [analysis] force_filter_cutoff_hz = 1000 Hz is "
                              "not below the Nyquist frequency 1000 Hz")
    assert "\n" not in message


@pytest.mark.parametrize(("analysis", "message"), [
    ({"force_filter": "butterworth"}, "'analysis.force_filter' = 'butterworth' needs "
                                      "'analysis.force_filter_cutoff_hz'"),
    ({"force_filter_cutoff_hz": 100.0}, "given but 'analysis.force_filter' is 'none'"),
    ({"force_filter": "bessel", "force_filter_cutoff_hz": 100.0}, "'analysis.force_filter'"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": 0.0},
     "'analysis.force_filter_cutoff_hz': Input should be greater than 0"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": -50.0},
     "'analysis.force_filter_cutoff_hz': Input should be greater than 0"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": float("inf")},
     "'analysis.force_filter_cutoff_hz'"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": float("nan")},
     "'analysis.force_filter_cutoff_hz'"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": 100.0, "force_filter_order": 0},
     "'analysis.force_filter_order': Input should be greater than or equal to 1"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": 100.0, "force_filter_order": 9},
     "'analysis.force_filter_order': Input should be less than or equal to 8"),
    ({"force_filter": "butterworth", "force_filter_cutoff_hz": 100.0, "force_filter_order": 2.5},
     "'analysis.force_filter_order'"),
])
def test_bad_filter_settings_are_rejected_at_load_in_one_line(analysis: dict, message: str
                                                              ) -> None:
    with pytest.raises(CampaignConfigError) as caught:
        campaign_config_from_dict({"analysis": analysis})
    text = str(caught.value)
    assert text.startswith("campaign.toml: ") and message in text and "\n" not in text


def _with_filter(folder: Path, **analysis: object) -> Path:
    config = tomllib.loads((folder / "campaign.toml").read_text(encoding="utf-8"))
    config.setdefault("analysis", {}).update(analysis)
    (folder / "campaign.toml").write_text(tomli_w.dumps(config), encoding="utf-8")
    return folder


def test_the_report_prints_the_choice_its_source_and_raw_and_filtered_peaks(tmp_path: Path
                                                                            ) -> None:
    """One chest trial of the twin campaign: by default the Method section says "none" from
    the package's default and the region page has no raw/filtered table; with order 2 at
    150 Hz from campaign.toml the Method section says so (the user's choice), the settings
    appendix lists the keys, the region page lists the raw and filtered peaks, and
    metrics.json names no filter blocker (the twin's 2 kHz device and its contacts meet the
    rules at 150 Hz)."""
    from iso15066_report.report.assemble import build_view
    from iso15066_report.report.method_view import method_rows

    stem = ["chest_02000rpm_r1"]
    default = analyze(subset_campaign(CSV_CAMPAIGN, tmp_path / "default", stem))
    rows = {r[0]: r for r in method_rows(default)}
    assert rows["Force filter"][1].startswith("none: the device's samples as recorded")
    assert rows["Force filter"][2].startswith("package default")
    assert "SAE J211/1 and ISO 6487" in rows["Force filter"][2]
    assert build_view(default).regions[0].force_filter == ""
    assert default.trials[0].raw_peak_force is None

    folder = _with_filter(subset_campaign(CSV_CAMPAIGN, tmp_path / "filtered", stem),
                          force_filter="butterworth", force_filter_cutoff_hz=150.0)
    filtered = analyze(folder)
    settings = filtered.parameters.settings
    assert (settings.force_filter, settings.force_filter_order,
            settings.force_filter_cutoff_hz) == ("butterworth", 2, 150.0)
    rows = {r[0]: r for r in method_rows(filtered)}
    assert rows["Force filter"][1].startswith("Butterworth low-pass, order 2, cut-off 150 Hz, "
                                              "zero phase")
    assert rows["Force filter"][2].startswith("the user's choice, campaign.toml [analysis]")
    keys = {s.key: s.value for s in filtered.settings}
    assert keys["analysis.force_filter"] == "'butterworth'"
    assert keys["analysis.force_filter_cutoff_hz"] == "150"
    trial, = filtered.trials
    assert trial.raw_peak_force == pytest.approx(default.trials[0].peak_force)  # same samples
    assert trial.peak_force <= trial.raw_peak_force
    view, = build_view(filtered).regions
    assert view.force_filter.startswith("Force filter chosen in campaign.toml [analysis]")
    row, = view.trials
    assert row.raw_peak == f"{trial.raw_peak_force:.1f}\u00a0N"
    assert row.peak_force == f"{trial.peak_force:.1f}\u00a0N" and row.filter_rules == "met"
    kinds = {b.kind for b in filtered.overall.blockers}
    assert not kinds & {force_filter.LOWERS_PEAK, force_filter.CUTOFF_TOO_LOW}
    data = json.loads(filtered.to_json())
    assert data["trials"][0]["raw_peak_force"] == trial.raw_peak_force


def test_force_filter_none_given_is_the_default_analysis(tmp_path: Path) -> None:
    """``force_filter = "none"`` written out changes no number: the trial records are equal to
    the default run's; only the stated source differs (the user's choice)."""
    stem = ["abdomen_02000rpm_r1"]
    default = analyze(subset_campaign(CSV_CAMPAIGN, tmp_path / "a", stem))
    given = analyze(_with_filter(subset_campaign(CSV_CAMPAIGN, tmp_path / "b", stem),
                                 force_filter="none"))
    assert given.trials == default.trials and given.regions == default.regions
    assert dataclasses.replace(given.parameters.settings,
                               force_filter_source="package default") == \
        default.parameters.settings
    assert given.parameters.settings.force_filter_source == "campaign.toml [analysis]"


# ------------------------------------------------------------------ recorded samples (redteam2)


@pytest.mark.parametrize(("offset", "order", "cutoff"), [(9, 4, 10.0), (12, 2, 10.0),
                                                         (15, 1, 15.0)])
def test_a_low_pass_does_not_hide_a_device_too_slow_for_the_contact(tmp_path, offset, order,
                                                                    cutoff):
    """The abdomen's 3000 rpm trial taken every 40th sample (2 kHz -> 50 Hz: 4 samples on
    the rise of its first contact, fewer than the 5 a peak needs: device_too_slow) and a
    chosen Butterworth at 10-15 Hz, below the 25 Hz Nyquist frequency. The filter widens the
    contact (its onset comes earlier: more filtered samples on the rise) and merges the first
    two contacts (the half-width over their joint span met 4 / w), so it passed without a flag
    or finding; the recorded samples are what the device resolved and keep it from a PASS."""
    import campaign_fuzz as cf

    name = "abdomen_03000rpm_r1.csv"
    cf.copy_trial(tmp_path, name, cf.sample_config())
    path = cf._force_path(tmp_path, name)
    header, table = cf._read_columns(path)
    cf._write_columns(path, header, table[offset::40])
    cf._set_analysis(tmp_path, force_filter="butterworth", force_filter_order=order,
                     force_filter_cutoff_hz=cutoff)
    result = cf.outcome(tmp_path, name)
    assert not result.rejected and result.verdict != "PASS"
    assert "device_too_slow" in result.flags, result.flags


def test_the_cut_off_rule_takes_the_narrowest_recorded_contact_of_a_merged_impact():
    """Two recorded contacts (100 ms and 40 ms wide) merged by a low-pass into one impact:
    the rule needs 4 / 40 ms = 100 Hz, not 4 / (the joint span's half-width)."""
    t = np.arange(0.0, 1.0, 1e-3)
    f = (np.where((t > 0.2) & (t < 0.3), 100.0, 0.0)
         + np.where((t > 0.5) & (t < 0.54), 100.0, 0.0))
    width = force_filter.recorded_half_width(f, 1e3, 200, 540, [(201, 299), (501, 539)])
    assert width == pytest.approx(0.039)
    kinds = [x.kind for x in force_filter.impact_findings(100.0, 99.5, width, 50.0, 1e3, 0, 0.2)]
    assert kinds == [force_filter.CUTOFF_TOO_LOW]
    # Over the merged span (0.339 s) 50 Hz would have met 4 / w = 11.8 Hz.
    assert force_filter.impact_findings(100.0, 99.5, force_filter.half_width(f, 1e3, 200, 540),
                                        50.0, 1e3, 0, 0.2) == ()
