"""A blocker's words (report/blocker_words.py) and its certificate line
(report/certificate_blockers.py) come from its kind and typed fields, and are the words the
package printed when a blocker held its sentence (``Blocker.message``, schema 9): each expected
string below is what main printed for the same input before the sentences moved to the report.
The certificate builds its lines from the fields, not by reading the lab's sentence back.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from pathlib import Path
from types import SimpleNamespace as NS

import numpy as np
import pytest

from iso15066_report import analyze
from iso15066_report.assessment.impacts import force_filter, model_ratio, plausibility, uncertainty
from iso15066_report.assessment.impacts.limit_checks import GUARDED
from iso15066_report.assessment.bounds import recording_coverage
from iso15066_report.assessment.observer_scores import observer_evaluation
from iso15066_report.assessment.record import (BLOCKER_KINDS, AnalysisSettings, Blocker,
                                               CheckReason, DeviceInfo, ForceModelRatio,
                                               PlausibilityFlag, RejectedInput, SkippedInput,
                                               SpeedBound, SpeedReason,
                                               ValidationReason, ValidationResult,
                                               VerdictReason)
from iso15066_report.assessment.trials import duplicate_evidence as de
from iso15066_report.assessment.verdicts import (completeness, lab_rules, overall,
                                                 plausibility_verdicts, validation)
from iso15066_report.core.standard import speed_axis
from iso15066_report.report.blocker_words import WORDS, blocker_words
from iso15066_report.report.certificate_blockers import certificate_blocker, certificate_blockers

REPO = Path(__file__).resolve().parents[2]
#: A trial without an impact, as the analysis words it (threshold 1.52 N, 10 ms).
NONE = "no impact detected: the force never stays above 1.52 N for 10 ms"


def _free_motion(relative: float, flagged: bool = True) -> NS:
    return NS(free_motion=NS(flagged=flagged, hosm_relative=relative), trial_id=f"id{relative}")


def _filtered(kinds: list[str], name: str) -> NS:
    return NS(source_file=name, force_filter_findings=tuple(NS(kind=k) for k in kinds))


def _speed_cases() -> Iterator[tuple[str, tuple[Blocker, ...]]]:
    few = SpeedBound("insufficient data", None, (SpeedReason(
        "too_few_speeds", distinct_speeds=2, needed_speeds=3),))
    lof = SpeedBound("not determined", None, (SpeedReason(
        "lack_of_fit_failed", alpha=0.1, p_value=0.0123),))
    regs = [NS(name=n, verdict="PASS", campaign_kind="characterisation", permissible_speed=b)
            for n, b in (("Neck", few), ("Chest", lof),
                         ("Hand", SpeedBound("not bounded", None)))]
    yield "speed_nd", overall.speed_not_determined_blockers(regs)  # type: ignore[arg-type]
    ch = [NS(name="Abdomen", verdict="CHARACTERISED", operating_speed_rpm=None,
             permissible_speed=SpeedBound("bounded", 3497.6), verdict_reason=None),
          NS(name="Face", verdict="CHARACTERISED", operating_speed_rpm=None,
             permissible_speed=SpeedBound("not determined", None), verdict_reason=None),
          NS(name="Chest", verdict="CHARACTERISED", operating_speed_rpm=2000.0,
             permissible_speed=SpeedBound("bounded", 2500.0),
             verdict_reason=VerdictReason("not_confirmed_at_speed", operating_speed_rpm=2000.0,
                                          driven_rpm=2000.0, speed_rpm=2500.0,
                                          permissible=SpeedBound("bounded", 2500.0)))]
    yield "opspeed", overall.operating_speed_blockers(ch)  # type: ignore[arg-type]
    # (the words are taken while the generator holds the axis: a contact-speed campaign)
    with speed_axis.using("contact_speed_mm_s"):
        yield "opspeed_contact", overall.operating_speed_blockers(  # type: ignore[arg-type]
            ch[:1])


def _few_cases() -> Iterator[tuple[str, tuple[Blocker, ...]]]:
    rr = NS(key="chest", name="Chest", actuator=None, verdict="PASS", operating_speed_rpm=1000.0,
            permissible_speed=SpeedBound("bounded", 3000.0))
    tt = [NS(body_region="chest", actuator=None, verdict="PASS", speed_rpm=s)
          for s in (1000, 1000, 2000, 2000, 2000, 2500)]
    yield "few", completeness.few_repetitions_blockers([rr], tt)  # type: ignore[list-item]
    with speed_axis.using("contact_speed_mm_s"):
        yield "few_contact", completeness.few_repetitions_blockers(  # type: ignore[list-item]
            [rr], tt)


def cases() -> Iterator[tuple[str, tuple[Blocker, ...]]]:
    """Every blocker kind (but duplicate_recording, tests/assessment/test_duplicate_evidence.py),
    built by the analysis's own functions from small inputs."""
    yield "rejected", overall.rejected_input_blockers([
        RejectedInput("a.mcap", "a.mcap: truncated"), RejectedInput("b.csv", "NaN in force")])
    yield "missing", overall.missing_trial_blockers(["chest_r2.csv", "face_r1.mcap"])
    yield from _speed_cases()
    yield "pressure", lab_rules.pressure_blockers([  # type: ignore[list-item]
        NS(name="Face", verdict="PASS", pressure_verdict="NOT ASSESSED"),
        NS(name="Chest", verdict="PASS", pressure_verdict="NOT ASSESSED")])
    yield "validation", validation.validation_blockers([NS(  # type: ignore[list-item]
        name="Chest", validation=ValidationResult(
            "each repetition", 1500.0, 1, ("chest_1",), (200.0,), 275.0, 0.95, 0.9, None, None,
            None, False, "INCOMPLETE", ValidationReason("too_few_repetitions", needed=3, not_assessed=1)))])
    yield "app", completeness.untested_application_regions(["face", "made_up"], [])
    sk = [SkippedInput(f"old/c_r{k}.mcap", "in a subfolder") for k in range(12)]
    yield "look1", completeness.unread_look_alike_blockers(sk[:1])
    yield "look12", completeness.unread_look_alike_blockers(sk)
    yield from _few_cases()
    conflict = plausibility.record_conflict_flag(NS(  # type: ignore[arg-type]
        record_conflict="the [trials] row says 2000 rpm, the file 2500 rpm"))
    # k = 1.96 over the impact at 1.234 s (a 222:1 trial listed under a 100:1 actuator)
    model = PlausibilityFlag("force_model_mismatch", 1.96, plausibility.MAX_MODEL_FACTOR,
                             time=1.234)
    # (a recording finding is the recording_incomplete blocker's, not an implausible one)
    trials = [NS(source_file="a.csv", flags=(conflict, model,
                                             plausibility.correlation_flag(0.62))),
              NS(source_file="b.csv", flags=recording_coverage.recording_flags(NS(  # type: ignore[arg-type]
                  salvaged=False, clock_offset=None, t=np.array([0.0, 1.0]),
                  force_t=np.array([0.0, 1.0])), 0.8))]
    yield "implausible", plausibility_verdicts.implausible_blockers(  # type: ignore[arg-type]
        trials)
    yield "recording", recording_coverage.recording_blockers([NS(  # type: ignore[list-item]
        source_file="b.csv", flags=recording_coverage.recording_flags(NS(  # type: ignore[arg-type]
            salvaged=True, clock_offset=None, t=np.array([0.0, 1.0]),
            force_t=np.array([0.0, 1.0])), 0.8))])
    none = CheckReason("no_impact_detected", threshold=1.52, min_duration=0.01)
    na = [NS(verdict="NOT ASSESSED", flags=(), source_file=f"t{k}.mcap",
             reason=None if k % 2 else none) for k in range(12)]
    yield "na", recording_coverage.not_assessed_blockers(na)  # type: ignore[arg-type]
    fm = _free_motion
    yield "mismatch", observer_evaluation.model_mismatch_blockers(  # type: ignore[arg-type]
        [fm(0.3), fm(0.12), fm(0.5), fm(0.2), fm(0.01, False)])
    yield "mismatch1", observer_evaluation.model_mismatch_blockers(  # type: ignore[list-item]
        [fm(0.3)])
    yield "ratio", model_ratio.ratio_blockers(ForceModelRatio(
        n=5, mean=0.8123, std=0.0123, minimum=0.79, maximum=0.83, tolerance=0.15, within=False))
    ftr = [_filtered([force_filter.LOWERS_PEAK, force_filter.CUTOFF_TOO_LOW], f"f{k}.csv")
           for k in range(7)] + [_filtered([force_filter.HIDES_EXCEEDANCE], "h.csv")]
    yield "filter", force_filter.filter_blockers(ftr)  # type: ignore[arg-type]
    yield "u_none", uncertainty.uncertainty_blockers(AnalysisSettings(decision_rule=GUARDED),
                                                     DeviceInfo())
    yield "u_zero", uncertainty.uncertainty_blockers(AnalysisSettings(decision_rule=GUARDED),
                                                     DeviceInfo(force_uncertainty_N=0.0))
    sp = [NS(source_file=f"s{s}.csv", speed_rpm=s, pressure_map=NS(sha256="abc", file="map.csv"))
          for s in (1000.0, 2000.0)]
    yield "shared", de.shared_pressure_map_blockers(sp)  # type: ignore[arg-type]


#: (case, kind, the lab's words, the certificate's line) as main printed them.
EXPECTED = [
    ('rejected', 'rejected_input',
     'file rejected: a.mcap: truncated (its trial might have failed, so the campaign '
     'cannot pass)',
     'File not accepted: a.mcap could not be assessed (the reason is in the appendix); '
     'its trial might have failed, so the campaign cannot pass.'),
    ('rejected', 'rejected_input',
     'file rejected: b.csv: NaN in force (its trial might have failed, so the campaign '
     'cannot pass)',
     'File not accepted: b.csv could not be assessed (the reason is in the appendix); its '
     'trial might have failed, so the campaign cannot pass.'),
    ('missing', 'missing_trial',
     'trial missing: chest_r2.csv is listed in [trials] of campaign.toml but the file is '
     'absent (the campaign cannot pass without it)',
     'Trial missing: chest_r2.csv is listed in the test plan but its recording is absent; '
     'the campaign cannot pass without it.'),
    ('missing', 'missing_trial',
     'trial missing: face_r1.mcap is listed in [trials] of campaign.toml but the file is '
     'absent (the campaign cannot pass without it)',
     'Trial missing: face_r1.mcap is listed in the test plan but its recording is absent; '
     'the campaign cannot pass without it.'),
    ('speed_nd', 'speed_not_determined',
     'maximum permissible speed not determined for Neck: insufficient data (2 distinct '
     'speeds (at least 3 needed for a fit with a band))',
     'Maximum permissible speed not determined for Neck: insufficient data (2 distinct '
     'speeds (at least 3 needed for a fit with a band)).'),
    ('speed_nd', 'speed_not_determined',
     'maximum permissible speed not determined for Chest: no straight line describes '
     'these data: the line with intercept fails the lack-of-fit test at 0.1 (p = 0.0123), '
     'and the line through the origin, a special case of it, cannot rescue it; so no '
     'permissible speed is given from a line; test at more speeds or model the curvature',
     'Maximum permissible speed not determined for Chest: no straight line describes '
     'these data: the line with intercept fails the lack-of-fit test at 0.1 (p = 0.0123), '
     'and the line through the origin, a special case of it, cannot rescue it; so no '
     'permissible speed is given from a line; test at more speeds or model the curvature.'),
    ('speed_nd', 'speed_not_determined',
     'maximum permissible speed not determined for Hand: not bounded',
     'Maximum permissible speed not determined for Hand: not bounded.'),
    ('opspeed', 'no_operating_speed',
     'no operating speed given (campaign.toml [application] operating_speed_rpm or '
     'operating_contact_speed): characterised, not validated; permissible speeds: Abdomen '
     'permissible up to 3498 rpm; Face maximum permissible speed not determined',
     'No operating speed of the application was given: the campaign characterises the '
     'maximum permissible speeds (Abdomen permissible up to 3498 rpm; Face maximum '
     'permissible speed not determined), it validates no application.'),
    ('opspeed', 'operating_speed_not_confirmed',
     'Chest: the operating speed 2000 rpm is at or below the maximum permissible speed 2500 '
     'rpm, but no assessed trial at the operating speed confirms it: test at the operating '
     'speed',
     'Chest: the operating speed 2000 rpm is at or below the maximum permissible speed 2500 '
     'rpm, but no assessed trial at the operating speed confirms it: test at the operating '
     'speed.'),
    ('opspeed_contact', 'no_operating_speed',
     'no operating speed given (campaign.toml [application] operating_contact_speed_mm_s '
     'or operating_contact_speed): characterised, not validated; permissible speeds: '
     'Abdomen permissible up to 3498 mm/s',
     'No operating speed of the application was given: the campaign characterises the '
     'maximum permissible speeds (Abdomen permissible up to 3498 mm/s), it validates no '
     'application.'),
    ('pressure', 'pressure_not_assessed',
     'pressure not assessed for Face, Chest: ISO/TS 15066 requires force and pressure '
     'below their limits; give a pressure map, a peak pressure or the contact area for '
     'every trial',
     'Pressure not assessed for Face, Chest: ISO/TS 15066 requires force and pressure '
     'below their limits; give a pressure map, a peak pressure or the contact area for '
     'every trial.'),
    ('validation', 'validation_repetitions',
     'Chest: validation at the operating speed 1500 rpm needs at least 3 assessed '
     'repetitions, 1 given; 1 not assessed: run 2 more',
     'Chest: validation at the operating speed 1500 rpm needs at least 3 assessed '
     'repetitions, 1 given; 1 not assessed: run 2 more.'),
    ('app', 'application_region_not_assessed',
     'Face: the application gives an operating speed for this body region, but no '
     'assessed trial covers it: the contact is not validated (test it, or remove it from '
     'the application)',
     'Face: the application gives an operating speed for this body region, but no '
     'assessed trial covers it: the contact is not validated (test it, or remove it from '
     'the application).'),
    ('app', 'application_region_not_assessed',
     'made_up: the application gives an operating speed for this body region, but no '
     'assessed trial covers it: the contact is not validated (test it, or remove it from '
     'the application)',
     'Made_up: the application gives an operating speed for this body region, but no '
     'assessed trial covers it: the contact is not validated (test it, or remove it from '
     'the application).'),
    ('look1', 'unread_look_alike',
     'files that look like trials are not read: old/c_r0.mcap (in a subfolder); a trial '
     'out of sight might have failed, so the campaign cannot pass: move them into the '
     'campaign folder under their proper names, or out of it',
     'Files that look like trials are not read: old/c_r0.mcap (in a subfolder); a trial '
     'out of sight might have failed, so the campaign cannot pass: move them into the '
     'campaign folder under their proper names, or out of it.'),
    ('look12', 'unread_look_alike',
     'files that look like trials are not read: old/c_r0.mcap (in a subfolder); '
     'old/c_r1.mcap (in a subfolder); old/c_r2.mcap (in a subfolder); old/c_r3.mcap (in a '
     'subfolder); old/c_r4.mcap (in a subfolder); old/c_r5.mcap (in a subfolder); '
     'old/c_r6.mcap (in a subfolder); old/c_r7.mcap (in a subfolder); old/c_r8.mcap (in a '
     'subfolder); old/c_r9.mcap (in a subfolder); and 2 more; a trial out of sight might '
     'have failed, so the campaign cannot pass: move them into the campaign folder under '
     'their proper names, or out of it',
     'Files that look like trials are not read: old/c_r0.mcap (in a subfolder); '
     'old/c_r1.mcap (in a subfolder); old/c_r2.mcap (in a subfolder); old/c_r3.mcap (in a '
     'subfolder); old/c_r4.mcap (in a subfolder); old/c_r5.mcap (in a subfolder); '
     'old/c_r6.mcap (in a subfolder); old/c_r7.mcap (in a subfolder); old/c_r8.mcap (in a '
     'subfolder); old/c_r9.mcap (in a subfolder); and 2 more; a trial out of sight might '
     'have failed, so the campaign cannot pass: move them into the campaign folder under '
     'their proper names, or out of it.'),
    ('few', 'few_repetitions',
     'Chest: fewer than 3 assessed repetitions at 1000 rpm (2), 2500 rpm (1), at or below '
     'its permissible speed of 3000 rpm: the speed stands on them, so each needs 3',
     'Chest: fewer than 3 assessed repetitions at 1000 rpm (2), 2500 rpm (1), at or below '
     'its permissible speed of 3000 rpm: the speed stands on them, so each needs 3.'),
    ('few_contact', 'few_repetitions',
     'Chest: fewer than 3 assessed repetitions at 1000 mm/s (2), 2500 mm/s (1), at or '
     'below its permissible speed of 3000 mm/s: the speed stands on them, so each needs 3',
     'Chest: fewer than 3 assessed repetitions at 1000 mm/s (2), 2500 mm/s (1), at or '
     'below its permissible speed of 3000 mm/s: the speed stands on them, so each needs 3.'),
    ('implausible', 'record_conflict',
     'a.csv: the [trials] row says 2000 rpm, the file 2500 rpm',
     'A.csv: the row says 2000 rpm, the file 2500 rpm.'),
    ('implausible', 'implausible_measurement',
     "implausible measurement in a.csv: measured force x lever arm is 1.96 times the contact "
     "torque the observers' model gives from the encoder and the motor torque (Eq. 16) over "
     "the impact at 1.234 s; accepted 1/1.5 to 1.5: check [mapping.units] force, the lever "
     "arm and the pairing of the files; weak alignment: the force and the model contact "
     "torque correlate at only 0.620 (below 0.8): is the force file this trial's?",
     "Implausible measurement in a.csv: measured force x lever arm is 1.96 times the contact "
     "torque the robot's drive model gives from the encoder and the motor torque over the "
     "impact at 1.234 s; accepted 1/1.5 to 1.5: check force, the lever arm and the pairing "
     "of the files; weak alignment: the force and the model contact torque correlate at "
     "only 0.620 (below 0.8): is the force file this trial's?."),
    ('recording', 'recording_incomplete',
     "recording incomplete: b.csv: the file is truncated and only its intact part was read: "
     "what followed the cut (a re-impact, the force after 0.5 s) is not known, so the trial "
     "supports no verdict; record it again; the recording ends 0.200 s after the first "
     "contact's onset at 0.800 s, less than the 0.6 s in which a re-impact comes: a later "
     "contact may be missing; record until the link rests",
     "Recording incomplete: b.csv: the file is truncated and only its intact part was read: "
     "what followed the cut (a re-impact, the force after 0.5 s) is not known, so the trial "
     "supports no verdict; record it again; the recording ends 0.200 s after the first "
     "contact's onset at 0.800 s, less than the 0.6 s in which a re-impact comes: a later "
     "contact may be missing; record until the link rests."),
    ('na', 'trial_not_assessed',
     f'trials not assessed: t0.mcap ({NONE}); t1.mcap (a check could not be made); t2.mcap '
     f'({NONE}); t3.mcap (a check could not be made); t4.mcap ({NONE}); t5.mcap (a check '
     f'could not be made); t6.mcap ({NONE}); t7.mcap (a check could not be made); t8.mcap '
     f'({NONE}); t9.mcap (a check could not be made); and 2 more; a trial that demonstrates '
     'nothing might have failed, as a missing one might, so the campaign cannot pass',
     f'Trials not assessed: t0.mcap ({NONE}); t1.mcap (a check could not be made); t2.mcap '
     f'({NONE}); t3.mcap (a check could not be made); t4.mcap ({NONE}); t5.mcap (a check '
     f'could not be made); t6.mcap ({NONE}); t7.mcap (a check could not be made); t8.mcap '
     f'({NONE}); t9.mcap (a check could not be made); and 2 more; a trial that demonstrates '
     'nothing might have failed, as a missing one might, so the campaign cannot pass.'),
    ('mismatch', 'model_mismatch',
     'model mismatch in 4 of 5 trials (id0.3, id0.12, id0.5, ...): in free motion the '
     'HOSM estimate stays up to 50 % of the impact peaks away from zero (threshold 5 %): '
     'the actuator or friction parameters (gear ratio, reflected inertia, friction, '
     "gravity torque, torque constant) probably do not match the hardware; the campaign's "
     'parameters must describe the tested actuator before it can pass',
     "The robot's parameters used in the analysis do not describe the tested robot (in 4 "
     'of 5 trials): the campaign cannot pass until they do.'),
    ('mismatch1', 'model_mismatch',
     'model mismatch in 1 of 1 trials (id0.3): in free motion the HOSM estimate stays up '
     'to 30 % of the impact peaks away from zero (threshold 5 %): the actuator or '
     'friction parameters (gear ratio, reflected inertia, friction, gravity torque, '
     "torque constant) probably do not match the hardware; the campaign's parameters must "
     'describe the tested actuator before it can pass',
     "The robot's parameters used in the analysis do not describe the tested robot (in 1 "
     'of 1 trials): the campaign cannot pass until they do.'),
    ('ratio', 'force_model_ratio_off',
     "the measured force is 0.812 times what the actuator's model (Eq. 16, from the "
     'encoder and the motor torque) gives, on average over 5 trials (sd 0.012); accepted '
     "0.85 to 1.15: check the force device's calibration and unit, the lever arm and the "
     'actuator parameters',
     "The measured forces do not agree with the forces expected from the robot's drive "
     '(on average 0.812 times, accepted 0.85 to 1.15): the calibration and unit of the '
     "force measuring device, the lever arm and the robot's parameters must be checked "
     'before the campaign can pass.'),
    ('filter', 'force_filter_lowers_peak',
     'the force filter chosen in campaign.toml lowers peaks by more than 2 % in 7 '
     'trial(s) (f0.csv, f1.csv, f2.csv, f3.csv, f4.csv and 2 more): a filtered peak under '
     'the limit does not show the contact is; raise force_filter_cutoff_hz or set '
     'force_filter = "none"',
     'The force filter applied lowers the peak forces by more than the accepted amount '
     '(f0.csv, f1.csv, f2.csv, f3.csv, f4.csv and 2 more): a filtered peak under the '
     'limit does not show that the contact is under it, so the campaign cannot pass on '
     'these peaks.'),
    ('filter', 'force_filter_cutoff_too_low',
     "the force filter chosen in campaign.toml has a cut-off below what the impacts' "
     'duration needs in 7 trial(s) (f0.csv, f1.csv, f2.csv, f3.csv, f4.csv and 2 more): a '
     'filtered peak under the limit does not show the contact is; raise '
     'force_filter_cutoff_hz or set force_filter = "none"',
     "The force filter applied has a cut-off frequency too low for the impacts' duration "
     '(f0.csv, f1.csv, f2.csv, f3.csv, f4.csv and 2 more): a filtered peak under the '
     'limit does not show that the contact is under it, so the campaign cannot pass on '
     'these peaks.'),
    ('filter', 'force_filter_hides_exceedance',
     'the force filter chosen in campaign.toml brings a recorded peak above the limit '
     'under it in 1 trial(s) (h.csv): a filtered peak under the limit does not show the '
     'contact is; raise force_filter_cutoff_hz or set force_filter = "none"',
     'The force filter applied brings a recorded peak above the limit under it (h.csv): a '
     'filtered peak under the limit does not show that the contact is under it, so the '
     'campaign cannot pass on these peaks.'),
    ('u_none', 'measurement_uncertainty_not_stated',
     'measurement uncertainty not stated: guarded acceptance judges each force plus the '
     "device's expanded uncertainty U against its limit, and the campaign gives no U for "
     'the force measuring device (state U, or U = 0 with the reason), so it cannot pass',
     'The measurement uncertainty of the force measuring device is not stated: the '
     'decision rule judges each force plus its expanded uncertainty against the limit, so '
     'the campaign cannot pass without it.'),
    ('u_zero', 'measurement_uncertainty_not_stated',
     'measurement uncertainty stated as U = 0 without a reason: guarded acceptance then '
     'has no guard band; the lab must say why U = 0 (campaign.toml [device] '
     'force_uncertainty_reason) before the campaign can pass',
     'The measurement uncertainty is stated as zero without a reason: the decision rule '
     'then has no guard band, so the campaign cannot pass until the lab states why.'),
    ('shared', 'shared_pressure_map',
     'one pressure map (map.csv) is used by trials at 1000, 2000 rpm (s1000.0.csv, '
     's2000.0.csv): a map shows one contact, so the pressure at the other speeds is not '
     'measured',
     'One pressure map (map.csv) is used by trials at 1000, 2000 rpm (s1000.0.csv, '
     's2000.0.csv): a map shows one contact, so the pressure at the other speeds is not '
     'measured.'),
]


def test_every_kind_words_as_before() -> None:
    """Each blocker the analysis builds prints, in the terminal/report and on the certificate,
    exactly the sentence its message held before (the expected strings are main's output)."""
    got = [(name, b.kind, blocker_words(b), certificate_blocker(b))
           for name, blockers in cases() for b in blockers]
    assert got == EXPECTED


def test_kinds_published_and_worded() -> None:
    """Every kind has a published meaning (the schema's oneOf) and words, and the cases above
    cover all of them but duplicate_recording (its own test builds one recording twice)."""
    assert set(WORDS) == set(BLOCKER_KINDS)
    assert {k for _, k, _, _ in EXPECTED} == set(BLOCKER_KINDS) - {"duplicate_recording"}


#: tests/csv_campaign's blockers and certificate lines, as main printed them.
CSV_CAMPAIGN = [
    ('speed_not_determined',
     'maximum permissible speed not determined for Skull and forehead: the highest-peak '
     'line (first impact and re-impacts) fails the lack-of-fit test, so no line bounds '
     'the re-impacts between tested speeds: the speed stands only on tested speeds at or '
     "below the first-impact line's 499 rpm; no such tested speed meets the one-sample "
     'tolerance bound'),
    ('speed_not_determined',
     'maximum permissible speed not determined for Abdomen: no straight line describes '
     'these data: the line with intercept fails the lack-of-fit test at 0.1 (p = 0.0485), '
     'and the line through the origin, a special case of it, cannot rescue it; so no '
     'permissible speed is given from a line; test at more speeds or model the curvature'),
    ('no_operating_speed',
     'no operating speed given (campaign.toml [application] operating_speed_rpm or '
     'operating_contact_speed): characterised, not validated; permissible speeds: Skull '
     'and forehead maximum permissible speed not determined; Chest permissible up to 2970 '
     'rpm; Abdomen maximum permissible speed not determined'),
    ('certificate',
     'Maximum permissible speed not determined for Skull and forehead: the highest-peak '
     'line (first impact and re-impacts) fails the lack-of-fit test, so no line bounds '
     'the re-impacts between tested speeds: the speed stands only on tested speeds at or '
     "below the first-impact line's 499 rpm; no such tested speed meets the one-sample "
     'tolerance bound.'),
    ('certificate',
     'Maximum permissible speed not determined for Abdomen: no straight line describes '
     'these data: the line with intercept fails the lack-of-fit test at 0.1 (p = 0.0485), '
     'and the line through the origin, a special case of it, cannot rescue it; so no '
     'permissible speed is given from a line; test at more speeds or model the curvature.'),
    ('certificate',
     'No operating speed of the application was given: the campaign characterises the '
     'maximum permissible speeds (Skull and forehead maximum permissible speed not '
     'determined; Chest permissible up to 2970 rpm; Abdomen maximum permissible speed not '
     'determined), it validates no application.'),
]


def test_csv_campaign_words_as_before() -> None:
    """The committed CSV campaign (characterised, two regions without a speed): its three
    blockers' words and certificate lines are main's, byte for byte."""
    analysis = analyze(REPO / "tests" / "csv_campaign")
    with speed_axis.using(analysis.speed_axis):
        got = [(b.kind, blocker_words(b)) for b in analysis.overall.blockers]
        got += [("certificate", c) for c in certificate_blockers(analysis.overall.blockers)]
    assert got == CSV_CAMPAIGN


#: The kinds whose certificate line the certificate words itself, from the fields.
REWORDED = ("missing_trial", "rejected_input", "no_operating_speed",
            "measurement_uncertainty_not_stated", "force_model_ratio_off", "model_mismatch",
            "force_filter_lowers_peak", "force_filter_cutoff_too_low",
            "force_filter_hides_exceedance")


def test_certificate_does_not_read_the_lab_sentence(monkeypatch: pytest.MonkeyPatch) -> None:
    """Rewording the lab's sentence of a kind the certificate words itself changes the
    terminal/report words but not the certificate's line: its file names, counts and ratio
    come from the blocker's fields, not out of the sentence (as regular expressions did)."""
    blockers = [b for _, group in cases() for b in group if b.kind in REWORDED]
    assert {b.kind for b in blockers} == set(REWORDED)
    before = [certificate_blocker(b) for b in blockers]
    for kind in REWORDED:
        monkeypatch.setitem(WORDS, kind, lambda b: "reworded: 99 of 99 trials (x.csv)")
    assert all(blocker_words(b) == "reworded: 99 of 99 trials (x.csv)" for b in blockers)
    assert [certificate_blocker(b) for b in blockers] == before


def test_certificate_follows_the_fields() -> None:
    """The certificate line changes with the fields it is built from: another file, count or
    ratio prints in it."""
    missing = Blocker("missing_trial", files=("hand_r9.csv",))
    assert certificate_blocker(missing).startswith("Trial missing: hand_r9.csv is listed")
    mismatch = Blocker("model_mismatch", trials=("a",), count=7, of=9, value=0.4, threshold=0.2)
    assert "(in 7 of 9 trials)" in certificate_blocker(mismatch)
    ratio = ForceModelRatio(n=3, mean=1.5, std=0.1, minimum=1.4, maximum=1.6, tolerance=0.2,
                            within=False)
    assert "(on average 1.500 times, accepted 0.80 to 1.20)" in certificate_blocker(
        Blocker("force_model_ratio_off", ratio=ratio))


def _every_field() -> Blocker:
    bound = SpeedBound("not determined", None, (SpeedReason(
        "lack_of_fit_failed", alpha=0.1, p_value=0.0123),))
    return Blocker("few_repetitions", files=("a.csv", "b.csv"), details=("x", ""),
                   regions=("Chest",), trials=("t1",), speed=bound,
                   speeds=(SpeedBound("bounded", 2970.0),), at_speeds=(1000.0, 2500.0),
                   repetitions=(2, 1), needed=3, count=4, of=5, value=0.5, threshold=0.25,
                   ratio=ForceModelRatio(n=3, mean=0.8, std=0.01, minimum=0.79, maximum=0.81,
                                         tolerance=0.15, within=False),
                   status="not stated", correlations=(0.9999999,), byte_equal=(True,),
                   flags=(PlausibilityFlag("tare_offset", 12.5, 9.0, force=180.0),
                          PlausibilityFlag("record_conflict", None, None, detail="a row")))


def test_blocker_round_trip() -> None:
    """A blocker with every field set is read back from its metrics.json form unchanged, and
    its form holds no sentence (no ``message`` key)."""
    blocker = _every_field()
    data = blocker.to_dict()
    assert "message" not in data and Blocker.from_dict(data) == blocker
    assert blocker_words(Blocker.from_dict(data)) == blocker_words(blocker)


def test_schema_publishes_the_kinds() -> None:
    """metrics.schema.json names each kind with its meaning, and a blocker's fields."""
    import json
    schema = json.loads((REPO / "iso15066_report" / "metrics.schema.json").read_text("utf-8"))
    blocker = schema["$defs"]["Blocker"]
    assert [c["const"] for c in blocker["properties"]["kind"]["oneOf"]] == list(BLOCKER_KINDS)
    assert set(blocker["properties"]) == {f.name for f in dataclasses.fields(Blocker)}
    assert "message" not in blocker["properties"]
