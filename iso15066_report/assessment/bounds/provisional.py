"""Speeds that stand on incomplete data: marked provisional, never printed as established.

A permissible speed is established only by a complete campaign. Two ways it is not:

- a trial listed in campaign.toml ``[trials]`` was not analysed (the file absent or rejected):
  it might have failed, so the region's speed is capped below its speed
  (:func:`~.speed_basis.cap_at_missing_trials`, in the region's assessment) and provisional;
  :func:`unanalysed_by_region` attributes each such file to its (actuator, body region)
  through its ``[trials]`` row;
- a blocker concerns the region's data without removing a trial (:func:`data_concerns`): an
  implausible measurement or a force-filter finding on one of its trials, a flagged
  free-motion residual (model mismatch), its pressure not assessed, or a rejected file that
  ``[trials]`` does not list (its region is unknown: it may be any region's trial). The speed
  keeps its number (the verdict rules are unchanged) but is provisional, a reason says why.

The campaign's maximum is provisional when any assessed region's speed is, or when the
campaign is INCOMPLETE whatever the reason (:func:`label_maximum`): a speed printed beside
INCOMPLETE is never worded as a PASS's established one.
"""

from __future__ import annotations

import dataclasses
from typing import Iterable, Sequence

from ...io.campaign.discover import ListedTrial
from ..record import (INCOMPLETE, NOT_ASSESSED, OverallResult, RegionResult, SpeedReason,
                      TrialResult)
from .recording_coverage import RECORDING_KINDS
from .speed_basis import provisional


def unanalysed_by_region(listed: Iterable[ListedTrial | None]
                         ) -> dict[tuple[str | None, str], tuple[tuple[str, float], ...]]:
    """(actuator, body region) -> ((file, speed [rpm]), ...) of the listed trials that were not
    analysed; ``None`` entries (files ``[trials]`` does not list) are left out.

    >>> unanalysed_by_region([ListedTrial("s_r2.mcap", "skull_and_forehead", 400.0, None), None])
    {(None, 'skull_and_forehead'): (('s_r2.mcap', 400.0),)}
    """
    out: dict[tuple[str | None, str], list[tuple[str, float]]] = {}
    for row in listed:
        if row is not None:
            out.setdefault((row.actuator, row.body_region), []).append((row.file, row.speed_rpm))
    return {key: tuple(sorted(rows)) for key, rows in out.items()}


def data_concerns(region: RegionResult, trials: Sequence[TrialResult],
                  unlisted_rejected: Sequence[str] = ()) -> tuple[SpeedReason, ...]:
    """Why ``region``'s data are incomplete or untrusted, one reason each (empty: none).

    ``trials`` are the region's trial rows; ``unlisted_rejected`` the rejected files that
    campaign.toml ``[trials]`` does not list (their region is unknown).
    """
    out = []
    implausible = tuple(t.source_file for t in trials
                        if any(getattr(f, "kind", "") not in RECORDING_KINDS for f in t.flags))
    cut_short = tuple(t.source_file for t in trials
                      if any(getattr(f, "kind", "") in RECORDING_KINDS for f in t.flags))
    if cut_short:
        out.append(SpeedReason("recording_incomplete", names=cut_short))
    if implausible:
        out.append(SpeedReason("implausible_measurement", names=implausible))
    filtered = tuple(t.source_file for t in trials if t.force_filter_findings)
    if filtered:
        out.append(SpeedReason("force_filter_findings", names=filtered))
    mismatch = tuple(t.source_file for t in trials if t.free_motion is not None
                     and t.free_motion.flagged)
    if mismatch:
        out.append(SpeedReason("model_mismatch", names=mismatch))
    if region.verdict != NOT_ASSESSED and region.pressure_verdict == NOT_ASSESSED:
        out.append(SpeedReason("pressure_not_assessed"))
    if unlisted_rejected:
        out.append(SpeedReason("unlisted_rejected_files", names=tuple(unlisted_rejected)))
    return tuple(out)


def mark_regions(regions: Sequence[RegionResult], trials: Sequence[TrialResult],
                 unlisted_rejected: Sequence[str] = ()) -> list[RegionResult]:
    """``regions`` with each assessed region's permissible speed marked provisional for its
    :func:`data_concerns` (the number and the verdict unchanged)."""
    out = []
    for region in regions:
        rows = [t for t in trials
                if t.body_region == region.key and t.actuator == region.actuator]
        concerns = data_concerns(region, rows, unlisted_rejected)
        if region.verdict == NOT_ASSESSED or not concerns:
            out.append(region)
            continue
        bound = region.permissible_speed
        for why in concerns:
            bound = provisional(bound, why)
        out.append(dataclasses.replace(region, permissible_speed=bound))
    return out


def label_maximum(overall: OverallResult, regions: Sequence[RegionResult],
                  verdict: str | None = None) -> OverallResult:
    """``overall`` marked :attr:`~OverallResult.provisional` when it gives a maximum and an
    assessed region's permissible speed is provisional, or the campaign's ``verdict`` (default
    ``overall.verdict``) is INCOMPLETE; ``provisional_reasons`` say which and why."""
    verdict = overall.verdict if verdict is None else verdict
    if overall.motor_speed_rpm is None:
        return overall
    shaky = tuple(r.name for r in regions
                  if r.verdict != NOT_ASSESSED and r.permissible_speed.provisional)
    reasons = []
    if shaky:
        reasons.append(SpeedReason("provisional_regions", names=shaky))
    if verdict == INCOMPLETE:
        reasons.append(SpeedReason("campaign_incomplete"))
    if not reasons:
        return overall
    return dataclasses.replace(overall, provisional=True, provisional_reasons=tuple(reasons))
