"""Does a trial's recording cover the contact and what follows it?

A recording that stops early hides what the controller does after the first contact: on the
sample's skull the failing contact is the re-impact, 0.53 s after the first onset at 500 rpm;
cut after the first impact, the 500 rpm trials passed and lifted the skull from 400 to 645 rpm.
So a trial can only support a PASS (and a speed) when

- its file was read whole: a truncated MCAP whose intact part was salvaged
  (:attr:`~iso15066_report.io.recordings.trial.Trial.salvaged`) is ``recording_salvaged``, wherever
  the cut lies (what was lost is not known);
- both records (control, and force on the control clock) go on at least
  :data:`MIN_RECORD_AFTER_ONSET` after the first impact's onset: else ``recording_short``.

A record that ends inside a contact within 0.5 s of its onset has not measured the force
after 0.5 s: that check, and so the trial, is NOT ASSESSED already (trial analysis).

Either finding is a :class:`~iso15066_report.assessment.record.PlausibilityFlag`: the trial's passing
checks become NOT ASSESSED (a FAIL stays a FAIL), so it leaves the fit and keeps the campaign
from a PASS (blocker ``recording_incomplete``). Any NOT ASSESSED trial, whatever the reason,
caps the region's speed below its own speed (:func:`cap_at_unassessed_trials`), as a missing
trial does, and one without a finding of its own is a blocker ``trial_not_assessed``
(:func:`not_assessed_blockers`): like a missing trial, it might have failed.

Why 0.6 s. The re-impact is what an early end hides; it comes when the impedance controller
has brought the rebounding link back to the pad. In the sample (sample_logs) and the CSV
campaign (tests/csv_campaign) the skull's re-impact starts 0.475 to 0.55 s after the first
onset at 400 to 3000 rpm (0.69 s at 300 rpm, whose re-impacts are far below the limit); over
every region the first re-impact starts 0.30 to 0.93 s after it. The twin, like a lab
following the README, stops logging 0.8 s after the reference reaches the pad, once the link
is off it: its records end 0.66 to 2.0 s after the first onset. 0.6 s covers the skull's
re-impact where it decides the verdict and flags no clean trial of either campaign (the
shortest, 0.66 s, keeps 0.06 s). A lab that wants later re-impacts covered records longer:
the rule is a floor, not the recommendation (record until the link rests).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from ...io.recordings.trial import Trial
from ...defaults import DEFAULT_CONFIDENCE, DEFAULT_COVERAGE
from ..record import NOT_ASSESSED, Blocker, PlausibilityFlag, SpeedBound, SpeedReason, TrialResult
from ..bounds.speed_basis import provisional
from ..bounds.tested_cap import cap_at_tested_speed

#: [s] shortest record after the first impact's onset that supports a verdict (module doc).
MIN_RECORD_AFTER_ONSET = 0.6
RECORDING_SALVAGED = "recording_salvaged"
RECORDING_SHORT = "recording_short"
#: The flag kinds of this module; their blocker is ``recording_incomplete``, not implausible.
RECORDING_KINDS = frozenset({RECORDING_SALVAGED, RECORDING_SHORT})
RECORDING_INCOMPLETE = "recording_incomplete"
TRIAL_NOT_ASSESSED = "trial_not_assessed"


def recorded_after(trial: Trial, onset_time: float) -> float:
    """[s] how long both records go on after ``onset_time`` (control clock): the earlier of
    the control record's end and the force record's end on the control clock."""
    offset = 0.0 if trial.clock_offset is None else float(trial.clock_offset)
    end = min(float(trial.t[-1]), float(trial.force_t[-1]) + offset)
    return end - onset_time


def recording_flags(trial: Trial, first_onset: float | None) -> tuple[PlausibilityFlag, ...]:
    """The findings of this module for one trial; ``first_onset`` [s, control clock] of its
    first impact (None: no impact, nothing to cover)."""
    flags = []
    if trial.salvaged:
        flags.append(PlausibilityFlag(RECORDING_SALVAGED, None, None))
    if first_onset is not None:
        after = recorded_after(trial, first_onset)
        if after < MIN_RECORD_AFTER_ONSET:
            flags.append(PlausibilityFlag(RECORDING_SHORT, after, MIN_RECORD_AFTER_ONSET,
                                          time=float(first_onset)))
    return tuple(flags)


def recording_blockers(trials: Sequence[TrialResult]) -> tuple[Blocker, ...]:
    """One ``recording_incomplete`` blocker per trial with a finding of this module, carrying
    those flags."""
    out = []
    for t in trials:
        mine = tuple(f for f in t.flags if f.kind in RECORDING_KINDS)
        if mine:
            out.append(Blocker(RECORDING_INCOMPLETE, files=(t.source_file,), flags=mine))
    return tuple(out)


def not_assessed_blockers(trials: Sequence[TrialResult]) -> tuple[Blocker, ...]:
    """One ``trial_not_assessed`` blocker naming the NOT ASSESSED trials that carry no flag
    (a flagged trial has its own blocker): no impact found, a check that could not be made.

    >>> from types import SimpleNamespace as T
    >>> from iso15066_report.assessment.record import CheckReason
    >>> none = CheckReason("no_impact_detected", threshold=1.5, min_duration=0.01)
    >>> b = not_assessed_blockers([T(verdict="NOT ASSESSED", flags=(), source_file="a.mcap",
    ...                              reason=none)])[0]
    >>> b.files, [r.code for r in b.trial_reasons]
    (('a.mcap',), ['no_impact_detected'])
    """
    rows = [t for t in trials if t.verdict == NOT_ASSESSED and not t.flags]
    if not rows:
        return ()
    return (Blocker(TRIAL_NOT_ASSESSED, files=tuple(t.source_file for t in rows),
                    trial_reasons=tuple(t.reason for t in rows)),)


def cap_at_unassessed_trials(permissible: SpeedBound, trials: Sequence[TrialResult],
                             limit: float = math.inf, coverage: float = DEFAULT_COVERAGE,
                             confidence: float = DEFAULT_CONFIDENCE) -> SpeedBound:
    """The permissible speed when trials of the region are NOT ASSESSED (a recording cut
    short, an implausible measurement, a check that could not be made): such a trial might
    have failed, so it caps the speed as a missing one does
    (:func:`~.speed_basis.cap_at_missing_trials`): at or above the lowest speed v_n of such a
    trial, the speed drops to the highest tested speed below v_n where every assessed trial
    passes and the one-sample tolerance bound of their highest peaks is at or under ``limit``
    [N] (:func:`~.tested_cap.cap_at_tested_speed`; "not determined" when there is none).
    Marked provisional either way.

    >>> from types import SimpleNamespace as T
    >>> rows = [T(speed_rpm=s, verdict=v, source_file=f"s{s:g}_{v}", peak_force=f) for s, v, f in
    ...         ((400.0, "PASS", 100.0), (400.0, "PASS", 101.0), (500.0, "PASS", 120.0),
    ...          (500.0, "NOT ASSESSED", 0.0))]
    >>> capped = cap_at_unassessed_trials(SpeedBound("bounded", 645.0), rows)
    >>> capped.speed_rpm, capped.provisional
    (400.0, True)
    >>> cap_at_unassessed_trials(SpeedBound("bounded", 450.0), rows).speed_rpm
    450.0
    """
    unassessed = [t for t in trials if t.verdict == NOT_ASSESSED]
    if not unassessed or permissible.speed_rpm is None:
        return permissible
    lowest = min(t.speed_rpm for t in unassessed)
    names = tuple(sorted(t.source_file for t in unassessed if t.speed_rpm == lowest)[:5])
    if permissible.speed_rpm < lowest:
        return provisional(permissible, SpeedReason("unassessed_trials", speed_rpm=lowest,
                                                    names=names))
    assessed = [t for t in trials if t.verdict != NOT_ASSESSED]
    cap = cap_at_tested_speed(lowest, assessed, limit, coverage, confidence,
                              reason="unassessed_trial")
    cap = dataclasses.replace(cap, response=permissible.response, provisional=True)
    why = SpeedReason("unassessed_trial_cap", speed_rpm=lowest, names=names,
                      line_speed_rpm=permissible.speed_rpm, cap=cap)
    return dataclasses.replace(cap, reasons=(*permissible.reasons, why))
