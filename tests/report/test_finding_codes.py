"""A trial's measurement findings (plausibility flags, force filter findings, the free-motion
model fit) carry their kind and figures; report/finding_words.py words them. Each expected
sentence below is what main printed (``PlausibilityFlag.message``, ``FilterFinding.message``,
``FreeMotionResidual.note``, the sentences in ``TrialResult.warnings``) for the same input,
before the sentences moved to the report; the analysis no longer builds or stores them.
"""

from __future__ import annotations

import ast
import dataclasses
import json
from pathlib import Path
from types import SimpleNamespace as NS

import numpy as np
import pytest

from iso15066_report.assessment.bounds import recording_coverage
from iso15066_report.assessment.impacts import force_filter, plausibility
from iso15066_report.assessment.impacts.metrics import Impact
from iso15066_report.assessment.record import (FILTER_FINDING_KINDS, FLAG_KINDS, Blocker,
                                               CheckReason,
                                               FilterFinding, FreeMotionResidual,
                                               PlausibilityFlag, RegionFlag, TrialResult)
from iso15066_report.assessment.verdicts import plausibility_verdicts
from iso15066_report.report import finding_words as fw
from iso15066_report.report import trial_warnings as tw
from iso15066_report.report.blocker_words import blocker_words

PACKAGE = Path(fw.__file__).resolve().parents[1]


def _saturated() -> PlausibilityFlag | None:
    f = np.concatenate([np.linspace(0, 111.0, 50), np.full(4, 123.456789),
                        np.linspace(98.0, 0, 50)])
    return plausibility.saturation_flag(1.23456 + 1e-3 * np.arange(f.size), f)


def _tare(base: float, at_start: bool = False) -> PlausibilityFlag | None:
    t = np.arange(0, 1.0, 1e-3)
    if at_start:  # above the threshold from the first sample
        return plausibility.tare_flag(t, np.full(t.size, base),
                                      Impact(0, 30, 100, 0.0, 0.03, 0.1, 150.0, 7.5))
    f = base + 0.0 * t
    f[500:560] = 150.0
    return plausibility.tare_flag(t, f, Impact(500, 530, 559, 0.5, 0.53, 0.559, 150.0, 3.0))


def _records(offset: float | None, start: float, end: float) -> NS:
    return NS(clock_offset=offset, force_t=np.array([start, end]), t=np.array([0.0, 2.0]))


SALVAGED = NS(salvaged=True, clock_offset=None, t=np.array([0.0, 1.2]),
              force_t=np.array([0.0, 1.2]))
ACTUATOR = ("the file's 'actuator' record names actuator 'B', but it is analysed with "
            "[actuators.A]: is it this actuator's trial?")
CONFLICT = ("the campaign.toml [trials] row contradicts the file's own record (speed rpm: "
            "[trials] row 2200.0, the file's record 3000.0): which one describes the trial?")

#: (case, how the analysis builds the flag, its kind, main's sentence).
FLAGS = [
    ("pressure map", lambda: plausibility.pressure_map_flag(45.6, 180.5), "pressure_map_mismatch",
     "the pressure map's force (pressure x cell area summed) is 45.6 N, 0.25 times the trial's "
     "peak force 180.5 N (accepted at least 0.5): is the map this trial's, in N/cm^2, and did "
     "it register? The pressure checks are not assessed"),
    ("flat top", _saturated, "saturated",
     "saturated force: 4 consecutive samples at the maximum 123.457 N from t = 1.2846 s "
     "(device clock), a flat top; the true peak may be higher (at most 2 equal samples at the "
     "maximum are accepted)"),
    ("2 samples", lambda: plausibility.rise_samples_flag(Impact(
        10, 12, 20, 1.2345, 1.2345 + 3.3e-3, 1.3345, 100.0, 5.0), 1234.5678), "device_too_slow",
     "force device too slow for the impact at 1.234 s: 2 sample(s) from onset to peak (3.3 ms "
     "at 1235 Hz); 5 are needed to resolve the peak within 1.2 %, so at least 1515 Hz"),
    ("no rise", lambda: plausibility.rise_samples_flag(Impact(
        10, 10, 20, 3.0005, 3.0005, 3.1, 100.0, 5.0), 20.0), "device_too_slow",
     "force device too slow for the impact at 3.001 s: 0 sample(s) from onset to peak (0 ms "
     "at 20 Hz); 5 are needed to resolve the peak within 1.2 %, so a faster device"),
    ("tare", lambda: _tare(7.77), "tare_offset",
     "tare offset: the force before contact (median over 200 ms before onset) is 7.77 N, more "
     "than 7.5 N from zero (5% of the peak 150 N, at least 1 N): zero the device before the "
     "test"),
    ("tare at start", lambda: _tare(17.77, at_start=True), "tare_offset",
     "the force record starts above the impact threshold 7.5 N (median 17.77 N over its first "
     "200 ms): a tare offset or a record started in contact; zero the device and record from "
     "before the contact"),
    ("alignment", lambda: plausibility.correlation_flag(0.62), "weak_alignment",
     "weak alignment: the force and the model contact torque correlate at only 0.620 (below "
     "0.8): is the force file this trial's?"),
    ("ends early", lambda: plausibility.coverage_flag(_records(None, 0.0, 1.2345)),
     "force_record_short",
     "the force record ends 0.766 s before the control record (accepted 0.25 s): a later "
     "contact may be missing, so the quasi-static checks are not assessed"),
    ("starts late", lambda: plausibility.coverage_flag(_records(0.1234, 0.5555, 2.0)),
     "force_record_short",
     "the force record starts 0.679 s after the control record (accepted 0.25 s): a later "
     "contact may be missing, so the quasi-static checks are not assessed"),
    ("actuator", lambda: plausibility.actuator_flag(NS(actuator_mismatch=ACTUATOR)),
     "actuator_mismatch", ACTUATOR),
    ("conflict", lambda: plausibility.record_conflict_flag(NS(record_conflict=CONFLICT)),
     "record_conflict", CONFLICT),
    ("salvaged", lambda: recording_coverage.recording_flags(SALVAGED, 0.61234)[0],
     "recording_salvaged",
     "the file is truncated and only its intact part was read: what followed the cut (a "
     "re-impact, the force after 0.5 s) is not known, so the trial supports no verdict; "
     "record it again"),
    ("short", lambda: recording_coverage.recording_flags(SALVAGED, 0.61234)[1],
     "recording_short",
     "the recording ends 0.588 s after the first contact's onset at 0.612 s, less than the "
     "0.6 s in which a re-impact comes: a later contact may be missing; record until the link "
     "rests"),
]


@pytest.mark.parametrize(("case", "make", "kind", "words"), FLAGS, ids=[c[0] for c in FLAGS])
def test_each_flag_words_as_main_did(case, make, kind, words) -> None:
    flag = make()
    assert flag.kind == kind and fw.flag_words(flag) == words


def test_the_model_factor_and_the_speed_flags_word_their_figures(monkeypatch) -> None:
    """The model factor k = 4.45 reads as a force in N read as lbf (x 4.448, within 25 %);
    k = 2 is near no unit and names none. The encoder's 2700.1 rpm against the commanded
    2450 rpm is 10.2 % apart (printed rounded); without an encoder speed the onset is named."""
    monkeypatch.setattr(plausibility, "model_factor", lambda *a: 4.45)
    flag = plausibility.model_factor_flag(None, 0.1234, 0.2)  # type: ignore[arg-type]
    assert (flag.value, flag.limit, flag.time) == (4.45, 1.5, 0.1234)
    assert fw.flag_words(flag) == (
        "measured force x lever arm is 4.45 times the contact torque the observers' model "
        "gives from the encoder and the motor torque (Eq. 16) over the impact at 0.123 s (as "
        "if N read as lbf: x 4.448); accepted 1/1.5 to 1.5: check [mapping.units] force, the "
        "lever arm and the pairing of the files")
    monkeypatch.setattr(plausibility, "model_factor", lambda *a: 2.0)
    assert fw.flag_words(plausibility.model_factor_flag(None, 2.0, 2.1)) == (  # type: ignore[arg-type]
        "measured force x lever arm is 2 times the contact torque the observers' model gives "
        "from the encoder and the motor torque (Eq. 16) over the impact at 2.000 s; accepted "
        "1/1.5 to 1.5: check [mapping.units] force, the lever arm and the pairing of the files")
    trial = NS(meta=NS(speed_rpm=2450.0))
    monkeypatch.setattr(plausibility, "encoder_speed_rpm", lambda *a: 2700.123)
    flag = plausibility.speed_flag(trial, 0.5)  # type: ignore[arg-type]
    assert (flag.kind, flag.value, flag.limit) == ("speed_mismatch", 2700.123, 2450.0)
    assert fw.flag_words(flag) == (
        "the encoder speed before contact is 2700.1 rpm, the commanded speed 2450 rpm (10% "
        "apart, accepted 10%): check speed_rpm of the trial")
    monkeypatch.setattr(plausibility, "encoder_speed_rpm", lambda *a: None)
    flag = plausibility.speed_flag(trial, 1.23456)  # type: ignore[arg-type]
    assert flag.kind == "speed_not_measured" and flag.time == 1.23456
    assert fw.flag_words(flag) == (
        "the speed at impact cannot be measured: fewer than 3 control samples in the 30 ms "
        "before the onset at 1.235 s")


def test_each_filter_finding_words_as_main_did() -> None:
    """Impact 2 at 1.23456 s: recorded 250.55 N over a 220 N limit, filtered 219 N (12.6 %
    lower); a 3 ms half-width at 2 kHz needs 1333 Hz, above the 1 kHz Nyquist frequency; a
    20 ms one needs 200 Hz, above a 100 Hz cut-off."""
    hides, lowers = force_filter.impact_findings(250.55, 219.0, 0.02, 300.0, 2000.0, 2, 1.23456,
                                                 220.0)
    assert (hides.kind, lowers.kind) == (force_filter.HIDES_EXCEEDANCE, force_filter.LOWERS_PEAK)
    assert fw.filter_finding_words(hides) == (
        "impact 2 at 1.235 s (device clock): the recorded peak 250.6 N exceeds the 220 N limit, "
        "the filtered peak 219.0 N does not: the filter alone brings it under the limit, which "
        "the measured samples do not show")
    assert fw.filter_finding_words(lowers) == (
        "impact 2 at 1.235 s (device clock): the force filter lowers the peak from 250.6 N to "
        "219.0 N (12.6 %, more than 2 %): the filter removes part of the measured peak")
    (nyquist,) = force_filter.impact_findings(100.0, 99.0, 0.003, 900.0, 2000.0, 0, 0.5)
    assert nyquist.nyquist == 1000.0
    assert fw.filter_finding_words(nyquist) == (
        "impact 0 at 0.500 s (device clock): the impact's half-width 3.0 ms needs a cut-off of "
        "at least 4 / half-width = 1333 Hz, not below the device's Nyquist frequency 1000 Hz: "
        "no low-pass keeps this peak at this sampling rate")
    (low,) = force_filter.impact_findings(200.0, 199.0, 0.02, 100.0, 2000.0, 1, 2.5)
    assert low.nyquist is None and low.needed_cutoff == pytest.approx(200.0)
    assert fw.filter_finding_words(low) == (
        "impact 1 at 2.500 s (device clock): the cut-off 100 Hz is below 4 / half-width = "
        "200 Hz the impact's half-width 20.0 ms needs (a half-sine keeps its peak within 0.7 % "
        "only above it)")


def _residual(rms: float, relative: float) -> FreeMotionResidual:
    return FreeMotionResidual(n_samples=900, duration=0.9, smoothing_window=0.021,
                              reference_peak=rms / relative, simple_rms=0.1, hosm_rms=rms,
                              simple_relative=0.01, hosm_relative=relative, threshold=0.05,
                              flagged=relative > 0.05)


def test_a_trials_warnings_are_the_readers_then_the_findings_in_mains_order(
        sample_analysis) -> None:
    """A trial with every finding: the report lists, as main's ``TrialResult.warnings`` did,
    the reader's warning, the impact outside the control record, the filter finding, the
    re-impact above the first (240 N over 90 N), the flagged model fit (0.31 N m, 8.3 % of
    the peaks, threshold 5 %), the flags, then the Python warnings; ``warnings`` itself holds
    only the reader's."""
    base = dataclasses.replace(sample_analysis.trials[0], warnings=("salvaged x.mcap",))
    outside = dataclasses.replace(base.impacts[0], index=1, outside_control_onset=1.60049)
    (finding,) = force_filter.impact_findings(200.0, 199.0, 0.02, 100.0, 2000.0, 0, 1.0)
    trial = dataclasses.replace(
        base, impacts=(base.impacts[0], outside), force_filter_findings=(finding,),
        first_impact_force=90.0, reimpact_force=240.04, free_motion=_residual(0.3125, 0.0833),
        flags=(plausibility.correlation_flag(0.62),),
        python_warnings=("RuntimeWarning: invalid value encountered in divide",))
    assert tw.trial_warnings(trial) == (
        "salvaged x.mcap",
        "impact 1 at 1.600 s (device clock) lies outside the control record: no observer "
        "metrics",
        fw.filter_finding_words(finding),
        "re-impact of 240.0 N above the first impact's 90.0 N: the controller drives into the "
        "body again",
        "model fit: in free motion the HOSM estimate keeps an RMS of 0.31 N m, 8.3 % of the "
        "mean impact peak (threshold 5 %): the actuator or friction parameters (gear ratio, "
        "reflected inertia, friction, gravity torque, torque constant) probably do not match "
        "the hardware",
        fw.flag_words(trial.flags[0]),
        "RuntimeWarning: invalid value encountered in divide")
    assert trial.warnings == ("salvaged x.mcap",)


def test_a_trial_without_an_impact_says_why_among_its_warnings(sample_analysis) -> None:
    base = dataclasses.replace(sample_analysis.trials[0], reimpact_force=None)
    none = dataclasses.replace(base, impacts=(), first_impact_force=None, reason=CheckReason(
        "no_impact_detected", threshold=1.5, min_duration=0.005))
    assert tw.trial_warnings(none) == (
        "no impact detected: the force never stays above 1.5 N for 5 ms",)
    assert tw.trial_warnings(base) == ()


def test_region_flags_name_the_filter_findings_before_the_speed_flags(sample_analysis) -> None:
    """A region's page lists its lab flags, then each filtered trial's findings as
    ``trial_id: finding`` (main appended them to ``RegionResult.flags`` there), then the
    commanded and measured contact speed flags."""
    region = sample_analysis.regions[0]
    trials = sample_analysis.trials_in(region)
    first = trials[0]
    (finding,) = force_filter.impact_findings(200.0, 199.0, 0.02, 100.0, 2000.0, 0, 1.0)
    speed = (f"{first.trial_id}: the encoder speed before contact, 2010 rpm, differs from the "
             "commanded 2000 rpm by +0.5 % (more than 3 %)")
    few = ("Chest: fewer than 3 repetitions at 2000 rpm (2): three per measuring point is what "
           "labs do")
    changed = dataclasses.replace(
        region, flags=(RegionFlag("few_repetitions", region="Chest", speeds=(2000.0,),
                                  counts=(2,), minimum=3),
                       RegionFlag("contact_speed_differs", trial_id=first.trial_id,
                                  commanded_rpm=2000.0, measured_rpm=2010.0,
                                  difference=0.005, tolerance=0.03)),
        force_filter_trials=(first.source_file,))
    analysis = dataclasses.replace(
        sample_analysis, regions=(changed, *sample_analysis.regions[1:]),
        trials=tuple(dataclasses.replace(t, force_filter_findings=(finding,))
                     if t is first else t for t in sample_analysis.trials))
    assert tw.region_flags(analysis, changed) == (
        few, f"{first.trial_id}: {fw.filter_finding_words(finding)}", speed)
    # the certificate says the contact speed once, for the region: without the flag
    assert tw.region_flags(analysis, changed, contact_speed=False) == (
        few, f"{first.trial_id}: {fw.filter_finding_words(finding)}")


def test_blockers_carry_the_flags_and_word_them() -> None:
    """The recording, record-conflict and implausible blockers carry the typed flags (no
    sentence in ``details``); their words join each flag's."""
    conflict = plausibility.record_conflict_flag(NS(record_conflict=CONFLICT))
    weak = plausibility.correlation_flag(0.62)
    trial = NS(source_file="a.csv", flags=(conflict, weak))
    blockers = plausibility_verdicts.implausible_blockers([trial])  # type: ignore[list-item]
    assert blockers == (Blocker("record_conflict", files=("a.csv",), flags=(conflict,)),
                        Blocker("implausible_measurement", files=("a.csv",), flags=(weak,)))
    assert [blocker_words(b) for b in blockers] == [
        f"a.csv: {CONFLICT}", f"implausible measurement in a.csv: {fw.flag_words(weak)}"]
    data = blockers[1].to_dict()
    assert data["details"] == [] and Blocker.from_dict(data) == blockers[1]


def test_every_kind_has_words_and_a_published_meaning() -> None:
    assert set(fw.FLAG_WORDS) == set(FLAG_KINDS)
    assert set(fw.FILTER_WORDS) == set(FILTER_FINDING_KINDS)
    assert {kind for _, _, kind, _ in FLAGS} == set(FLAG_KINDS) - {
        "force_model_mismatch", "speed_mismatch", "speed_not_measured"}  # (monkeypatched above)
    schema = json.loads((PACKAGE / "metrics.schema.json").read_text(encoding="utf-8"))
    for record, kinds in (("PlausibilityFlag", FLAG_KINDS), ("FilterFinding", FILTER_FINDING_KINDS)):
        published = schema["$defs"][record]["properties"]["kind"]["oneOf"]
        assert [c["const"] for c in published] == list(kinds)


def test_the_records_hold_no_sentence() -> None:
    names = {cls: {f.name for f in dataclasses.fields(cls)}
             for cls in (PlausibilityFlag, FilterFinding, FreeMotionResidual)}
    assert "message" not in names[PlausibilityFlag] and "message" not in names[FilterFinding]
    assert "note" not in names[FreeMotionResidual]
    assert {"python_warnings"} <= {f.name for f in dataclasses.fields(TrialResult)}


def test_no_assessment_module_words_a_finding() -> None:
    """The analysis never builds these sentences (the words live in the report), never reads
    a finding's message, and appends no sentence to a trial's warnings."""
    paths = sorted((PACKAGE / "assessment").rglob("*.py"))
    assert len(paths) > 40
    for path in paths:
        text = path.read_text(encoding="utf-8")
        for words in ("saturated force:", "tare offset:", "weak alignment:",
                      "force device too slow", "re-impact of", "outside the control record:",
                      "model fit:", "the filter removes part", "probably do not match the hardware",
                      "in which a re-impact comes", "what followed the cut", "(as if ",
                      "the encoder speed before contact is", "pressure x cell area summed",
                      "times the contact torque", "MODEL_MISMATCH =", "drives into the body again",
                      "the filter alone brings it under", "no low-pass keeps this peak",
                      "a later contact may be missing; record"):
            assert words not in text, f"{path.name} builds a sentence of the report: {words!r}"
        for node in ast.walk(ast.parse(text)):
            if (isinstance(node, ast.Attribute) and node.attr == "message"
                    and path.name != "trial_files.py"):  # (there: Python's warnings)
                pytest.fail(f"{path.name}:{node.lineno} reads .message")
            if (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
                    and node.func.attr in ("append", "extend")
                    and isinstance(node.func.value, ast.Name) and node.func.value.id == "warnings"):
                pytest.fail(f"{path.name}:{node.lineno} appends to a trial's warnings")
    assert not (PACKAGE / "assessment").joinpath("observer_scores", "free_motion.py").read_text(
        encoding="utf-8").count("MODEL_MISMATCH")
