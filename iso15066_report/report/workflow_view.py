"""The lab workflow on the title page and the terminal: which regions are
validations (with the statistical margin) and which characterisations, the worst contact point
of each body region that has several, and the one sentence on device-only trials. Selects and
formats what :class:`~iso15066_report.assessment.record.Analysis` holds; decides nothing.
"""

from __future__ import annotations

from ..assessment.record import Analysis, RegionResult
from .region_reasons import campaign_kind_words
from .verdict_reasons import validation_words
from .view import Row

#: Worst first: the order a region's contact points are summarised in.
_SEVERITY = {"FAIL": 0, "INCOMPLETE": 1, "NOT ASSESSED": 2, "CHARACTERISED": 3, "PASS": 4}


def workflow_rows(analysis: Analysis) -> tuple[Row, ...]:
    """Every row of this module, in the title page's order."""
    return (campaign_kind_rows(analysis) + contact_point_summary_rows(analysis)
            + motor_signal_rows(analysis))


def campaign_kind_rows(analysis: Analysis) -> tuple[Row, ...]:
    """Each validated region's result with its statistical margin; in a mixed
    campaign also why each other region is a characterisation."""
    assessed = [r for r in analysis.regions if r.verdict != "NOT ASSESSED"]
    if not any(r.validation is not None for r in assessed):
        return ()
    return tuple((f"Validation, {r.name}", validation_words(r.validation)) if r.validation is not None
                 else (f"Characterisation, {r.name}", campaign_kind_words(r.campaign_kind_reason))
                 for r in assessed)


def _worst(points: list[RegionResult]) -> RegionResult:
    """The worst contact point: the most severe verdict, then the least margin to the limit
    (the highest peak force relative to the region's transient limit)."""
    return min(points, key=lambda r: (_SEVERITY.get(r.verdict, 2),
                                      -r.max_peak_force / r.transient_force_limit))


def contact_point_summary_rows(analysis: Analysis) -> tuple[Row, ...]:
    """Per body region (and actuator) with named contact points, the worst of them: the
    per-region view as a summary."""
    groups: dict[tuple[str, str | None], list[RegionResult]] = {}
    for region in analysis.regions:
        if region.contact_point is not None and region.verdict != "NOT ASSESSED":
            groups.setdefault((region.key, region.actuator), []).append(region)
    rows: list[Row] = []
    for points in groups.values():
        worst = _worst(points)
        label = worst.name.replace(f", contact point {worst.contact_point}", "")
        rows.append((f"Worst contact point, {label}",
                     f"{worst.contact_point}: {worst.verdict} (of {len(points)} contact "
                     f"point{'s' if len(points) > 1 else ''}; highest peak "
                     f"{worst.max_peak_force:.1f} N)"))
    return tuple(rows)


def motor_signal_rows(analysis: Analysis) -> tuple[Row, ...]:
    """Said once: device-only trials (the measuring device's force and pressure,
    no control log) have their verdict, but no observer comparison, free-motion check or
    clock alignment."""
    device_only = [t for t in analysis.trials if not t.motor_signals]
    if not device_only:
        return ()
    share = ("every trial records" if len(device_only) == len(analysis.trials) else
             f"{len(device_only)} of {len(analysis.trials)} trials record")
    return (("Observer comparison, free-motion check, clock alignment",
             f"not assessed: no motor signals ({share} only the measuring device's "
             "force and pressure; the verdict stands on them)"),)
