"""A limit check, a trial without an impact and a rest on the pad carry codes and numbers
(:class:`~iso15066_report.assessment.record.CheckReason`, ``TrialResult.reason``,
``ImpactResult.rest_window``, ``RestSegment.window``); the report puts them in words
(report/check_words.py).

The sentences below are the ones the analysis itself wrote into metrics.json before the codes
(schema 10 before this change: ``Check.note``, ``TrialResult.note``, ``ImpactResult.kind_note``,
``RestSegment.note`` and a ``trial_not_assessed`` blocker's ``details``), printed by main at
a14e64e for the same inputs: the report must print the same words now.
"""

from __future__ import annotations

import ast
import collections
import dataclasses
import json
import typing
from pathlib import Path
from types import SimpleNamespace as NS

import jsonschema
import pytest

from iso15066_report.assessment.bounds import recording_coverage
from iso15066_report.assessment.impacts import limit_checks
from iso15066_report.assessment.impacts.limit_checks import GUARDED
from iso15066_report.assessment.record import (
    CHECK_REASON_CODES, SCHEMA_FILE, Check, CheckReason, CheckReasonCode, ImpactResult,
    PlausibilityFlag, RestSegment, TrialResult)
from iso15066_report.assessment.trials.trial_analysis import analyze_trial
from iso15066_report.assessment.verdicts import plausibility_verdicts
from iso15066_report.assessment.verdicts.lab_rules import correction_reasons
from iso15066_report.core.standard.iso import body_region
from iso15066_report.report import check_words as cw
from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.trial_warnings import trial_warnings
from iso15066_report.report.check_words import (check_words, impact_kind_words, reason_words,
                                                rest_segment_words, trial_words)

from synthetic_trial import make_trial  # noqa: E402

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"
HEAD = ("judged at the quasi-static limit: ISO/TS 15066 does not permit transient contact with "
        "this region ([analysis] head_transient_limit)")
NO_PRESSURE = ("no pressure input (a pressure map beside the trial, [trials] peak_pressure or "
               "contact_area): pressure not assessed")
NOT_PROVEN_5 = ("not proven: the value plus its expanded uncertainty U = 5 N exceeds the limit "
                "(guarded acceptance)")
NO_IMPACT = "no impact detected: the force never stays above 1.52 N for 10 ms"
REST = ("the measured torque does not fall below half its peak within 0.50 s of onset: a "
        "quasi-static rest on the pad, not a transient impact")


#: A flat top of 4 samples at 300 N from 1.2846 s, and a 2.5 N tare offset (1 N allowed)
#: before a 20 N peak: two flags with their figures.
CLIPPED = PlausibilityFlag("saturated", 4.0, 3.0, time=1.2846, force=300.0)
TARE = PlausibilityFlag("tare_offset", 2.5, 1.0, force=20.0)


def test_the_sample_words_its_checks_as_main_wrote_them(sample_analysis) -> None:
    """Every check of the sample (trials and impacts, force and pressure): the same sentence,
    as often, as main wrote into ``note``; a pressure check names its trial's own map."""
    words = collections.Counter()
    for t in sample_analysis.trials:
        checks = [t.transient, t.quasi_static, *t.pressures]
        for i in t.impacts:
            checks += [i.transient, i.quasi_static, *i.pressures]
            assert i.kind == "transient" and i.rest_window is None and impact_kind_words(i) == ""
        for c in checks:
            text = check_words(c)
            if text.startswith("pressure map "):
                assert t.pressure_map is not None
                assert text == f"pressure map {t.pressure_map.file} (peak over 1 cm^2)"
                text = "pressure map FILE (peak over 1 cm^2)"
            words[text] += 1
        assert t.reason is None and trial_words(t) == ""
    assert words == {"contact ended within 0.5 s of onset": 95, "": 88,
                     "pressure map FILE (peak over 1 cm^2)": 43, "no contact beyond 0.5 s": 29,
                     HEAD: 27, NOT_PROVEN_5: 8}
    assert sample_analysis.observers.rest_segments == ()


def test_each_force_code_words_the_numbers_the_check_was_made_with() -> None:
    # guarded acceptance: 210 N, U = 15 N, limit 220 N: 210 + 15 > 220 >= 210 - 15
    unproven = limit_checks.force_check("transient force", 210.0, 220.0, uncertainty=15.0,
                                        rule=GUARDED)
    assert unproven.decision == "not proven" and unproven.reasons == (
        CheckReason("not_proven", uncertainty=15.0, unit="N"),)
    assert check_words(unproven) == ("not proven: the value plus its expanded uncertainty U = "
                                     "15 N exceeds the limit (guarded acceptance)")
    # U = 5 % of 272 N = 13.6 N (main's guarded_pct case), and a pressure's U in Pa
    pct = limit_checks.force_check("transient force", 272.0, 280.0, uncertainty=272.0 * 0.05,
                                   rule=GUARDED)
    assert check_words(pct) == ("not proven: the value plus its expanded uncertainty U = 13.6 N "
                                "exceeds the limit (guarded acceptance)")
    pa = limit_checks.force_check("transient pressure", 2.35e6, 2.4e6, "Pa", uncertainty=1.0e5,
                                  rule=GUARDED)
    assert check_words(pa) == ("not proven: the value plus its expanded uncertainty U = 1e+05 "
                               "Pa exceeds the limit (guarded acceptance)")
    # a conforming value gets no reason; simple acceptance never "not proven"
    assert limit_checks.force_check("transient force", 200.0, 220.0, uncertainty=15.0,
                                    rule=GUARDED).reasons == ()
    assert limit_checks.force_check("transient force", 210.0, 220.0, uncertainty=15.0).reasons \
        == ()
    # the energy-model correction: chest K = 25 N/mm, device 30 N/mm, 250 N measured
    factor = (25.0 / 30.0) ** 0.5
    corrected = correction_reasons(250.0, factor)
    assert corrected == (CheckReason("energy_model_correction", measured=250.0, factor=factor),)
    assert reason_words(corrected[0]) == ("energy-model correction: 228.2 N = 250.0 N measured "
                                          "x sqrt(K / k_device) = x 0.9129")
    assert correction_reasons(250.0, 1.0) == ()
    # the head rule, alone and after a correction (skull K = 150 N/mm, device 200 N/mm): a
    # correction or the head rule stands instead of "not proven"
    skull = body_region("skull_and_forehead")
    judged, head = limit_checks.judged_area(skull, skull.areas[0])
    assert [r.code for r in head] == ["head_quasi_static_limit"] and check_words(
        limit_checks.force_check("transient force", 100.0, 130.0, reasons=head)) == HEAD
    both = limit_checks.force_check("transient force", 170.0 * 0.75 ** 0.5, 130.0,
                                    reasons=correction_reasons(170.0, 0.75 ** 0.5) + head,
                                    uncertainty=15.0, rule=GUARDED)
    assert both.verdict == "FAIL" and check_words(both) == (
        "energy-model correction: 147.2 N = 170.0 N measured x sqrt(K / k_device) = x 0.8660; "
        + HEAD)
    assert limit_checks.judged_area(skull, skull.areas[0], "transient")[1] == ()
    # a trial row without impacts (never reached by the pipeline)
    assert check_words(limit_checks.worst_check([], "transient force", 220.0, "N")) == "no impact"


def test_each_pressure_code_words_the_source_and_the_contact() -> None:
    sternum = body_region("chest").area(8)
    source = (CheckReason("pressure_map", file="chest_04550rpm_r1.pressure.csv"),)
    transient, quasi = limit_checks.pressure_checks(sternum, 2.0e6, None, source=source)
    assert check_words(transient) == "pressure map chest_04550rpm_r1.pressure.csv (peak over 1 cm^2)"
    assert quasi.verdict == "PASS" and quasi.value is None
    assert check_words(quasi) == "no contact beyond 0.5 s"  # the force check's words differ:
    assert reason_words(CheckReason("contact_ended")) == "contact ended within 0.5 s of onset"
    for code, words in (("measured_peak_pressure", "[trials] peak_pressure"),
                        ("force_over_contact_area", "force / contact area")):
        both = limit_checks.pressure_checks(sternum, 2.0e6, 1.0e6, source=(CheckReason(code),))
        assert [check_words(c) for c in both] == [words, words]
    # without a pressure input both are NOT ASSESSED; a record ending in contact the
    # quasi-static one (the force check's reason, 0.095 s after the onset)
    assert [check_words(c) for c in limit_checks.pressure_checks(sternum, None, None)] == [
        NO_PRESSURE, NO_PRESSURE]
    ends = (CheckReason("record_ends_in_contact", duration=0.095),)
    cut = limit_checks.pressure_checks(sternum, 2.0e6, None, source=source,
                                       quasi_static_reasons=ends, quasi_static_measured=False)
    assert cut[1].verdict == "NOT ASSESSED" and check_words(cut[1]) == (
        "the force record ends in contact 0.095 s after onset: the force after 0.5 s is not "
        "measured")


def test_a_trial_without_an_impact_carries_the_threshold_and_its_blocker_words_it() -> None:
    """main's words for this trial (abdomen, 0 N, noise 0.5 N: threshold 1.52 N, 10 ms): the
    trial's reason, its two force checks and its warning; the blocker names it with them."""
    row = analyze_trial(make_trial("abdomen", 3000.0, 1, 0.0, noise=0.5)).result
    assert row.impacts == () and row.verdict == "NOT ASSESSED"
    assert row.reason is not None and row.reason.code == "no_impact_detected"
    assert row.reason.threshold == pytest.approx(1.52, abs=0.005)
    assert row.reason.min_duration == 0.01
    assert trial_words(row) == NO_IMPACT
    assert check_words(row.transient) == check_words(row.quasi_static) == NO_IMPACT
    assert NO_IMPACT in trial_warnings(row) and NO_IMPACT not in row.warnings
    unmade = dataclasses.replace(row, source_file="b.mcap", reason=None)
    blocker, = recording_coverage.not_assessed_blockers([row, unmade])
    assert blocker.trial_reasons == (row.reason, None) and blocker.details == ()
    assert blocker_words(blocker) == (
        f"trials not assessed: {row.source_file} ({NO_IMPACT}); b.mcap (a check could not be "
        "made); a trial that demonstrates nothing might have failed, as a missing one might, "
        "so the campaign cannot pass")


def test_a_record_ending_in_contact_and_a_flag_word_the_duration_and_the_flags() -> None:
    """main's words for the abdomen trial cut 0.75 s after its first onset: the second
    impact's quasi-static check (0.095 s into it); the force_record_short flag unmakes the
    first impact's passing quasi-static check, its transient check stays PASS."""
    full = make_trial("abdomen", 3000.0, 1, 180.0, noise=0.0, starts=(1.0, 1.65))
    keep = full.force_t < 1.75
    row = analyze_trial(full.replace(force_t=full.force_t[keep], force=full.force[keep])).result
    first, second = row.impacts
    assert check_words(second.quasi_static) == (
        "the force record ends in contact 0.095 s after onset: the force after 0.5 s is not "
        "measured")
    assert first.transient.verdict == "PASS" and first.transient.reasons == ()
    short, = row.flags
    assert first.quasi_static.reasons == (CheckReason("implausible_measurement", flags=(short,)),)
    assert check_words(first.quasi_static) == f"implausible measurement: {cw.flag_words(short)}"
    # two flags on a passing check: each flag's words, in order, after one prefix
    flagged = plausibility_verdicts.apply_flags(row, [CLIPPED, TARE])
    assert check_words(flagged.impacts[0].transient) == (
        "implausible measurement: saturated force: 4 consecutive samples at the maximum 300 N "
        "from t = 1.2846 s (device clock), a flat top; the true peak may be higher (at most 2 "
        "equal samples at the maximum are accepted); tare offset: the force before contact "
        "(median over 200 ms before onset) is 2.5 N, more than 1 N from zero (5% of the peak "
        "20 N, at least 1 N): zero the device before the test")


def test_a_rest_on_the_pad_carries_its_window() -> None:
    segment = RestSegment("held", 1, 1.5, 2.0, 80.0, 0.5)
    assert rest_segment_words(segment) == REST
    impact = NS(kind="rest", rest_window=0.5)
    assert impact_kind_words(impact) == REST  # type: ignore[arg-type]
    assert impact_kind_words(NS(kind="transient", rest_window=None)) == ""  # type: ignore[arg-type]


def test_every_code_has_words_and_a_published_meaning_and_round_trips(sample_analysis) -> None:
    assert set(typing.get_args(CheckReasonCode)) == set(cw.WORDS) == set(CHECK_REASON_CODES)
    schema = json.loads(Path(SCHEMA_FILE).read_text(encoding="utf-8"))
    published = schema["$defs"]["CheckReason"]["properties"]["code"]["oneOf"]
    assert [c["const"] for c in published] == list(CHECK_REASON_CODES)
    trial = sample_analysis.trials[0]
    data = trial.to_dict()
    assert TrialResult.from_dict(data) == trial
    jsonschema.Draft202012Validator({**schema["$defs"]["TrialResult"],
                                     "$defs": schema["$defs"]}).validate(data)
    flagged = Check("transient force", "NOT ASSESSED", None, 220.0, "N", None, None,
                    (CheckReason("implausible_measurement", flags=(CLIPPED,)),))
    assert Check.from_dict(flagged.to_dict()) == flagged
    with pytest.raises(ValueError, match="code"):
        Check.from_dict({**flagged.to_dict(), "reasons": [{"code": "no contact"}]})
    for record, gone in ((Check, "note"), (TrialResult, "note"), (ImpactResult, "kind_note"),
                         (RestSegment, "note")):
        assert gone not in {f.name for f in dataclasses.fields(record)}, record.__name__


def test_no_assessment_module_words_a_check_or_passes_a_note() -> None:
    """The analysis never builds these sentences (the words live in the report), and no
    check, trial, impact or rest segment is given a note any more."""
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40
    builders = {"Check", "force_check", "not_assessed_check", "pressure_checks", "TrialResult",
                "ImpactResult", "RestSegment", "ImpactBasis", "no_impact_checks"}
    for path in paths:
        text = path.read_text(encoding="utf-8")
        for words in ("contact ended within 0.5 s", "no contact beyond 0.5 s", "not proven: the "
                      "value plus", "energy-model correction: ", "judged at the quasi-static "
                      "limit: ", "contact_area): pressure not assessed", "s after onset: the force "
                      "after 0.5 s is not measured", "s of onset: a quasi-static rest", "implausible measurement: "
                      "{"):
            assert words not in text, f"{path.name} builds a sentence of the report: {words!r}"
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.Call):
                name = getattr(node.func, "attr", getattr(node.func, "id", ""))
                used = {k.arg for k in node.keywords}
                assert not (name in builders and "note" in used), f"{path.name}:{node.lineno}"
    for path in sorted(PACKAGE.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ({node.attr} if isinstance(node, ast.Attribute) else
                     {k.arg for k in node.keywords} if isinstance(node, ast.Call) else set())
            assert not names & {"kind_note", "head_note", "quasi_static_note"}, (
                f"{path.name}:{node.lineno}")
    # the no-impact warning the report lists is the report's words of the same reason
    reason = CheckReason("no_impact_detected", threshold=0.613, min_duration=0.025)
    assert reason_words(reason) == (
        "no impact detected: the force never stays above 0.613 N for 25 ms")
