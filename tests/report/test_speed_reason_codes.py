"""Speeds carry reason codes and numbers, the report puts them in words.

The sentences below are the notes the analysis itself wrote before the codes (schema 9),
printed by that version for the same rows: the report must print the same words now, and no
verdict, speed or flag may depend on the words.
"""

from __future__ import annotations

import ast
import json
import typing
from pathlib import Path
from types import SimpleNamespace

import jsonschema
import pytest

from iso15066_report.assessment.verdicts.overall import (overall_result,
                                                         speed_not_determined_blockers)
from iso15066_report.assessment.bounds.recording_coverage import cap_at_unassessed_trials
from iso15066_report.assessment.bounds.regression import mark_extrapolation
from iso15066_report.assessment.bounds.speed_basis import (
    cap_at_failing_trials, cap_at_missing_trials, mark_unsupported, provisional)
from iso15066_report.assessment.record import (SCHEMA_FILE, SPEED_REASON_CODES, SpeedBound,
                                               SpeedReason, SpeedReasonCode)
from iso15066_report.report import speed_reasons
from iso15066_report.report.blocker_words import blocker_words
from iso15066_report.report.speed_reasons import note_words, reasons_words

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"

FAILING = ("trials fail at 500 rpm (worst: skull_500), below the lines' bound of 631 rpm (a "
           "re-impact, the quasi-static force or the pressure can fail below it); at 460 rpm "
           "every trial passes but the one-sample tolerance bound of the highest peaks is 334.1 "
           "N, above 125 N; so it is capped at the tested speed 420 rpm, driven at 411 rpm (the "
           "lowest measured contact speed there) (all trials pass; one-sample tolerance bound "
           "119.8 N <= 125 N), the highest tested speed below them that meets both "
           "(conservative)")
MISSING = ("provisional: r2.mcap, r9.mcap are listed in campaign.toml [trials] but not analysed "
           "(absent or rejected), and might have failed; the speed stands on the trials "
           "present, which give 411 rpm; running the missing trials settles it (their forces may "
           "move the fit)")
UNASSESSED = ("provisional: trials not assessed at 420 rpm (s420_NOT ASSESSED.mcap) might have "
              "failed, at or below the 450 rpm the others give: capped at the tested speed 300 "
              "rpm (all trials pass; one-sample tolerance bound 99.8 N <= 125 N), the highest "
              "tested speed below them where every trial is assessed and passes (conservative)")
EXTRAPOLATED = ("extrapolated above the highest tested speed (500 rpm): confirm by a test at "
                "this speed")
REFUTED = ("Skull and forehead: trials fail at 500 rpm, at or below this speed (the fit takes "
           "first impacts only): not supported by the data, not a speed to test")


def _row(speed: float, verdict: str, force: float = 100.0,
         contact: float | None = None) -> SimpleNamespace:
    return SimpleNamespace(speed_rpm=speed, verdict=verdict, margin=-1.0,
                           trial_id=f"skull_{speed:g}", peak_force=force,
                           source_file=f"s{speed:g}_{verdict}.mcap",
                           fit_speed_rpm=speed if contact is None else contact)


ROWS = [_row(300.0, "PASS", 90.0), _row(300.0, "PASS", 91.0), _row(420.0, "PASS", 110.0, 411.0),
        _row(420.0, "PASS", 111.0), _row(460.0, "PASS", 124.0), _row(460.0, "PASS", 100.0),
        _row(500.0, "FAIL", 140.0)]


def test_a_failing_trial_cap_is_a_code_with_its_numbers_and_the_same_sentence():
    capped = cap_at_failing_trials(SpeedBound("bounded", 631.0), ROWS, 125.0)  # type: ignore[arg-type]
    (reason,) = capped.reasons
    assert reason.code == "failing_trial_cap" and reason.names == ("skull_500",)
    assert (reason.speed_rpm, reason.line_speed_rpm) == (500.0, 631.0)
    # the cap it made: at the tested 420 rpm, driven at 411 rpm; 460 rpm missed the bound
    assert reason.cap is not None and reason.cap.speed_rpm == capped.speed_rpm == 411.0
    assert reason.cap.tested_speed_rpm == 420.0
    assert [s for s, _ in reason.cap.rejected_caps] == [460.0]
    assert note_words(capped) == FAILING


def test_a_missing_trial_above_the_cap_keeps_the_cap_reason_first():
    capped = cap_at_failing_trials(SpeedBound("bounded", 631.0), ROWS, 125.0)  # type: ignore[arg-type]
    missing = cap_at_missing_trials(capped, ROWS[:-1], [("r2.mcap", 420.0), ("r9.mcap", 460.0)],  # type: ignore[arg-type]
                                    125.0)
    # both missing speeds lie above the driven 411 rpm: no second cap, provisional
    assert (missing.speed_rpm, missing.provisional) == (411.0, True)
    assert [r.code for r in missing.reasons] == ["failing_trial_cap", "missing_trials"]
    assert missing.reasons[1].names == ("r2.mcap", "r9.mcap")
    assert note_words(missing) == f"{FAILING}; {MISSING}"


def test_an_unassessed_trial_cap_names_the_trial_and_the_speed_the_others_give():
    rows = ROWS[:4] + [_row(420.0, "NOT ASSESSED")]
    capped = cap_at_unassessed_trials(SpeedBound("bounded", 450.0), rows, 125.0)  # type: ignore[arg-type]
    assert [(r.code, r.speed_rpm, r.line_speed_rpm) for r in capped.reasons] == [
        ("unassessed_trial_cap", 420.0, 450.0)]
    assert capped.speed_rpm == 300.0 and capped.provisional
    assert note_words(capped) == UNASSESSED


def test_an_extrapolated_bound_has_the_code_and_a_refuted_one_drops_it_by_code():
    extrapolated = mark_extrapolation(SpeedBound("bounded", 673.0), 300.0, 500.0)
    assert extrapolated.extrapolated
    assert [(r.code, r.side, r.speed_rpm) for r in extrapolated.reasons] == [
        ("extrapolated", "above", 500.0)]
    assert note_words(extrapolated) == EXTRAPOLATED
    refuted = mark_unsupported(extrapolated, 500.0, "Skull and forehead")
    # the "confirm by a test" reason would contradict the refutation: dropped, by its code
    assert [r.code for r in refuted.reasons] == ["refuted_by_failing_trials"]
    assert refuted.unsupported and note_words(refuted) == REFUTED


def test_no_wording_changes_a_speed_flag_or_verdict(monkeypatch):
    """Every sentence replaced by another: the analysis gives the same bounds, flags and
    campaign result (it never reads the words), only the printed note changes."""
    def run():
        capped = cap_at_failing_trials(SpeedBound("bounded", 631.0), ROWS, 125.0)  # type: ignore[arg-type]
        point = mark_unsupported(mark_extrapolation(SpeedBound("bounded", 673.0), 300.0, 500.0),
                                 500.0, "Skull and forehead")
        region = SimpleNamespace(key="skull_and_forehead", name="Skull and forehead",
                                 verdict="CHARACTERISED", information_only=False,
                                 campaign_kind="characterisation", permissible_speed=capped,
                                 allowed_speed=point, operating_speed_rpm=None)
        actuator = SimpleNamespace(gear_ratio=100.0, lever_arm=0.1)
        return capped, point, overall_result([region], actuator)  # type: ignore[list-item,arg-type]

    before = run()
    before_words = note_words(before[0])
    monkeypatch.setattr(speed_reasons, "WORDS", {code: (lambda r: "reworded")
                                                 for code in speed_reasons.WORDS})
    after = run()
    assert after == before
    assert after[2].point_unsupported and after[2].point_reasons == before[1].reasons
    assert note_words(after[0]) == "reworded" != before_words


def test_analysis_code_never_parses_a_note():
    """No module of the assessment splits, searches or prefixes a note's text."""
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40  # the whole assessment layer is read
    for path in paths:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                owner = node.func.value
                if (node.func.attr in ("split", "startswith", "rstrip") and
                        isinstance(owner, ast.Attribute) and owner.attr.endswith("note")):
                    pytest.fail(f"{path.name}:{node.lineno} reads the text of .{owner.attr}")
            if isinstance(node, ast.Compare) and any(isinstance(op, (ast.In, ast.NotIn))
                                                     for op in node.ops):
                right = node.comparators[0]
                if isinstance(right, ast.Attribute) and right.attr.endswith("note"):
                    pytest.fail(f"{path.name}:{node.lineno} searches the text of .{right.attr}")


def test_a_reason_is_added_once_and_the_speed_not_determined_blocker_carries_the_speed():
    why = SpeedReason("pressure_not_assessed")
    twice = provisional(provisional(SpeedBound("bounded", 3408.0), why), why)
    assert twice.reasons == (why,) and twice.provisional
    few = SpeedBound("insufficient data", None, (SpeedReason(
        "too_few_speeds", distinct_speeds=2, needed_speeds=3),))
    lof = SpeedBound("not determined", None, (SpeedReason(
        "lack_of_fit_failed", alpha=0.1, p_value=0.0123),))
    regions = [SimpleNamespace(name=name, verdict="PASS", campaign_kind="characterisation",
                               permissible_speed=bound)
               for name, bound in (("Neck", few), ("Chest", lof))]
    neck, chest = speed_not_determined_blockers(regions)  # type: ignore[arg-type]
    assert (neck.kind, neck.speed) == ("speed_not_determined", few)
    # the words as schema 9 wrote them into the message
    assert blocker_words(neck) == (
        "maximum permissible speed not determined for Neck: insufficient data (2 distinct "
        "speeds (at least 3 needed for a fit with a band))")
    assert blocker_words(chest) == (
        "maximum permissible speed not determined for Chest: no straight line describes these "
        "data: the line with intercept fails the lack-of-fit test at 0.1 (p = 0.0123), and the "
        "line through the origin, a special case of it, cannot rescue it; so no permissible "
        "speed is given from a line; test at more speeds or model the curvature")


def test_every_code_has_words_and_a_nested_cap_round_trips_through_the_schema():
    # one sentence per code and one published meaning, no code without both
    assert set(typing.get_args(SpeedReasonCode)) == set(speed_reasons.WORDS) == set(
        SPEED_REASON_CODES)
    capped = cap_at_failing_trials(SpeedBound("bounded", 631.0), ROWS, 125.0)  # type: ignore[arg-type]
    data = capped.to_dict()
    assert SpeedBound.from_dict(data) == capped
    schema = json.loads(Path(SCHEMA_FILE).read_text(encoding="utf-8"))
    published = schema["$defs"]["SpeedReason"]["properties"]["code"]["oneOf"]
    assert [c["const"] for c in published] == list(SPEED_REASON_CODES)
    bound_schema = {**schema["$defs"]["SpeedBound"], "$defs": schema["$defs"]}
    jsonschema.Draft202012Validator(bound_schema).validate(data)
    with pytest.raises(ValueError, match="code"):
        SpeedBound.from_dict({**data, "reasons": [{**data["reasons"][0], "code": "capped"}]})
    assert reasons_words(()) == ""  # no reason, no note
