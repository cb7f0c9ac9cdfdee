"""The limit checks of one trial's contacts.

What a trial is judged against (:func:`contact_judging`): its Table A.2 location (the region's
most conservative one when the trial names none; head regions at the limit the permissible
speed is derived against), the decision rule with the device's expanded uncertainty as guard
band, the energy-model correction of the measured force, and the pressure input (a pressure
map's smoothed peak, a measured peak pressure, or force over a contact area). Then the checks
of each impact (:func:`impact_checks`: transient and quasi-static force, the pressure from a
contact area) and of the trial (:func:`trial_checks`: the worst of its impacts, the pressure of
a map or a measured peak once per trial, the verdict; NOT ASSESSED without any impact,
:func:`no_impact_checks`). The trial's checks are computed straight into its
:class:`~iso15066_report.assessment.record.TrialResult` (with its margin and where its limits
and pressure come from), so a check field is declared once, on the record.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal, Sequence

from ..impacts import metrics
from ...errors import CampaignConfigError, UnknownBodyRegionError
from ...io.recordings.pressure_map import PressureMap
from ..impacts.pressure_figures import pressure_map_figures
from ...io.recordings.trial import Trial
from ..record import (NOT_ASSESSED, AnalysisSettings, Check, CheckReason, DeviceInfo,
                      ImpactResult, PressureMapResult, PressureSource, TrialResult)
from ...core.standard.iso import BodyArea, BodyRegion
from ..verdicts.lab_rules import correction_reasons, energy_model_correction
from ..impacts.limit_checks import (CONTACT_ENDED, QUASI_STATIC_FORCE, TRANSIENT_FORCE,
                                    combine_checks, force_check, judged_area, not_assessed_check,
                                    pressure_checks, resolve_location, worst_check)


@dataclass(frozen=True)
class ContactJudging:
    """What one trial's contacts are judged against (:func:`contact_judging`).

    Attributes
    ----------
    area : BodyArea
        The Table A.2 location whose limits apply (head regions: at the limit the permissible
        speed is derived against).
    location_source : str
        Why this location: ``"named"`` by the trial, or ``"most_conservative"`` of the region
        when the trial names none.
    head_reasons : tuple of CheckReason
        The head rule's reason on each transient check (none elsewhere).
    rule : str
        The decision rule of ILAC-G8:2019.
    device : DeviceInfo
        The measuring device: its expanded uncertainties are the guard band.
    correction : float
        [-] the energy-model correction factor of the measured force (1: none).
    map_figures : PressureMapResult or None
        The figures of the trial's pressure map.
    peak_pressure : float or None
        [Pa] the trial's peak pressure, from its map or ``[trials] peak_pressure``.
    contact_area : float or None
        [m^2] the area the pressure is the force over (only without a peak pressure).
    pressure_source : str
        Where the pressure comes from, a
        :data:`~iso15066_report.assessment.record.trial.PressureSource` code (empty: no pressure
        input).
    """

    area: BodyArea
    location_source: Literal["named", "most_conservative"]
    head_reasons: tuple[CheckReason, ...]
    rule: str
    device: DeviceInfo
    correction: float
    map_figures: PressureMapResult | None
    peak_pressure: float | None
    contact_area: float | None
    pressure_source: PressureSource

    @property
    def pressure_reasons(self) -> tuple[CheckReason, ...]:
        """The pressure checks' reason: the pressure source as a :class:`CheckReason` (none
        without a pressure input)."""
        if not self.pressure_source:
            return ()
        if self.pressure_source == "pressure_map" and self.map_figures is not None:
            return (CheckReason("pressure_map", file=self.map_figures.file),)
        return (CheckReason(self.pressure_source),)


def contact_judging(trial: Trial, region: BodyRegion, settings: AnalysisSettings,
                    device: DeviceInfo, pressure_map: PressureMap | None) -> ContactJudging:
    """The location, decision rule, correction and pressure input of ``trial``'s checks.

    Raises
    ------
    CampaignConfigError
        The trial names a location its body region does not have.
    """
    try:
        area, location_source = resolve_location(region, trial.meta.location)
    except UnknownBodyRegionError as error:
        raise CampaignConfigError(f"{trial.meta.source_file}: {error}") from None
    # Head regions: the checks use the same (quasi-static) limit as the permissible speed.
    area, head_reasons = judged_area(region, area, settings.head_transient_limit)
    rule = settings.decision_rule
    correction = energy_model_correction(region, device, settings.energy_model_correction)
    map_figures = (pressure_map_figures(pressure_map, settings.pressure_smoothing_area)
                   if pressure_map is not None else None)
    if map_figures is not None:
        peak_pressure: float | None = map_figures.smoothed_peak
        pressure_source: PressureSource = "pressure_map"
    elif trial.meta.peak_pressure is not None:
        peak_pressure, pressure_source = trial.meta.peak_pressure, "measured_peak_pressure"
    else:
        peak_pressure, pressure_source = None, ""
    contact_area = trial.meta.contact_area if peak_pressure is None else None
    if contact_area is not None:
        pressure_source = "force_over_contact_area"
    return ContactJudging(area=area, location_source=location_source,
                          head_reasons=head_reasons, rule=rule, device=device,
                          correction=correction, map_figures=map_figures,
                          peak_pressure=peak_pressure, contact_area=contact_area,
                          pressure_source=pressure_source)


def impact_checks(judging: ContactJudging, impact: metrics.Impact, quasi_static: float | None,
                  force_samples: int) -> tuple[Check, Check, tuple[Check, ...]]:
    """The transient force, quasi-static force and (from a contact area) pressure checks of
    one impact.

    Parameters
    ----------
    judging : ContactJudging
        What the trial's contacts are judged against.
    impact : metrics.Impact
        The impact, as indices into the trial's force samples.
    quasi_static : float or None
        [N] the measured force more than 0.5 s after onset (None: the contact ended before).
    force_samples : int
        How many force samples the record holds (one ending in contact has not measured the
        force after 0.5 s).
    """
    area, correction, device, rule = (judging.area, judging.correction, judging.device,
                                      judging.rule)
    judged_peak = impact.peak_force * correction
    transient = force_check(TRANSIENT_FORCE, judged_peak, area.transient_force_limit,
                            reasons=correction_reasons(impact.peak_force, correction)
                            + judging.head_reasons,
                            uncertainty=device.force_u(judged_peak), rule=rule)
    qs_judged = None if quasi_static is None else quasi_static * correction
    # No force after 0.5 s passes only when the contact ended; a force record that ends
    # while still in contact has not measured it (a salvaged truncated file).
    measured_qs = quasi_static is not None or impact.end < force_samples - 1
    qs_reasons = (CONTACT_ENDED if measured_qs else
                  (CheckReason("record_ends_in_contact", duration=float(impact.duration)),))
    quasi = (force_check(QUASI_STATIC_FORCE, qs_judged, area.quasi_static_force_limit,
                         reasons=(correction_reasons(quasi_static, correction)
                                  if quasi_static is not None else qs_reasons),
                         uncertainty=device.force_u(qs_judged) if qs_judged is not None
                         else 0.0, rule=rule) if measured_qs else
             not_assessed_check(QUASI_STATIC_FORCE, area.quasi_static_force_limit, "N",
                                qs_reasons))
    # Per impact only from a contact area; a map or a peak pressure is one per trial.
    pressures: tuple[Check, ...] = ()
    if judging.contact_area is not None:
        pressures = pressure_checks(
            area, impact.peak_force / judging.contact_area,
            None if quasi_static is None else quasi_static / judging.contact_area,
            source=judging.pressure_reasons, quasi_static_reasons=qs_reasons,
            quasi_static_measured=measured_qs, uncertainty=device.pressure_u, rule=rule)
    return transient, quasi, pressures


def trial_checks(judging: ContactJudging, impacts: Sequence[ImpactResult], /,
                 **row: Any) -> TrialResult:
    """The row of a trial with impacts: the worst force check of its impacts; the pressure
    from a contact area at the highest forces, or the map's (or measured) peak once for the
    trial; the verdict of both. ``row``: the row's other fields (identity, rates, the
    observers' findings), as :class:`TrialResult` names them."""
    area, contact_area, peak_pressure = (judging.area, judging.contact_area,
                                         judging.peak_pressure)
    peak_force = max(i.peak_force for i in impacts)
    qs_values = [i.quasi_static_force for i in impacts if i.quasi_static_force is not None]
    quasi_static = max(qs_values) if qs_values else None
    transient = worst_check([i.transient for i in impacts], TRANSIENT_FORCE,
                            area.transient_force_limit, "N")
    quasi = worst_check([i.quasi_static for i in impacts], QUASI_STATIC_FORCE,
                        area.quasi_static_force_limit, "N")
    measured_qs = all(i.quasi_static.verdict != NOT_ASSESSED for i in impacts)
    if contact_area is not None:
        trial_peak: float | None = peak_force / contact_area
        trial_qs = None if quasi_static is None else quasi_static / contact_area
    else:
        # A map (or a measured peak) holds the highest pressure of the whole contact: the
        # same value is compared with the quasi-static limit when the contact lasted
        # beyond 0.5 s (conservative).
        trial_peak = peak_pressure
        trial_qs = None if quasi_static is None else peak_pressure
    pressures = pressure_checks(area, trial_peak, trial_qs, source=judging.pressure_reasons,
                                quasi_static_reasons=quasi.reasons,
                                quasi_static_measured=measured_qs,
                                uncertainty=judging.device.pressure_u, rule=judging.rule)
    force_verdict = combine_checks([combine_checks([i.transient.verdict,
                                                    i.quasi_static.verdict])
                                    for i in impacts])
    pressure_verdict = combine_checks([c.verdict for c in pressures])
    # Without any pressure input the verdict covers force only (pressure_verdict says
    # NOT ASSESSED, and the campaign cannot PASS); otherwise both.
    verdict = (combine_checks([force_verdict, pressure_verdict]) if judging.pressure_source
               else force_verdict)
    return _checked_row(judging, row, peak_force=peak_force, quasi_static_force=quasi_static,
                        transient=transient, quasi_static=quasi, pressures=pressures,
                        verdict=verdict, force_verdict=force_verdict,
                        pressure_verdict=pressure_verdict)


def no_impact_checks(judging: ContactJudging, peak_force: float, reason: CheckReason, /,
                     **row: Any) -> TrialResult:
    """The row of a trial without any impact: NOT ASSESSED (no contact happened, so it
    demonstrates nothing), ``reason`` saying why (the trial's and its checks');
    ``peak_force`` [N] of the whole record; ``row`` as in :func:`trial_checks`."""
    area = judging.area
    return _checked_row(
        judging, row, peak_force=peak_force, quasi_static_force=None,
        transient=not_assessed_check(TRANSIENT_FORCE, area.transient_force_limit, "N",
                                     (reason,)),
        quasi_static=not_assessed_check(QUASI_STATIC_FORCE, area.quasi_static_force_limit,
                                        "N", (reason,)),
        pressures=(), verdict=NOT_ASSESSED, force_verdict=NOT_ASSESSED,
        pressure_verdict=NOT_ASSESSED, reason=reason)


def _checked_row(judging: ContactJudging, row: dict[str, Any], *, peak_force: float,
                 transient: Check, **checks: Any) -> TrialResult:
    """The trial's :class:`TrialResult`: ``row``, the ``checks``, the margin [N] and [%] (after
    U under guarded acceptance: the transient check's; else the limit minus the peak force)
    and where the limits and the pressure come from (``judging``)."""
    area = judging.area
    limit = area.transient_force_limit
    margin = transient.margin if transient.margin is not None else limit - peak_force
    return TrialResult(**row, **checks, peak_force=peak_force, transient=transient,
                       margin=margin, margin_percent=100.0 * margin / limit,
                       location=area.number, location_name=area.name,
                       location_source=judging.location_source,
                       pressure_source=judging.pressure_source,
                       pressure_map=judging.map_figures)
