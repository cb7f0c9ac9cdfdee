"""A listed trial that was not analysed (absent or rejected) might have failed: its region's
permissible speed is capped below it and provisional in every output, and a speed printed
beside INCOMPLETE is never worded as an established one.

The reproduction is the sample campaign with ``skull_and_forehead_00400rpm_r2.mcap`` deleted.
By hand, from the sample's speeds (README "sample_logs"): the skull is tested at 300, 400 and
500 rpm, three trials each; at 500 rpm the re-impacts fail (126 N + U = 5 N above the 130 N
quasi-static limit), so with every trial present the permissible speed is capped at 400 rpm,
the highest tested speed where every trial passes and the one-sample tolerance bound of the
three highest peaks (115.2 N) is at or under 125 N (issue 22). With one 400 rpm trial missing,
the two left there give no such bound (k = 13.1 for n = 2: 140.6 N), so the analysed trials
alone give 300 rpm, below the missing trial: the speed stays 300 rpm, provisional. Running the
missing trial may settle 400 rpm. The sample states head contact is prevented by design, so the
skull is for information (issue 22 point 4): the campaign's maximum is the chest's 2450 rpm,
provisional because the campaign is INCOMPLETE.
"""

from __future__ import annotations

import contextlib
import csv
import html as html_lib
import io
import json
import re
import shutil
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest


from campaign_subset import subset_campaign  # noqa: E402

from iso15066_report.assessment.verdicts.operating import operating_verdict  # noqa: E402
from iso15066_report.report.verdict_reasons import verdict_words  # noqa: E402
from iso15066_report.assessment.bounds.provisional import data_concerns, label_maximum  # noqa: E402
from iso15066_report.assessment.bounds.speed_basis import cap_at_missing_trials  # noqa: E402
from iso15066_report.cli import main  # noqa: E402
from iso15066_report.assessment.record import OverallResult, SpeedBound, SpeedReason  # noqa: E402
from iso15066_report.report.speed_reasons import (note_words, provisional_words,  # noqa: E402
                                                  reason_words)
from iso15066_report.assessment.record import Blocker  # noqa: E402
from iso15066_report.report.blocker_words import blocker_words  # noqa: E402
from iso15066_report.assessment.record import PointReason  # noqa: E402
from iso15066_report.report.plan_words import point_reason_words  # noqa: E402


def _note(bound: dict) -> str:
    """The note the report prints for a permissible speed of metrics.json."""
    return note_words(SpeedBound.from_dict(bound))

REPO = Path(__file__).resolve().parents[2]
SAMPLE = REPO / "sample_logs"
GOLDEN = REPO / "tests" / "golden"
GONE = "skull_and_forehead_00400rpm_r2.mcap"


def _run(folder: Path, out: Path) -> dict[str, Any]:
    stdout, stderr = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
        code = main(["analyze", str(folder), "-o", str(out), "--jobs", "2", "--format", "html"])
    def words(name: str) -> str:
        html = (out / name).read_text(encoding="utf-8")
        text = html_lib.unescape(re.sub(r"<[^>]+>", " ", re.sub(r"<svg\b.*?</svg>", " ", html,
                                                                   flags=re.DOTALL)))
        return " ".join(text.replace("\u00a0", " ").split())

    return {"code": code, "stdout": stdout.getvalue(), "out": out,
            # the engineering report (title page, summary, region pages) and the certificate
            "text": words("engineering.html"), "certificate": words("report.html"),
            "metrics": json.loads((out / "metrics.json").read_text(encoding="utf-8")),
            "regions_csv": list(csv.DictReader(io.StringIO(
                (out / "regions.csv").read_text(encoding="utf-8"))))}


@pytest.fixture(scope="module")
def missing(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The brief's reproduction: the sample campaign without one skull trial at 400 rpm."""
    root = tmp_path_factory.mktemp("missing")
    folder = root / "campaign"
    shutil.copytree(SAMPLE, folder)
    (folder / GONE).unlink()
    return _run(folder, root / "out")


def _region(metrics: dict[str, Any], key: str) -> dict[str, Any]:
    return next(r for r in metrics["regions"] if r["key"] == key)


# --------------------------------------------------------------------------- the reproduction


def test_skull_speed_is_capped_below_the_missing_trial_at_300_rpm(missing):
    m = missing["metrics"]
    skull = [t for t in m["trials"] if t["body_region"] == "skull_and_forehead"]
    # The premises of the hand computation: every 300 and 400 rpm trial present passes, the
    # 500 rpm ones fail; 8 trials analysed, the ninth is the missing one.
    assert len(skull) == 8
    assert all(t["verdict"] == "PASS" for t in skull if t["speed_rpm"] in (300.0, 400.0))
    assert any(t["verdict"] == "FAIL" for t in skull if t["speed_rpm"] == 500.0)
    region = _region(m, "skull_and_forehead")
    bound = region["permissible_speed"]
    # capped at the tested 300 rpm, at the speed really driven there: the lowest encoder contact
    # speed of its trials (issue 22 point 5: never above what the encoder measured)
    driven = min(min(t["contact_speed_rpm"], 300.0) for t in skull if t["speed_rpm"] == 300.0)
    assert 0.97 * 300.0 < driven <= 300.0
    assert (bound["status"], bound["speed_rpm"], bound["provisional"]) == ("bounded", driven, True)
    assert bound["tested_speed_rpm"] == 300.0
    assert region["unanalysed_trials"] == [[GONE, 400.0]]
    # what the analysed trials alone give: two trials at 400 rpm have a one-sample bound of
    # 140.6 N > 125 N, so the tested-speed cap is 300 rpm (issue 22 point 1)
    assert region["speed_without_unanalysed"]["speed_rpm"] == driven
    assert region["speed_without_unanalysed"]["rejected_caps"][0][0] == 400.0
    assert region["speed_without_unanalysed"]["rejected_caps"][0][1] > 125.0
    assert not region["speed_without_unanalysed"]["provisional"]
    note = _note(bound)
    assert GONE in note and "running the missing trials settles it" in note
    assert "capped at the tested speed 300 rpm, driven at 298 rpm (the lowest measured contact speed there) (all trials pass" in note
    # the codes: the highest-peak line fails lack of fit, so the speed is the 300 rpm cap; the
    # missing 400 rpm trial lies above it (no second cap), named with the speed it leaves
    codes = [r["code"] for r in bound["reasons"]]
    assert codes == ["highest_peak_lack_of_fit_cap", "missing_trials"]
    assert bound["reasons"][0]["cap"]["tested_speed_rpm"] == 300.0
    assert bound["reasons"][1]["names"] == [GONE]
    assert bound["reasons"][1]["line_speed_rpm"] == driven


def test_campaign_stays_incomplete_exit_2_and_its_maximum_is_provisional(missing):
    m = missing["metrics"]
    assert missing["code"] == 2  # a listed trial is missing: as before the change
    overall = m["overall"]
    assert overall["verdict"] == "INCOMPLETE"
    # min over the regions that count: the skull is for information (its 300 rpm does not set
    # the maximum); the chest's 2450 rpm lies below abdomen ~5223, pelvis ~4753
    assert overall["motor_speed_rpm"] == 2450.0
    assert overall["limiting_region"] == "chest"
    assert overall["provisional"] and "INCOMPLETE" in provisional_words(
        OverallResult.from_dict(overall))
    assert "campaign_incomplete" in [r["code"] for r in overall["provisional_reasons"]]
    kinds = sorted(b["kind"] for b in overall["blockers"])
    # the missing trial's pressure map, left without its trial, is an unread look-alike
    # (issue 27 point 6); nothing else keeps the campaign from a PASS
    assert kinds == ["missing_trial", "unread_look_alike"]
    look = next(blocker_words(Blocker.from_dict(b)) for b in overall["blockers"]
                if b["kind"] == "unread_look_alike")
    assert GONE.replace(".mcap", ".pressure.csv") in look
    # The skull is characterisation only: never PASS, never FAIL on the operating speed.
    skull = _region(m, "skull_and_forehead")
    assert skull["verdict"] == "CHARACTERISED" and skull["information_only"]
    # Without the head statement the operating speed's verdict would stand, and the missing
    # confirmation trial keeps it from a PASS (operating_verdict, below: not FAIL either).
    verdict, reason, _ = operating_verdict(
        [SimpleNamespace(**t) for t in m["trials"] if t["body_region"] == skull["key"]],
        SpeedBound(**skull["permissible_speed"] | {"rejected_caps": tuple(
            tuple(c) for c in skull["permissible_speed"]["rejected_caps"])}),
        400.0, "FAIL", None, unanalysed=[(GONE, 400.0)],
        present=SpeedBound(**skull["speed_without_unanalysed"] | {"rejected_caps": tuple(
            tuple(c) for c in skull["speed_without_unanalysed"]["rejected_caps"])}))
    assert verdict == "CHARACTERISED" and GONE in verdict_words(reason)


def test_other_regions_keep_the_full_samples_speeds_and_are_not_provisional(missing):
    golden = list(csv.DictReader((GOLDEN / "sample_metrics.csv").open(encoding="utf-8")))
    full = [float(golden[k]["region_permissible_rpm"]) for k in range(4)]  # skull..pelvis
    m = missing["metrics"]
    assert [r["key"] for r in m["regions"]] == ["skull_and_forehead", "chest", "abdomen",
                                                "pelvis"]
    # the skull's speed with every trial present: capped at the tested 400 rpm, driven at
    # 391.8 rpm (the lowest encoder contact speed of its three 400 rpm trials, issue 22 point 5)
    assert full[0] == pytest.approx(391.846, abs=1e-3)
    for region, speed in zip(m["regions"][1:], full[1:]):
        # their trials are the same files: the same fit, to the last digit
        assert region["permissible_speed"]["speed_rpm"] == pytest.approx(speed, rel=1e-9)
        assert not region["permissible_speed"]["provisional"]
        assert region["unanalysed_trials"] == [] and region["speed_without_unanalysed"] is None
        assert region["verdict"] == "PASS"


def test_every_output_says_provisional(missing):
    stdout = missing["stdout"]
    # the cap at the tested 300 rpm stands at the 298 rpm driven there (issue 22 point 5)
    assert "298 rpm (provisional)" in stdout
    assert "Maximum permissible speed: 2450 rpm (provisional) motor" in stdout
    assert "Provisional: the campaign is INCOMPLETE" in stdout
    text = missing["text"]
    # title page: the maximum and the note under it; summary and region page: the speed
    assert "Motor speed 2450 rpm (provisional)" in text
    assert "Provisional: the campaign is INCOMPLETE" in text
    assert text.count("298 rpm (provisional)") >= 2  # summary table, region page
    assert "Listed trials not analysed (absent or rejected) 1, at 400 rpm" in text
    assert f"provisional: {GONE} is listed in campaign.toml [trials]" in text  # its note
    assert "Permissible speed of the analysed trials alone (not established) 298 rpm" in text
    assert "running the missing trials settles it" in text
    # no 400 rpm printed as the skull's permissible speed
    assert "Maximum permissible speed (one-sided tolerance bound, 95 % of contacts, 90 % " \
           "confidence) 400 rpm" not in text
    # the certificate's page 1 says it beside the maximum too
    certificate = missing["certificate"]
    # (the chest's 2450 rpm: the skull is for information, issue 22; the campaign is
    # INCOMPLETE, so every maximum is provisional)
    assert "Maximum permissible speed 2450 rpm motor speed (provisional)" in certificate
    assert "Provisional: the campaign is INCOMPLETE" in certificate
    # and the skull's own page says its capped speed is provisional
    assert "Maximum permissible speed 298 rpm (provisional)" in certificate
    rows = {r["body_region"]: r for r in missing["regions_csv"]}
    assert rows["skull_and_forehead"]["permissible_speed_rpm"] == repr(min(
        min(t["contact_speed_rpm"], 300.0) for t in missing["metrics"]["trials"]
        if t["body_region"] == "skull_and_forehead" and t["speed_rpm"] == 300.0))
    assert rows["skull_and_forehead"]["permissible_speed_provisional"] == "true"
    assert rows["skull_and_forehead"]["unanalysed_trials"] == GONE
    assert rows["chest"]["permissible_speed_provisional"] == "false"


def test_plan_runs_the_missing_trial_first(missing):
    plan = next(r for r in missing["metrics"]["plan"]["regions"]
                if r["key"] == "skull_and_forehead")
    first = plan["points"][0]
    assert (first["purpose"], first["speed_rpm"], first["repetitions"]) == ("missing", 400.0, 1)
    assert first["reason"] == {"code": "not_analysed", "fraction": None, "speed_rpm": None,
                               "failing_rpm": None, "trials": [GONE], "needed": None}
    assert GONE in point_reason_words(PointReason.from_dict(first["reason"]))
    # the missing trial completes the confirmation set at 400 rpm (2 present, passing + 1):
    # no second set of 3 planned there
    assert not any(p["purpose"] == "confirmation" and p["speed_rpm"] == 400.0
                   for p in plan["points"])
    # the rest stands on the analysed trials' 300 rpm (the two 400 rpm trials left miss the
    # one-sample bound, issue 22)
    # (the speed driven there, 298.5 rpm: issue 22 point 5)
    skull = [t for t in missing["metrics"]["trials"] if t["body_region"] == "skull_and_forehead"]
    driven = min(min(t["contact_speed_rpm"], 300.0) for t in skull if t["speed_rpm"] == 300.0)
    assert plan["bound_speed_rpm"] == driven and plan["status"] == "capped"


# --------------------------------------------------------------------------- a rejected trial


@pytest.fixture(scope="module")
def rejected(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    """The chest's nine trials, its 4550 rpm r1 file cut in half (rejected: listed in
    [trials]), and a file [trials] does not list that is not MCAP (rejected, region unknown)."""
    root = tmp_path_factory.mktemp("rejected")
    folder = subset_campaign(SAMPLE, root / "chest", [
        f"chest_{v:05d}rpm_r{r}" for v in (2450, 3500, 4550) for r in (1, 2, 3)])
    cut = folder / "chest_04550rpm_r1.mcap"
    cut.write_bytes(cut.read_bytes()[: cut.stat().st_size // 2])
    (folder / "stray.mcap").write_bytes(b"not an MCAP file")
    return _run(folder, root / "out")


def test_rejected_trials_make_the_speed_provisional_without_a_cap_above_it(rejected):
    m = rejected["metrics"]
    assert rejected["code"] == 2 and m["overall"]["verdict"] == "INCOMPLETE"
    assert sorted(r["path"] for r in m["rejected"]) == ["chest_04550rpm_r1.mcap", "stray.mcap"]
    chest = _region(m, "chest")
    bound = chest["permissible_speed"]
    # The rejected trial was listed at 4550 rpm, above the chest's bound (about 3400 rpm):
    # a failure there would not refute it (failing trials above the bound do not cap it
    # either), so the number is the fit of the 8 analysed trials, provisional.
    assert chest["unanalysed_trials"] == [["chest_04550rpm_r1.mcap", 4550.0]]
    assert bound["status"] == "bounded" and bound["speed_rpm"] < 4550.0
    assert bound["speed_rpm"] == chest["speed_without_unanalysed"]["speed_rpm"]
    assert bound["provisional"]
    assert "chest_04550rpm_r1.mcap" in _note(bound)
    # the unlisted rejected file may be a trial of any region: named in the note too
    assert "stray.mcap" in _note(bound) and "body region is not known" in _note(bound)
    assert [r["code"] for r in bound["reasons"]] == [
        "highest_peak_lack_of_fit_cap", "missing_trials", "unlisted_rejected_files"]
    assert m["overall"]["provisional"]
    assert "(provisional)" in rejected["stdout"]


# --------------------------------------------------------------------------- the rules, unit


def _row(speed: float, verdict: str = "PASS") -> SimpleNamespace:
    # equal highest peaks: the one-sample bound is their mean, far under an infinite limit
    return SimpleNamespace(speed_rpm=speed, verdict=verdict, margin=1.0,
                           trial_id=f"t_{speed:g}", peak_force=100.0)


def test_cap_at_missing_trials_treats_a_missing_trial_as_a_possible_failure():
    rows = [_row(s) for s in (2000.0, 2000.0, 3000.0, 3000.0, 4000.0)]
    # missing at 3000 rpm, bound 3500: strictly below 3000, at 2000 (every trial passes)
    capped = cap_at_missing_trials(SpeedBound("bounded", 3500.0), rows, [("x_r3.csv", 3000.0)])
    assert (capped.speed_rpm, capped.provisional, capped.extrapolated) == (2000.0, True, False)
    assert "may raise it back to 3500 rpm" in note_words(capped)
    assert [(r.code, r.speed_rpm, r.line_speed_rpm) for r in capped.reasons] == [
        ("missing_trial_cap", 3000.0, 3500.0)]
    # two missing: the lowest decides (4000 rpm would cap at 3000)
    two = cap_at_missing_trials(SpeedBound("bounded", 3500.0), rows,
                                [("y.csv", 4000.0), ("x.csv", 3000.0)])
    assert two.speed_rpm == 2000.0 and "x.csv, y.csv are listed" in note_words(two)
    # a speed with a failing trial below the missing one is not a passing speed
    failing = [_row(2000.0, "FAIL"), _row(3000.0)]
    assert cap_at_missing_trials(SpeedBound("bounded", 3500.0), failing,
                                 [("x.csv", 3000.0)]).status == "not determined"
    # a missing trial above the bound does not cap it: same number, provisional
    above = cap_at_missing_trials(SpeedBound("bounded", 3500.0), rows, [("z.csv", 5000.0)])
    assert (above.speed_rpm, above.provisional) == (3500.0, True)
    # "not determined" stays not determined, marked
    nd = cap_at_missing_trials(SpeedBound("not determined", None, (SpeedReason(
        "lack_of_fit_failed", alpha=0.1, p_value=0.01),)), rows,
                               [("z.csv", 5000.0)])
    assert nd.speed_rpm is None and nd.provisional


def test_operating_speed_between_the_provisional_cap_and_the_analysed_trials_speed():
    # two trials at 300 rpm: a cap needs a one-sample bound, so at least two (issue 22)
    rows = [_row(300.0), _row(300.0), _row(400.0), _row(400.0), _row(500.0, "FAIL")]
    present = SpeedBound("bounded", 400.0)
    capped = cap_at_missing_trials(present, rows, [("s_r2.mcap", 400.0)])
    args = dict(unanalysed=[("s_r2.mcap", 400.0)], present=present)
    # v_op 400: not validated (its confirmation trial is missing), never PASS, not FAIL
    verdict, reason, _ = operating_verdict(rows, capped, 400.0, "FAIL", None, **args)
    assert verdict == "CHARACTERISED" and "s_r2.mcap" in verdict_words(reason)
    # v_op 450 is above what the analysed trials give (400): FAIL as without the missing one
    assert operating_verdict(rows, capped, 450.0, "FAIL", None, **args)[0] == "FAIL"
    # v_op 300, at the cap, below every missing speed: its confirmation trials are all there
    assert operating_verdict(rows, capped, 300.0, "FAIL", None, **args)[0] == "PASS"


def test_data_concerns_name_each_blocker_that_concerns_the_regions_data():
    region = SimpleNamespace(verdict="PASS", pressure_verdict="NOT ASSESSED")
    clean = SimpleNamespace(source_file="a.mcap", flags=(), force_filter_findings=(),
                            free_motion=None)
    flagged = SimpleNamespace(source_file="b.mcap", flags=("x",), force_filter_findings=("y",),
                              free_motion=SimpleNamespace(flagged=True))
    concerns = data_concerns(region, [clean, flagged], ["stray.mcap"])  # type: ignore[arg-type]
    words = " | ".join(reason_words(c) for c in concerns)
    assert [c.code for c in concerns] == ["implausible_measurement", "force_filter_findings",
                                          "model_mismatch", "pressure_not_assessed",
                                          "unlisted_rejected_files"]
    assert len(concerns) == 5
    for part in ("implausible measurement in b.mcap", "force filter fails its rules on b.mcap",
                 "model mismatch in b.mcap", "pressure of this region is not assessed",
                 "stray.mcap"):
        assert part in words
    assert "a.mcap" not in words
    ok = SimpleNamespace(verdict="PASS", pressure_verdict="PASS")
    assert data_concerns(ok, [clean]) == ()  # type: ignore[arg-type]


def test_a_maximum_beside_incomplete_is_labelled_even_when_no_region_is_provisional():
    overall = OverallResult("INCOMPLETE", "tolerance_speed", "bounded", 3408.0, 15.4, 0.23,
                            "chest", 3508.0, "chest", (), ())
    labelled = label_maximum(overall, [])
    assert labelled.provisional and "INCOMPLETE" in provisional_words(labelled)
    assert [r.code for r in labelled.provisional_reasons] == ["campaign_incomplete"]
    assert not label_maximum(overall, [], "PASS").provisional  # a PASS's speed: established
    nothing = OverallResult("INCOMPLETE", "tolerance_speed", "not determined", None, None,
                            None, None, None, None, (), ("chest",))
    assert not label_maximum(nothing, []).provisional  # no number printed, nothing to label
