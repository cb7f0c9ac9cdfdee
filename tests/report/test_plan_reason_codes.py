"""The next tests carry codes and numbers (why each point, whether the tested speeds bracket the
crossing, why the confirmation runs where it does, the region's notes, the plan's basis and
criterion); the report puts them in words.

The sentences below are the ones the planner itself wrote into metrics.json before the codes
(schema 10 before this change: ``PlannedPoint.note``, ``RegionPlan.bracket_note``,
``confirmation_basis``, ``note``, ``limit_name``, ``NextTests.basis`` and ``criterion``), for
the same numbers: the report must print the same words now.
"""

from __future__ import annotations

import ast
import dataclasses
import typing
from pathlib import Path

import jsonschema
import pytest

from iso15066_report.assessment.record import (
    BRACKET_REASON_CODES, CONFIRMATION_REASON_CODES, PLAN_NOTE_CODES, POINT_REASON_CODES,
    BracketReason, BracketReasonCode, ConfirmationReason, ConfirmationReasonCode, NextTests,
    PlanNote, PlanNoteCode, PlannedPoint, PointReason, PointReasonCode, PriorSource, RegionPlan,
    json_schema)
from iso15066_report.core.standard import speed_axis
from iso15066_report.report import plan_words
from iso15066_report.report.plan_view import confirmation_text, plan_table
from iso15066_report.report.plan_words import (basis_words, bracket_words,
                                               confirmation_basis_words, criterion_words,
                                               notes_words, point_words)
from iso15066_report.report.tables import plan_csv
from iso15066_report.report.view import plain

PACKAGE = Path(__file__).resolve().parents[2] / "iso15066_report"


def _plan(**changes) -> RegionPlan:
    """A chest plan as the planner makes one: limit 280 N less U = 5 N, bound 2970 rpm."""
    base = RegionPlan(
        key="chest", name="Chest", status="planned", limit=280.0, limit_basis="transient",
        n_trials=15, tested_speeds_rpm=(2000.0, 3000.0), point_speed_rpm=3576.2,
        bound_speed_rpm=2970.4, bracketed=True, bracket_reasons=(BracketReason("bracketed"),),
        expected_bound_speed_rpm=3441.0, window_rpm=(2700.0, 4450.0),
        confirmation_speed_rpm=2950.0,
        confirmation_reason=ConfirmationReason("bound_rounded_down"), force_uncertainty=5.0,
        confirmation_pass_probability=0.996, points=(
            PlannedPoint(2950.0, 3, "confirmation", 227.6, PointReason("confirmation")),))
    return dataclasses.replace(base, **changes)


def _next(**changes) -> NextTests:
    base = NextTests(budget=6, repetitions=3, confirmation_repetitions=3, basis="tolerance",
                     alpha=0.1, coverage=0.95, confidence=0.9, criterion="c_optimal",
                     window=(0.75, 1.25), candidates=11, regions=(_plan(),),
                     simulate_command="iso15066-report simulate next")
    return dataclasses.replace(base, **changes)


def test_each_point_code_against_the_note_the_planner_wrote() -> None:
    plan = _plan()
    words = [point_words(PlannedPoint(3000.0, 3, "bracket", None, reason), plan)
             for reason in (
                 PointReason("prior_estimate", fraction=1.3, speed_rpm=5757.8),
                 PointReason("below_bound_speed", speed_rpm=2970.4),
                 PointReason("above_point_estimate", speed_rpm=3576.2),
                 PointReason("design"), PointReason("confirmation"),
                 PointReason("narrows_cap", speed_rpm=420.0, failing_rpm=500.0),
                 PointReason("not_analysed", trials=("a_r2.mcap", "a_r3.mcap")),
                 PointReason("too_few_repetitions", needed=3), PointReason("small_margin"))]
    assert words == [
        "1.3 x the prior estimate 5758 rpm", "below the bound speed 2970 rpm",
        "above the point estimate 3576 rpm", "shrinks the bound at the limit",
        # the region's limit less U, in N as :g prints them
        "each trial at or below 275 N (limit 280 N less U = 5 N)",
        "between 420 rpm (every trial passes) and 500 rpm (trials fail): narrows the cap",
        "listed in campaign.toml [trials] but not analysed: a_r2.mcap, a_r3.mcap",
        "to reach 3 repetitions at the operating speed",
        "small margin: more repetitions narrow the tolerance bound"]
    # a guard band of 2.5 % of 130 N: the numbers as the planner computed them (limit - U)
    odd = _plan(limit=130.0, force_uncertainty=130.0 - 130.0 / 1.025)
    assert point_words(odd.points[0], odd) == (
        f"each trial at or below {130.0 / 1.025:g} N (limit 130 N less U = "
        f"{130.0 - 130.0 / 1.025:g} N)")
    # on a contact-speed campaign every speed is in mm/s
    with speed_axis.using(speed_axis.CONTACT_SPEED_MM_S):
        assert point_words(PlannedPoint(170.0, 3, "bracket", None, PointReason(
            "prior_estimate", fraction=0.7, speed_rpm=238.64)), plan) == (
            "0.7 x the prior estimate 239 mm/s")


def test_each_bracket_code_and_its_prior_source() -> None:
    def said(*reasons: BracketReason) -> str:
        return bracket_words(_plan(bracket_reasons=reasons))

    assert said(BracketReason("bracketed")) == "the tested speeds bracket the crossing"
    # the two missing sides joined as the planner joined them
    assert said(BracketReason("none_at_or_below_bound", speed_rpm=2970.4),
                BracketReason("none_at_or_above_point", speed_rpm=3576.2)) == (
        "no tested speed at or below the bound speed (2970 rpm); no tested speed at or above "
        "the point estimate (3576 rpm)")
    assert said(BracketReason("capped", speed_rpm=420.0, failing_rpm=500.0)) == (
        "bracketed by tested speeds 420 rpm (every trial passes) and 500 rpm (trials fail)")
    assert said(BracketReason("validation")) == "validated at the operating speed: no speed sweep"
    sources = {
        "origin_line": "the line through the origin of the data so far",
        "highest_tested": "the highest tested speed (no actuator: no energy model)",
        "reduced_speed": "ISO 10218-1's reduced speed 250 mm/s (no actuator: no energy model)",
        "energy_model": "the energy model (Eq. 1-3, the lower of J_d and J_hat)"}
    assert set(sources) == set(typing.get_args(PriorSource)) == set(plan_words.PRIOR_WORDS)
    for prior, source in sources.items():
        speed = 250.0 if prior == "reduced_speed" else 704.4
        shown = "250 rpm" if prior == "reduced_speed" else "704 rpm"
        assert said(BracketReason("no_rising_fit", speed_rpm=speed, prior=prior)) == (
            f"no fit with a rising force yet: a starting design around {shown} ({source})")
        assert said(BracketReason("no_speed_at_limit", speed_rpm=speed, prior=prior)) == (
            f"the fit gives no speed at the limit: a starting design around {shown} ({source})")


def test_each_confirmation_and_note_code_in_the_printed_lines() -> None:
    done = _plan(confirmation_speed_rpm=2450.0, points=(),
                 confirmation_reason=ConfirmationReason("operating_speed", done=3))
    assert confirmation_basis_words(done) == (
        "the application's operating speed; done: 3 trials at 2450 rpm, all PASS")
    # (the report's numbers keep their unit with a no-break space; plain() prints a space)
    assert plain(confirmation_text(done)) == (
        "2450 rpm (the application's operating speed; done: 3 trials at 2450 rpm, all PASS)")
    assert plain(confirmation_text(_plan())) == (
        "2950 rpm (today's bound speed, rounded down): each of 3 trials at or below 275.0 N "
        "(transient force limit 280 N less U = 5.0 N); today's fit predicts all pass with "
        "probability 100 %")
    # no confirmation speed: the notes stand in for it, else the reason's words
    starting = _plan(points=(), confirmation_speed_rpm=None,
                     confirmation_reason=ConfirmationReason("after_a_fit"),
                     notes=(PlanNote("plan_again"),))
    assert confirmation_text(starting) == (
        "run these, then plan again: the design and the confirmation need a fit")
    assert confirmation_text(dataclasses.replace(starting, notes=())) == "after a fit: plan again"
    notes = [
        (PlanNote("operating_above_bound", speed_rpm=3200.0, bound_rpm=2970.4),
         "the operating speed 3200 rpm is above today's bound speed 2970 rpm: the confirmation "
         "is not expected to pass"),
        (PlanNote("bound_at_zero"), "no speed to confirm: the bound is at zero speed"),
        (PlanNote("capped", speed_rpm=420.0, failing_rpm=500.0, point_rpm=631.2),
         "the permissible speed is capped at 420 rpm by trials failing at 500 rpm, below the "
         "first-impact fit's crossing (631 rpm): tests above 500 rpm cannot raise it; to go "
         "higher, remove what fails there (see the region's trial table, e.g. re-impacts), then "
         "test again"),
        (PlanNote("missing_first", speed_rpm=298.5, count=2),
         "run the listed trials not analysed first (2): until then the permissible speed is "
         "provisional, capped below them; the rest of the plan stands on the analysed trials' "
         "298 rpm and holds only if they pass"),
        (PlanNote("missing_first", count=1, status="not determined"),
         "run the listed trials not analysed first (1): until then the permissible speed is "
         "provisional, capped below them; the rest of the plan stands on the analysed trials' "
         "not determined and holds only if they pass"),
        (PlanNote("too_few_repetitions", needed=3),
         "to reach 3 repetitions at the operating speed"),
        (PlanNote("small_margin"), "small margin: more repetitions narrow the tolerance bound"),
        (PlanNote("validated_with_margin"),
         "nothing to add: every repetition passes with margin")]
    for note, words in notes:
        assert notes_words(_plan(notes=(note,))) == words
    # the cap's point between the passing and the failing speed is named when it is planned
    capped = PlanNote("capped", speed_rpm=420.0, failing_rpm=500.0, point_rpm=631.2,
                      middle_rpm=460.0)
    assert notes_words(_plan(notes=(capped,))).endswith(
        "then test again; the bound after the plan (460 rpm) holds only if every trial at "
        "460 rpm passes")
    # several notes in the planner's order (missing trials first, the cap last), with "; "
    both = _plan(notes=(notes[3][0], notes[0][0], capped))
    assert notes_words(both) == "; ".join([notes[3][1], notes[0][1], notes_words(
        _plan(notes=(capped,)))])
    table = plan_table(_next(regions=(both,)))
    assert f"Chest: {notes_words(both)}" in table.splitlines()


def test_the_basis_and_criterion_words_and_the_csv_note() -> None:
    plan = _next()
    assert basis_words(plan) == "one-sided tolerance bound: 95 % of contacts at 90 % confidence"
    assert basis_words(_next(basis="prediction", alpha=0.05)) == (
        "upper end of the two-sided 95 % prediction band (one-sided 97.5 %)")
    assert criterion_words(plan) == (
        "design trials maximise the speed at which the one-sided tolerance bound: 95 % of "
        "contacts at 90 % confidence reaches the limit, predicted with today's fit "
        "(coefficients and residual spread) and the planned speeds' leverage and degrees of "
        "freedom, the lower over the intercept and through-origin models; equivalently they "
        "minimise the variance of the inverse prediction at the crossing (c-optimal design). "
        "Candidates: 11 speeds from 0.75 to 1.25 x the point estimate; greedy choice, then "
        "exchange")
    assert plan_table(plan).splitlines()[0] == (
        "Next tests (basis: one-sided tolerance bound: 95 % of contacts at 90 % confidence; "
        "design budget 6 trials per region, 3 per point)")
    # plan.csv's last column is the point's words
    assert plan_csv(plan).splitlines()[1].endswith(
        ",each trial at or below 275 N (limit 280 N less U = 5 N)")


def test_every_code_has_words_and_a_published_meaning_and_round_trips(sample_analysis) -> None:
    assert set(typing.get_args(PointReasonCode)) == set(POINT_REASON_CODES) == (
        set(plan_words.POINT_WORDS) | {"confirmation"})
    assert set(typing.get_args(BracketReasonCode)) == set(BRACKET_REASON_CODES) == set(
        plan_words.BRACKET_WORDS)
    assert set(typing.get_args(ConfirmationReasonCode)) == set(CONFIRMATION_REASON_CODES) == set(
        plan_words.CONFIRMATION_WORDS)
    assert set(typing.get_args(PlanNoteCode)) == set(PLAN_NOTE_CODES) == set(
        plan_words.NOTE_WORDS)
    schema = json_schema()
    for record, codes in (("PointReason", POINT_REASON_CODES),
                          ("BracketReason", BRACKET_REASON_CODES),
                          ("ConfirmationReason", CONFIRMATION_REASON_CODES),
                          ("PlanNote", PLAN_NOTE_CODES)):
        published = schema["$defs"][record]["properties"]["code"]["oneOf"]
        assert [c["const"] for c in published] == list(codes)
        assert all(c["description"] for c in published)
    plan = sample_analysis.plan
    data = plan.to_dict()
    assert NextTests.from_dict(data) == plan
    jsonschema.Draft202012Validator({**schema["$defs"]["NextTests"],
                                     "$defs": schema["$defs"]}).validate(data)
    # the sample's chest: bracketed, confirmation at the operating speed done (3 PASS)
    chest = next(r for r in plan.regions if r.key == "chest")
    assert [r.code for r in chest.bracket_reasons] == ["bracketed"]
    assert chest.confirmation_reason == ConfirmationReason("operating_speed", done=3)
    with pytest.raises(ValueError, match="code"):
        NextTests.from_dict({**data, "regions": [
            {**data["regions"][0], "notes": [{"code": "see the table"}]}]})


#: The str fields of the plan's records that hold a name, a path or a command, never a
#: sentence of the planner (the codes are Literals, checked above).
NAMES = {("RegionPlan", "key"), ("RegionPlan", "name"), ("RegionPlan", "actuator"),
         ("NextTests", "simulate_command"), ("NextTests", "twin_file"),
         ("PointReason", "trials")}


def test_no_plan_record_holds_a_sentence_and_no_planner_module_words_one() -> None:
    for record in (PlannedPoint, RegionPlan, NextTests, PointReason, BracketReason,
                   ConfirmationReason, PlanNote):
        hints = typing.get_type_hints(record)
        for field in dataclasses.fields(record):
            kind = hints[field.name]
            if str in (kind, *typing.get_args(kind)) or kind == tuple[str, ...]:
                assert (record.__name__, field.name) in NAMES, (
                    f"{record.__name__}.{field.name} holds text")
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40
    for path in paths:
        tree = ast.parse(path.read_text(encoding="utf-8"))
        text = "\n".join(_strings(tree))
        for words in ("x the prior estimate", "shrinks the bound at the limit",
                      "no tested speed at or", "narrows the cap", "(every trial passes) and",
                      "but not analysed: ", "more repetitions narrow", "then plan again:",
                      "is above today's bound speed", "no speed to confirm", "cannot raise it;",
                      "run the listed trials not analysed first", "nothing to add:",
                      "bound speed, rounded down", "all PASS", "prediction band (one-sided",
                      "greedy choice, then exchange", "a starting design around",
                      "less U = "):
            assert words not in text, f"{path.name} builds a sentence of the report: {words!r}"
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr in (
                    "bracket_note", "confirmation_basis", "limit_name"):
                pytest.fail(f"{path.name}:{node.lineno} uses the removed .{node.attr}")


def _strings(tree: ast.AST) -> list[str]:
    """The string constants of a module's code, its docstrings left out (they may say what a
    code means) and so are the published meanings of the codes (``..._CODES`` tables)."""
    skip: set[int] = set()
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)):
            skip.add(id(body[0].value))
        if isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(isinstance(t, ast.Name) and t.id.endswith("_CODES") for t in targets):
                skip.update(id(n) for n in ast.walk(node))
    return [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
            and isinstance(n.value, str) and id(n) not in skip]
