"""What a region's page of the engineering report (:mod:`.region_view`) and the certificate's
contact page (:mod:`.contact_page`) both show: the Table A.2 location(s) the trials were judged
at (:func:`location_rows`), the force limit the permissible speeds are derived against
(:func:`speed_force_limit_text`) and the pressure heat map (:func:`pressure_heat_map_figure`).
"""

from __future__ import annotations

from markupsafe import Markup

from ..assessment.record import RegionResult, TrialResult
from . import figures
from .view import Row, number


def location_rows(trials: tuple[TrialResult, ...] | list[TrialResult]) -> tuple[Row, ...]:
    """The Table A.2 location(s) the region's trials were judged at, with their pressure limit
    (and, once, why: named or the region's most conservative).

    Parameters
    ----------
    trials : sequence of TrialResult
        The region's trials.

    Returns
    -------
    tuple of Row
        (label, value) rows of a region's summary table, by location number: the location,
        then its quasi-static pressure limit when it has one.
    """
    seen: dict[int, TrialResult] = {}
    for t in trials:
        if t.location is not None and t.location not in seen:
            seen[t.location] = t
    rows: list[Row] = []
    for number_, t in sorted(seen.items()):
        limit = next((c.limit for c in t.pressures if c.name == "quasi-static pressure"), None)
        named = t.location_source == "named"
        rows.append(("Table A.2 location", f"{number_} {t.location_name}"
                     + ("" if named else " (most conservative)")))
        if limit is not None:
            rows.append((f"Quasi-static pressure limit ({number_})",
                         number(limit / 1e4, 0, "N/cm²")))
    return tuple(rows)


def speed_force_limit_text(region: RegionResult) -> str:
    """Which force limit the permissible speeds are derived against, and why.

    Parameters
    ----------
    region : RegionResult
        The region; its ``speed_limit_basis`` says which limit.

    Returns
    -------
    str
        The limit [N] and its kind: ``"130 N (transient limit)"``, or for the head under the
        quasi-static rule ``"130 N (quasi-static limit: head)"``.
    """
    limit = (region.speed_force_limit if region.speed_force_limit is not None
             else region.transient_force_limit)
    if region.speed_limit_basis == "quasi-static":
        return f"{number(limit, 0, 'N')} (quasi-static limit: head)"
    return f"{number(limit, 0, 'N')} (transient limit)"


def pressure_heat_map_figure(region: RegionResult,
                             trials: list[TrialResult] | tuple[TrialResult, ...],
                             index: int) -> Markup | None:
    """The region's pressure heat map as inline SVG, its colour scale marking the pressure
    limit the contact was judged at.

    Parameters
    ----------
    region : RegionResult
        The region; its ``pressure_heat_map`` names the trial the map is from.
    trials : sequence of TrialResult
        The region's trials (the mapped one's pressure check gives the limit [N/m^2], shown
        in N/cm^2).
    index : int
        The region's place in the report (the figure's id, ``pressure-INDEX``).

    Returns
    -------
    Markup or None
        The SVG; None when the region has no pressure map.
    """
    heat = region.pressure_heat_map
    if heat is None:
        return None
    row = next((t for t in trials if t.trial_id == heat.trial_id), None)
    check = next((c for c in row.pressures if c.name == "transient pressure"), None) \
        if row is not None else None
    limit = check.limit / 1e4 if check is not None and check.limit is not None else None
    return Markup(figures.pressure_heat_map_svg(
        figure_id=f"pressure-{index}", title=f"{region.name}: trial {heat.trial_id}",
        values=heat.values, cell_size_mm=heat.cell_size * 1e3, limit_n_per_cm2=limit,
        # The contact's pressure check (named "transient pressure") holds the limit it was
        # judged at: for the head under the default rule, the quasi-static one.
        limit_label=("quasi-static limit" if region.speed_limit_basis == "quasi-static"
                     else "transient limit")))
