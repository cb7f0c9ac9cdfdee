"""The observer comparison's method (filtering of each mode, smoothing of the peaks, the sign
convention of gamma, the observers' discretisation, the impacts violating Levant's condition)
is codes and numbers in metrics.json; the report puts them in words.

The sentences below are the ones the analysis itself wrote into metrics.json before the codes
(schema 10 before this change: ``observers.filtering``, ``identical_filtering.filtering``,
``smoothing``, ``gamma.convention``, ``levant.violated[]``,
``parameters.settings.observer_discretisation``), as main at a14e64e wrote them for the sample
campaign: the report must print the same words now.
"""

from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path

import jsonschema
import pytest

from iso15066_report.assessment.observer_scores import observer_evaluation as oe
from iso15066_report.assessment.observer_scores import observer_metrics as om
from iso15066_report.assessment.record import (
    DISCRETISATION_CODES, FILTERING_CODES, GAMMA_CONVENTIONS, SCHEMA_FILE, SMOOTHING_CODES,
    AnalysisSettings, FilteringCode, Gamma, GammaConvention, LevantSummary, LevantViolation,
    ObserverComparison, ObserverDiscretisation, ObserverFiltering, ObserverMode, PeakSmoothing,
    SmoothingCode)
from iso15066_report.core.observers.estimators import ObserverParams
from iso15066_report.report import observer_words
from iso15066_report.report.observer_view import observer_caption, observer_notes
from iso15066_report.report.observer_words import (DISCRETISATION_WORDS, GAMMA_CONVENTION_WORDS,
                                                   filtering_words, levant_violation_words,
                                                   smoothing_words)

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"

AS_CONFIGURED = ("as configured: the simple DOB on current and encoder speed low-passed at 2 Hz "
                 "(Eq. 18), the HOSM on the unfiltered current and encoder angle")
IDENTICAL = ("identical filtering (the paper's condition, Sections 5.3 and 5.4): the same "
             "first-order low-pass at 2 Hz on the current and the speed measurement fed to both "
             "observers (the simple DOB differentiates the low-passed encoder speed, Eq. 18; the "
             "HOSM takes the low-passed encoder angle, whose rate is that speed, and the "
             "low-passed current, Eq. 16, 19, 20); no estimate filtered")
SMOOTHING = ("peaks, peak times, half-widths and Eq. 25 are taken after a zero-phase moving "
             "average over 1/10 of each impact's measured half-width (at least 3 samples), "
             "applied alike to the measured torque and the estimates, so the HOSM's chattering "
             "does not raise its peak; raw peaks are in metrics.json")
CONVENTION = ("gamma = (A_hat_HOSM / t_peak_HOSM) / (A_hat_simple / t_peak_simple) - 1, positive "
              "when HOSM outperforms simple; Eq. 26 as printed (1 - ratio) is its negative")
# The discretisation row names both observers (it read "explicit Euler at the log's sample
# period" before the codes, true of the HOSM only: kernels.simple_step takes backward differences
# of the encoder and an exactly discretised low-pass).
DISCRETISATION = ("at the log's sample period: the simple DOB with backward differences of the "
                  "encoder and a first-order low-pass discretised exactly (zero-order hold), the "
                  "HOSM with explicit (forward) Euler of the Luenberger observer and the Levant "
                  "differentiator (Eq. 19)")


def test_the_sample_prints_the_words_schema_10_wrote_before_the_codes(sample_analysis) -> None:
    observers = sample_analysis.observers
    # the codes carry the numbers the sentences printed: the sample's 2 Hz cut-off, 1/10, 3
    assert observers.filtering == ObserverFiltering("as_configured", 2.0)
    assert observers.identical_filtering.filtering == ObserverFiltering("identical_filtering", 2.0)
    assert observers.smoothing == PeakSmoothing("zero_phase_moving_average", 0.1, 3)
    assert filtering_words(observers.filtering) == AS_CONFIGURED
    assert filtering_words(observers.identical_filtering.filtering) == IDENTICAL
    assert smoothing_words(observers.smoothing) == SMOOTHING
    assert GAMMA_CONVENTION_WORDS[observers.gamma.convention] == CONVENTION
    assert GAMMA_CONVENTION_WORDS[observers.identical_filtering.gamma.convention] == CONVENTION
    assert DISCRETISATION_WORDS[
        sample_analysis.parameters.settings.observer_discretisation] == DISCRETISATION
    # 54 of 73 transient impacts need more than N = 400; the gain is kept unrounded
    levant = observers.levant
    assert (levant.n_violated, len(levant.violated)) == (54, 54)
    first = levant.violated[0]
    assert (first.trial_id, first.impact_index) == ("skull_and_forehead_00300rpm_r1", 1)
    assert first.required_gain == pytest.approx(468.4366, abs=1e-3)
    assert [levant_violation_words(v) for v in levant.violated[:3]] == [
        "skull_and_forehead_00300rpm_r1 impact 2: N >= 468",
        "skull_and_forehead_00300rpm_r2 impact 2: N >= 524",
        "skull_and_forehead_00300rpm_r3 impact 2: N >= 506"]
    assert levant_violation_words(levant.violated[-1]) == "pelvis_07200rpm_r3 impact 1: N >= 1660"
    # each region's comparison has the same method and its own violations
    abdomen = sample_analysis.region("abdomen").observers
    assert filtering_words(abdomen.filtering) == AS_CONFIGURED
    assert smoothing_words(abdomen.smoothing) == SMOOTHING
    assert [levant_violation_words(v) for v in abdomen.levant.violated] == [
        "abdomen_05700rpm_r1 impact 1: N >= 511", "abdomen_05700rpm_r2 impact 1: N >= 557",
        "abdomen_05700rpm_r3 impact 1: N >= 552", "abdomen_07500rpm_r1 impact 1: N >= 757",
        "abdomen_07500rpm_r2 impact 1: N >= 767", "abdomen_07500rpm_r3 impact 1: N >= 727"]


def test_each_filtering_code_words_its_own_cutoff() -> None:
    # the cut-off comes from the record (printed with :g), not from the package default 2 Hz
    configured = filtering_words(ObserverFiltering("as_configured", 0.75))
    assert configured == AS_CONFIGURED.replace("at 2 Hz", "at 0.75 Hz")
    identical = filtering_words(ObserverFiltering("identical_filtering", 12.5))
    assert identical == IDENTICAL.replace("at 2 Hz", "at 12.5 Hz")
    assert filtering_words(None) == ""  # a comparison made without the method recorded


def test_the_comparison_records_the_cutoff_and_the_smoothing_it_ran_with(sample_analysis) -> None:
    # re-aggregated with another cut-off: both modes name that cut-off, the smoothing is the
    # moving average the metrics were taken with (observer_metrics' constants)
    comparison = oe.observer_comparison(sample_analysis.trials, None,
                                        ObserverParams(lowpass_cutoff=7.0))
    assert comparison.filtering == ObserverFiltering("as_configured", 7.0)
    assert comparison.identical_filtering.filtering == ObserverFiltering("identical_filtering", 7.0)
    assert comparison.smoothing == PeakSmoothing("zero_phase_moving_average",
                                                 om.SMOOTHING_FRACTION, om.MIN_SMOOTHING_SAMPLES)
    assert comparison.gamma.convention == comparison.identical_filtering.gamma.convention == (
        "ratio_minus_one")
    # a violation is an impact whose Levant check failed, with that check's own gain
    levant_of = {(t.trial_id, i.index): i.levant for t in sample_analysis.trials
                 for i in t.impacts if i.kind == "transient" and i.levant is not None}
    failed = [key for key, check in levant_of.items() if not check.satisfied]
    assert [(v.trial_id, v.impact_index) for v in comparison.levant.violated] == failed
    assert all(v.required_gain == levant_of[(v.trial_id, v.impact_index)].required_gain
               for v in comparison.levant.violated)


def test_smoothing_words_take_the_fraction_and_the_minimum_and_the_caption_capitalises() -> None:
    words = smoothing_words(PeakSmoothing("zero_phase_moving_average", 0.2, 5))
    assert words == SMOOTHING.replace("1/10", "1/5").replace("at least 3", "at least 5")
    assert smoothing_words(None) == ""
    aggregates = ()
    with_smoothing = ObserverComparison(aggregates, Gamma(None, 0), None,
                                        smoothing=PeakSmoothing("zero_phase_moving_average",
                                                                0.1, 3))
    caption = observer_caption(with_smoothing)
    assert f" {SMOOTHING[0].upper()}{SMOOTHING[1:]}. Definitions on the summary page." in caption
    # without a recorded smoothing the caption has no sentence on it
    bare = observer_caption(ObserverComparison(aggregates, Gamma(None, 0), None))
    assert "moving average" not in bare and bare.endswith(
        "Transient impacts only. Definitions on the summary page.")


def test_levant_violations_number_from_one_round_the_gain_and_name_three() -> None:
    # impact_index is 0-based (as in the trial's impacts), the words count from 1; the gain is
    # rounded to a whole number only in the words
    assert levant_violation_words(LevantViolation("t1", 0, 467.5001)) == "t1 impact 1: N >= 468"
    assert levant_violation_words(LevantViolation("t1", 3, 1847.49)) == "t1 impact 4: N >= 1847"
    violated = tuple(LevantViolation(f"t{k}", k, 500.0 + k) for k in range(5))
    levant = LevantSummary(hosm_gain=400.0, n_impacts=9, n_violated=5, max_required_gain=504.0,
                           violated=violated)
    (note,) = observer_notes(ObserverComparison((), Gamma(None, 0), None, levant=levant))
    assert note == (
        "FLAGGED: Levant's condition N \u2265 max|d\u03c4/dt|/\u0134 is violated on 5 of 9 "
        "impacts with N = 400 (the fastest needs N \u2265 504): t0 impact 1: N >= 500; t1 impact "
        "2: N >= 501; t2 impact 3: N >= 502; and 2 more. On these impacts the HOSM "
        "differentiator is not exact; its figures are indicative.")


def test_every_code_has_words_and_a_published_meaning_and_round_trips(sample_analysis) -> None:
    assert set(typing.get_args(FilteringCode)) == set(observer_words.FILTERING_WORDS) == set(
        FILTERING_CODES)
    assert set(typing.get_args(SmoothingCode)) == set(observer_words.SMOOTHING_WORDS) == set(
        SMOOTHING_CODES)
    assert set(typing.get_args(GammaConvention)) == set(GAMMA_CONVENTION_WORDS) == set(
        GAMMA_CONVENTIONS)
    assert set(typing.get_args(ObserverDiscretisation)) == set(DISCRETISATION_WORDS) == set(
        DISCRETISATION_CODES)
    schema = json.loads(Path(SCHEMA_FILE).read_text(encoding="utf-8"))
    for record, field, codes in (("ObserverFiltering", "code", FILTERING_CODES),
                                 ("PeakSmoothing", "code", SMOOTHING_CODES),
                                 ("Gamma", "convention", GAMMA_CONVENTIONS),
                                 ("AnalysisSettings", "observer_discretisation",
                                  DISCRETISATION_CODES)):
        published = schema["$defs"][record]["properties"][field]["oneOf"]
        assert [c["const"] for c in published] == list(codes)
        assert all(c["description"] for c in published)
    observers = sample_analysis.observers
    data = observers.to_dict()
    assert ObserverComparison.from_dict(data) == observers
    jsonschema.Draft202012Validator({**schema["$defs"]["ObserverComparison"],
                                     "$defs": schema["$defs"]}).validate(data)
    assert data["levant"]["violated"][0] == {"trial_id": "skull_and_forehead_00300rpm_r1",
                                             "impact_index": 1,
                                             "required_gain": observers.levant.violated[0]
                                             .required_gain}
    with pytest.raises(ValueError, match="code"):
        ObserverComparison.from_dict({**data, "filtering": {"code": "configured",
                                                            "lowpass_cutoff_hz": 2.0}})
    with pytest.raises(ValueError, match="convention"):
        ObserverComparison.from_dict({**data, "gamma": {**data["gamma"], "convention": CONVENTION}})
    settings = AnalysisSettings().to_dict()
    with pytest.raises(ValueError, match="observer_discretisation"):
        AnalysisSettings.from_dict({**settings, "observer_discretisation": DISCRETISATION})


def test_no_assessment_module_words_the_observer_method() -> None:
    """The analysis never builds these sentences (the words live in the report), and the
    record's method fields are typed records and codes, not text."""
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40
    for path in paths:
        text = path.read_text(encoding="utf-8")
        for words in ("as configured: the simple DOB", "(the paper's condition, Sections 5.3 and "
                      "5.4): the same", "moving average over 1/", "raw peaks are in metrics.json",
                      "outperforms simple; Eq. 26", ": N >= {", "explicit Euler at the log's"):
            assert words not in text, f"{path.name} builds a sentence of the report: {words!r}"
    hints = {cls: typing.get_type_hints(cls) for cls in (ObserverMode, ObserverComparison,
                                                         LevantSummary, Gamma, AnalysisSettings)}
    assert hints[ObserverMode]["filtering"] is ObserverFiltering
    assert hints[ObserverComparison]["filtering"] == ObserverFiltering | None
    assert hints[ObserverComparison]["smoothing"] == PeakSmoothing | None
    assert hints[LevantSummary]["violated"] == tuple[LevantViolation, ...]
    assert hints[Gamma]["convention"] == GammaConvention
    assert hints[AnalysisSettings]["observer_discretisation"] == ObserverDiscretisation
    assert {f.name for f in dataclasses.fields(LevantViolation)} == {
        "trial_id", "impact_index", "required_gain"}
