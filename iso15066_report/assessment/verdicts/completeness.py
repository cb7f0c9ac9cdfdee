"""What a PASS must have seen: every region the application names tested, every trial-like file
read, three repetitions at every speed the result stands on.

Each finding is a :class:`~iso15066_report.assessment.record.Blocker` (the campaign is INCOMPLETE, never
PASS):

- ``application_region_not_assessed``: campaign.toml ``[application.regions.X]`` gives an
  operating speed for a body region no assessed trial covers; the application's contact there
  is not validated, so the campaign cannot PASS on the other regions;
- ``unread_look_alike``: a file that looks like a trial is not read
  (:func:`iso15066_report.io.campaign.discover.skipped_files` decides which: in a subfolder, hidden,
  the suffix in other letters, half a CSV pair, a pressure map without its trial); a trial
  moved out of sight might have failed;
- ``few_repetitions``: in a region with an operating speed (validated, so the result can be
  a PASS), a tested speed at or below its permissible speed (the speeds the result says pass
  there) has fewer than :data:`~.lab_rules.MIN_REPETITIONS` assessed trials: with failing repetitions deleted, the one left can lift the cap of the failing
  trials (:func:`~.speed_basis.cap_at_failing_trials`).
"""

from __future__ import annotations

from collections import Counter
from typing import Iterable, Sequence

from ..record import NOT_ASSESSED, Blocker, RegionResult, SkippedInput, TrialResult
from ...core.standard.iso import BODY_REGIONS
from .lab_rules import MIN_REPETITIONS

APPLICATION_REGION_NOT_ASSESSED = "application_region_not_assessed"
UNREAD_LOOK_ALIKE = "unread_look_alike"
FEW_REPETITIONS = "few_repetitions"


def untested_application_regions(named: Iterable[str], regions: Sequence[RegionResult]
                                 ) -> tuple[Blocker, ...]:
    """One blocker per body region key in ``named`` (the ``[application.regions]`` keys) that
    no assessed region of ``regions`` covers (no trial, or none assessed).

    >>> untested_application_regions(["face"], [])[0].kind
    'application_region_not_assessed'
    """
    assessed = {r.key for r in regions if r.verdict != NOT_ASSESSED}
    out = []
    for key in named:
        if key in assessed:
            continue
        name = BODY_REGIONS[key].name if key in BODY_REGIONS else key
        out.append(Blocker(APPLICATION_REGION_NOT_ASSESSED, regions=(name,)))
    return tuple(out)


def unread_look_alike_blockers(skipped: Sequence[SkippedInput]) -> tuple[Blocker, ...]:
    """One ``unread_look_alike`` blocker naming the files that look like trials and are not
    read (empty when there are none), each with the reason it is not read.

    >>> unread_look_alike_blockers([SkippedInput("old/c_r1.mcap", "in a subfolder")])[0].files
    ('old/c_r1.mcap',)
    """
    if not skipped:
        return ()
    return (Blocker(UNREAD_LOOK_ALIKE, files=tuple(f.path for f in skipped),
                    details=tuple(f.reason for f in skipped)),)


def few_repetitions_blockers(regions: Sequence[RegionResult], trials: Sequence[TrialResult]
                             ) -> tuple[Blocker, ...]:
    """One ``few_repetitions`` blocker per validated region (one with an operating speed)
    with a tested speed at or below its permissible speed [rpm] that has fewer than
    :data:`MIN_REPETITIONS` assessed trials. A characterised region (no operating speed) keeps
    the campaign from a PASS already; its repetitions are flagged on its page."""
    out = []
    for region in regions:
        speed = region.permissible_speed.speed_rpm
        if (region.verdict == NOT_ASSESSED or speed is None
                or region.operating_speed_rpm is None):
            continue
        counts = Counter(t.speed_rpm for t in trials
                         if t.body_region == region.key and t.actuator == region.actuator
                         and t.verdict != NOT_ASSESSED and t.speed_rpm <= speed)
        short = sorted((s, n) for s, n in counts.items() if n < MIN_REPETITIONS)
        if not short:
            continue
        out.append(Blocker(FEW_REPETITIONS, regions=(region.name,),
                           speed=region.permissible_speed,
                           at_speeds=tuple(s for s, _ in short),
                           repetitions=tuple(n for _, n in short), needed=MIN_REPETITIONS))
    return tuple(out)
