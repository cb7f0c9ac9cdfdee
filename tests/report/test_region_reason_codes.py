"""A region's model choice, its limiting response, and its fits' lack-of-fit and residual tests
carry codes and numbers; the report puts them in words.

The sentences below are the ones the analysis itself wrote into metrics.json before the codes
(schema 10 before this change: ``chosen_model_reason``, ``peak_chosen_model_reason``,
``response_reason``, ``LackOfFit.note``, ``Diagnostic.note``), printed by that version for the
same rows (the sample campaign, tests/csv_campaign, the cases built here): the report must print
the same words now.
"""

from __future__ import annotations

import ast
import dataclasses
import json
import typing
from types import SimpleNamespace
from pathlib import Path

import jsonschema
import pytest

from iso15066_report.assessment.bounds.fit_diagnostics import lack_of_fit, residual_diagnostics
from iso15066_report.assessment.bounds.permissible import lower_of_responses
from iso15066_report.assessment.bounds.regression import fit_both
from iso15066_report.assessment.bounds.speed_basis import choose_model
from iso15066_report.assessment.impacts.limit_checks import GUARDED, guarded_speed_limit
from iso15066_report.assessment.record import (
    DIAGNOSTIC_CODES, LACK_OF_FIT_CODES, MODEL_REASON_CODES, RESPONSE_REASON_CODES, SCHEMA_FILE,
    CAMPAIGN_KIND_CODES, CampaignKindCode, DeviceInfo, DiagnosticCode, LackOfFitCode, ModelReason, ModelReasonCode, RegionResult,
    ResponseReason, ResponseReasonCode, SpeedBound)
from iso15066_report.assessment.record import (TRIALS_REASON_CODES, VALIDATION_REASON_CODES,
                                               VERDICT_REASON_CODES, TrialsReasonCode,
                                               ValidationReasonCode, VerdictReasonCode)
from iso15066_report.assessment.verdicts.compliance import trials_verdict_reason
from iso15066_report.assessment.verdicts.operating import operating_verdict
from iso15066_report.report import region_reasons, verdict_reasons
from iso15066_report.report.verdict_reasons import verdict_words
from iso15066_report.assessment.verdicts.validation import validate_region
from iso15066_report.report.region_reasons import (campaign_kind_words, diagnostic_words,
                                                   lack_of_fit_words, model_words,
                                                   response_words)

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"
LEVEL = "upper tolerance bound (95 % of contacts, 90 % confidence)"
#: The region's reason fields (a reason of a rejected file is an error message, not one).
REGION_REASONS = ("chosen_model_reasons", "peak_chosen_model_reasons", "response_reason",
                  "verdict_reason", "campaign_kind_reason")
GUARD = ("speeds derived against 275.0 N, the largest reading that conforms to the 280 N limit "
         "under guarded acceptance (U = 5 N)")


def test_the_sample_prints_the_words_schema_10_wrote_before_the_codes(sample_analysis) -> None:
    chest, abdomen = sample_analysis.region("chest"), sample_analysis.region("abdomen")
    assert [r.code for r in chest.chosen_model_reasons] == ["lower_of_two_models",
                                                             "guarded_acceptance"]
    assert model_words(chest.chosen_model_reasons, chest.fits) == (
        f"the lower {LEVEL} speed of the two models (with intercept 3418 rpm, through the origin "
        "3408 rpm); with intercept passes lack of fit (p = 0.494); through the origin passes "
        f"lack of fit (p = 0.123); {GUARD}")
    assert model_words(chest.peak_chosen_model_reasons, chest.peak_fits) == (
        "with intercept fails lack of fit (p = 0.00583); through the origin fails lack of fit "
        "(p = 4.6e-05): no line is used; through the origin is drawn, it has the lower "
        f"{LEVEL} speed")
    assert chest.response_reason.code == "highest_peak_lack_of_fit"
    assert response_words(chest.response_reason) == (
        "the highest-peak line (first impact and re-impacts) fails the lack-of-fit test, so no "
        "line bounds the re-impacts between tested speeds: the speed stands only on tested "
        "speeds at or below the first-impact line's 3408 rpm")
    assert [diagnostic_words(d) for d in chest.fit("intercept").diagnostics] == [
        "residuals not normal (p = 0.0415 < 0.05)", ""]
    assert model_words(abdomen.chosen_model_reasons, abdomen.fits) == (
        "with intercept: the only model not contradicted by the data (with intercept passes "
        "lack of fit (p = 0.155); through the origin fails lack of fit (p = 0.017); through the "
        f"origin left out); its {LEVEL} speed 5220 rpm; speeds derived against 215.0 N, the "
        "largest reading that conforms to the 220 N limit under guarded acceptance (U = 5 N)")
    assert response_words(abdomen.response_reason) == (
        "the first-impact and highest-peak lines give the same speed, 5220 rpm (no re-impact "
        "above its first impact)")
    assert lack_of_fit_words(abdomen.fit("origin").lack_of_fit) == (
        "lack of fit (p = 0.017 < 0.1): the straight line does not describe these data")
    assert lack_of_fit_words(abdomen.fit("intercept").lack_of_fit) == ""  # it passes


def _fits(speeds, forces):
    return fit_both(speeds, forces, limit=280.0, alpha=0.1, coverage=0.95, confidence=0.9,
                    groups=speeds)


def test_each_model_code_against_the_sentence_choose_model_wrote() -> None:
    # too few distinct speeds: no fit
    few = _fits([1000.0, 1000.0], [30.0, 31.0])
    model, _, why = choose_model(*few)
    assert (model, why) == ("origin", ModelReason("too_few_speeds_for_fit", model="origin"))
    assert model_words((why,), few) == (
        "through the origin (Eq. 27); too few distinct speeds for a fit")
    # no repeated speed: neither test can be made, both models kept, the lower speed wins
    once = _fits([1e3, 2e3, 3e3, 4e3], [30.0, 61.0, 89.0, 121.0])
    model, speed, why = choose_model(*once)
    assert why == ModelReason("lower_of_two_models", model=model)
    speeds = {f.model: f"{f.tolerance_speed.speed_rpm:.0f} rpm" for f in once}
    assert model_words((why,), once) == (
        f"the lower {LEVEL} speed of the two models (with intercept {speeds['intercept']}, "
        f"through the origin {speeds['origin']}); with intercept: lack of fit not tested: no "
        "speed was repeated, so there is no pure error; through the origin: lack of fit not "
        "tested: no speed was repeated, so there is no pure error")


def test_each_lack_of_fit_and_diagnostic_code_against_the_note_the_analysis_wrote() -> None:
    exact = [3.0, 3.0, 5.0, 5.0, 7.0, 7.0]
    flat = lack_of_fit([1.0, 1.0, 2.0, 2.0, 3.0, 3.0], exact, exact, n_params=2, alpha=0.1)
    assert (flat.code, flat.passed) == ("exact_fit", None)
    assert lack_of_fit_words(flat) == (
        "not tested: the line passes through every repeated value exactly")
    two = lack_of_fit([1.0, 1.0, 2.0, 2.0], [3.0, 3.5, 5.0, 5.5], [3.25, 3.25, 5.25, 5.25],
                      n_params=2, alpha=0.1)
    assert (two.code, two.df_lack_of_fit, two.parameters) == ("no_lack_of_fit_df", 0, 2)
    assert lack_of_fit_words(two) == (
        "not tested: 2 distinct speeds leave no degrees of freedom for lack of fit of a "
        "2-parameter line")
    misses = lack_of_fit([1.0, 1.0, 2.0, 2.0, 3.0, 3.0], [3.0, 3.0, 6.0, 6.0, 7.0, 7.0],
                         [3.5, 3.5, 5.5, 5.5, 7.5, 7.5], n_params=2, alpha=0.1)
    assert misses.code == "lack_of_fit_exact_repetitions" and misses.passed is False
    assert lack_of_fit_words(misses) == (
        "lack of fit: the repetitions agree exactly and the straight line misses their means, "
        "so it does not describe these data")
    equal = residual_diagnostics([1.0, 2.0, 3.0, 4.0, 5.0, 6.0], [0.5] * 6)
    assert [(d.code, diagnostic_words(d)) for d in equal] == [
        ("residuals_all_equal", "not run: residuals are all equal"),
        ("squared_residuals_all_equal", "not run: squared residuals are all equal")]
    short = residual_diagnostics([1.0, 2.0], [0.5, -0.5])
    assert [diagnostic_words(d) for d in short] == ["not run: n = 2 < 3", "not run: n = 2 < 6"]


def test_each_response_code_against_the_sentence_lower_of_responses_wrote() -> None:
    fitted = _fits([1e3, 1e3, 2e3, 2e3, 3e3, 3e3], [30.0, 31.0, 60.0, 61.0, 90.0, 91.0])

    def reason(first: SpeedBound, peak: SpeedBound) -> ResponseReason:
        return lower_of_responses(first, peak, fitted, [], 280.0)[1]

    at = SpeedBound("bounded", 5000.0)
    cases = {
        "first_impact_no_speed": (reason(SpeedBound("not bounded", None), at),
                                  "the first-impact line gives no permissible speed"),
        "highest_peak_no_speed": (reason(at, SpeedBound("not bounded", None)),
                                  "the first-impact line limits it (5000 rpm); the highest-peak "
                                  "line gives no speed (not bounded)"),
        "highest_peak_limits": (reason(at, SpeedBound("bounded", 4000.0)),
                                "the highest-peak line (first impact and re-impacts) limits it: "
                                "4000 rpm, below the first-impact line's 5000 rpm, because "
                                "re-impacts reach higher forces than the first contact"),
        "same_speed": (reason(at, SpeedBound("bounded", 5000.2)),
                       "the first-impact and highest-peak lines give the same speed, 5000 rpm "
                       "(no re-impact above its first impact)"),
        "first_impact_limits": (reason(at, SpeedBound("bounded", 6000.0)),
                                "the first-impact line limits it: 5000 rpm, below the "
                                "highest-peak line's 6000 rpm"),
    }
    for code, (got, words) in cases.items():
        assert (got.code, response_words(got)) == (code, words)
    failing = [dataclasses.replace(f, lack_of_fit=dataclasses.replace(
        f.lack_of_fit, passed=False, code="lack_of_fit")) for f in fitted]
    zero = lower_of_responses(SpeedBound("exceeded at zero speed", 0.0), at, failing, [], 280.0)
    assert response_words(zero[1]) == "the first-impact bound exceeds the limit at 0 rpm"
    assert response_words(None) == ""  # no response compared: the report prints a dash


def test_the_guarded_reason_words_both_kinds_of_uncertainty() -> None:
    _, absolute = guarded_speed_limit(280.0, DeviceInfo(force_uncertainty_N=5.0), GUARDED)
    assert model_words((absolute,), ()) == GUARD
    _, percent = guarded_speed_limit(220.0, DeviceInfo(force_uncertainty_percent=10.0), GUARDED)
    assert (percent.force, percent.uncertainty, percent.uncertainty_percent) == (
        pytest.approx(200.0), None, 10.0)
    assert model_words((percent,), ()) == (
        "speeds derived against 200.0 N, the largest reading that conforms to the 220 N limit "
        "under guarded acceptance (U = 10 % of the reading)")


def test_each_campaign_kind_code_against_the_sentence_validate_region_wrote(
        sample_analysis) -> None:
    chest = sample_analysis.region("chest")
    trials = sample_analysis.trials_in(chest)
    assert campaign_kind_words(chest.campaign_kind_reason) == (
        "a speed sweep (3 speeds tested): the permissible speed from the fit, the operating "
        "speed 2450 rpm validated against it")  # the sample's words

    def kind(trial_rows, operating: float | None) -> str:
        region = dataclasses.replace(chest, operating_speed_rpm=operating)
        judged = validate_region(region, trial_rows, 275.0, rule="each repetition",
                                 coverage=0.95, confidence=0.9)
        return campaign_kind_words(judged.campaign_kind_reason)

    at_2450 = [t for t in trials if t.speed_rpm == 2450.0]
    assert len(at_2450) == 3
    assert kind(trials, None) == "a speed sweep (3 speeds tested); no operating speed given"
    assert kind(at_2450, None) == "tested at 2450 rpm only; no operating speed given"
    assert kind(at_2450, 3000.0) == "tested at 2450 rpm only"
    assert kind([], None) == "no trial; no operating speed given"
    assert kind(at_2450, 2450.0) == (
        "validation: every trial at the operating speed 2450 rpm (3 repetitions), no speed "
        "sweep, so no fit and no permissible speed")
    assert campaign_kind_words(None) == ""


def test_every_code_has_words_and_a_published_meaning_and_round_trips(sample_analysis) -> None:
    assert set(typing.get_args(ModelReasonCode)) == set(region_reasons.MODEL_WORDS_OF) == set(
        MODEL_REASON_CODES)
    assert set(typing.get_args(ResponseReasonCode)) == set(region_reasons.RESPONSE_WORDS) == set(
        RESPONSE_REASON_CODES)
    assert set(typing.get_args(LackOfFitCode)) == set(LACK_OF_FIT_CODES)
    assert set(typing.get_args(CampaignKindCode)) == set(CAMPAIGN_KIND_CODES)
    assert set(typing.get_args(DiagnosticCode)) == set(DIAGNOSTIC_CODES)
    assert set(typing.get_args(VerdictReasonCode)) == set(verdict_reasons.VERDICT_WORDS) == set(
        VERDICT_REASON_CODES)
    assert set(typing.get_args(TrialsReasonCode)) == set(verdict_reasons.TRIALS_WORDS) == set(
        TRIALS_REASON_CODES)
    assert set(typing.get_args(ValidationReasonCode)) == set(
        verdict_reasons.VALIDATION_WORDS) == set(VALIDATION_REASON_CODES)
    schema = json.loads(Path(SCHEMA_FILE).read_text(encoding="utf-8"))
    for record, codes in (("ModelReason", MODEL_REASON_CODES),
                          ("ResponseReason", RESPONSE_REASON_CODES),
                          ("LackOfFit", LACK_OF_FIT_CODES), ("Diagnostic", DIAGNOSTIC_CODES),
                          ("CampaignKindReason", CAMPAIGN_KIND_CODES),
                          ("VerdictReason", VERDICT_REASON_CODES),
                          ("TrialsReason", TRIALS_REASON_CODES),
                          ("ValidationReason", VALIDATION_REASON_CODES)):
        published = schema["$defs"][record]["properties"]["code"]["oneOf"]
        assert [c["const"] for c in published] == list(codes)
    chest = sample_analysis.region("chest")
    data = chest.to_dict()
    assert RegionResult.from_dict(data) == chest
    region_schema = {**schema["$defs"]["RegionResult"], "$defs": schema["$defs"]}
    jsonschema.Draft202012Validator(region_schema).validate(data)
    assert data["response_reason"]["cap"]["speed_rpm"] == chest.response_reason.cap.speed_rpm
    with pytest.raises(ValueError, match="code"):
        RegionResult.from_dict({**data, "chosen_model_reasons": [{"code": "lower"}]})


def test_no_assessment_module_words_a_fit_or_reads_a_reason_text() -> None:
    """The analysis never builds these sentences (the words live in the report) and never
    searches the text of a reason, note or code."""
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40
    for path in paths:
        text = path.read_text(encoding="utf-8")
        for words in ("lack of fit (p", "is drawn, it has the lower", "limit under guarded acceptance (U",
                      "(no re-impact above its first impact)", "not run: n =", "a single trial passes (no "
                      "tolerance bound", "trials above it are characterisation, not failing",
                      "is at or below the maximum permissible speed", "trials at or below the "
                      "operating speed", "without stating that transient head", "at contact, as "
                      "its trials were", "is not permissible (ISO/TS 15066 A.3.2)", "give the "
                      "application's operating speed (campaign", "the tolerance bound decides (validation "
                      "rule)", "tolerance bound of the highest peaks (", "assessed repetitions, "):
            assert words not in text, f"{path.name} builds a sentence of the report: {words!r}"
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                owner = node.func.value
                if (node.func.attr in ("split", "startswith", "endswith", "rstrip") and
                        isinstance(owner, ast.Attribute) and
                        (owner.attr.endswith("note") or owner.attr in REGION_REASONS)):
                    pytest.fail(f"{path.name}:{node.lineno} reads the text of .{owner.attr}")
            if isinstance(node, ast.Compare) and any(isinstance(op, (ast.In, ast.NotIn))
                                                     for op in node.ops):
                right = node.comparators[0]
                if isinstance(right, ast.Attribute) and (right.attr.endswith("note") or
                                                         right.attr in REGION_REASONS):
                    pytest.fail(f"{path.name}:{node.lineno} searches the text of .{right.attr}")


def _row(i: int, speed: float, verdict: str, margin: float = 1.0, fit_speed=None,
         measured: bool = True) -> SimpleNamespace:
    return SimpleNamespace(trial_id=f"t{i}_{speed:.0f}", speed_rpm=speed, verdict=verdict,
                           margin=margin, peak_measured=measured,
                           fit_speed_rpm=speed if fit_speed is None else fit_speed)


def test_each_verdict_code_against_the_sentence_operating_verdict_wrote() -> None:
    """The sentences schema 10 wrote into ``verdict_reason`` before the codes, for these rows
    (main at f6b5194 printed exactly these)."""
    sweep = [_row(1, 1000.0, "PASS"), _row(2, 2000.0, "PASS", fit_speed=1950.0),
             _row(3, 2000.0, "PASS", fit_speed=1950.0), _row(4, 3000.0, "PASS")]
    fail = [_row(1, 1000.0, "PASS"), _row(2, 2000.0, "FAIL", -3.0), _row(3, 3000.0, "FAIL", -9.0)]
    unmade = [_row(1, 1000.0, "PASS"), _row(2, 2000.0, "PASS"), _row(3, 2000.0, "NOT ASSESSED")]
    below = [_row(1, 1000.0, "PASS"), _row(2, 1960.0, "PASS")]
    none = [_row(1, 1000.0, "NOT ASSESSED", measured=False)]
    bound, low = SpeedBound("bounded", 2500.0), SpeedBound("bounded", 1500.0)

    def said(rows, permissible, v_op, **pending):
        tv, tr = trials_verdict_reason(rows)
        verdict, why, _ = operating_verdict(rows, permissible, v_op, tv, tr, **pending)
        return verdict, why.code, verdict_words(why)

    assert said(none, bound, 1000.0) == ("NOT ASSESSED", "trials_not_assessed",
                                         "no trial of this region has an impact")
    assert said(sweep, bound, None) == ("CHARACTERISED", "no_operating_speed", (
        "characterised, not validated: permissible up to 2500 rpm; give the application's "
        "operating speed (campaign.toml [application]) for a verdict; the trials at their own "
        "speeds: all 4 assessed trials are within the limits"))
    assert said(fail, bound, 2000.0) == ("FAIL", "confirmation_trials_fail", (
        "1 of 2 trials at or below the operating speed 2000 rpm exceed a limit (worst: t2_2000 "
        "at 2000 rpm); 1 trials above it are characterisation, not failing the verdict"))
    assert said(sweep, low, 2000.0) == ("FAIL", "above_permissible", (
        "the operating speed 2000 rpm (driven at 1950 rpm at contact, as its trials were) is "
        "above the maximum permissible speed 1500 rpm; 1 trials above it are "
        "characterisation, not failing the verdict"))
    assert said(sweep, bound, 2000.0, unanalysed=[("gone.mcap", 2000.0)],
                present=SpeedBound("bounded", 1900.0)) == ("FAIL", "above_permissible", (
                    "the operating speed 2000 rpm (driven at 1950 rpm at contact, as its trials "
                    "were) is above the maximum permissible speed the analysed trials give 1900 "
                    "rpm; 1 trials above it are characterisation, not failing the verdict"))
    assert said(sweep, low, 1000.0, unanalysed=[("a.mcap", 5e3), ("b.mcap", 5e3)],
                unassessed=[("y", 5e3)], present=SpeedBound("bounded", 9e3))[2] == (
        "the operating speed 1000 rpm is at or below the maximum permissible speed 1500 rpm and "
        "all 1 trials at it pass; 3 trials above it are characterisation, not failing the "
        "verdict")
    assert said(sweep, SpeedBound("bounded", 1900.0), 2000.0,
                unanalysed=[("a.mcap", 5e3), ("b.mcap", 5e3)], unassessed=[("y", 5e3)],
                present=SpeedBound("bounded", 9e3)) == ("CHARACTERISED", "pending_trials", (
                    "the operating speed 2000 rpm cannot be validated: a.mcap, b.mcap are "
                    "listed in campaign.toml [trials] but not analysed (absent or rejected) and "
                    "y is not assessed (a check could not be made) and might have failed, so the "
                    "region is provisionally permissible up to 1900 rpm, below the operating "
                    "speed; run the missing trials and repeat those not assessed; 1 trials above "
                    "it are characterisation, not failing the verdict"))
    assert said(sweep, SpeedBound("not determined", None), 2000.0)[1:] == (
        "no_permissible_speed", "the operating speed 2000 rpm cannot be validated: maximum "
        "permissible speed not determined; 1 trials above it are characterisation, not "
        "failing the verdict")
    assert said(sweep, bound, 1500.0)[1:] == (
        "not_confirmed_at_speed", "the operating speed 1500 rpm is at or below the maximum "
        "permissible speed 2500 rpm, but no assessed trial at the operating speed confirms it "
        "(the 1 trials below it do not confirm it): test at the operating speed; 3 trials "
        "above it are characterisation, not failing the verdict")
    assert said(unmade, bound, 2000.0)[1:] == (
        "confirmation_not_assessed", "the operating speed 2000 rpm is at or below the maximum "
        "permissible speed 2500 rpm, but 1 of the 2 confirmation trials at it are not assessed "
        "(t3_2000): a check could not be made, so they might have failed; repeat them")
    assert said(below, bound, 2000.0)[1:] == (
        "above_tested_speeds", "the operating speed 2000 rpm is at or below the maximum "
        "permissible speed 2500 rpm, but above the highest assessed tested speed 1960 rpm: the "
        "fit is extrapolated there and no trial confirms it; test at or above the operating "
        "speed")
    assert said(sweep, bound, 2000.0) == ("PASS", "confirmed", (
        "the operating speed 2000 rpm (driven at 1950 rpm at contact, as its trials were) is at "
        "or below the maximum permissible speed 2500 rpm and all 2 trials at it pass; 1 trials "
        "above it are characterisation, not failing the verdict"))
