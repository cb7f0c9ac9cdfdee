"""The report's section of one body region: limits, trials, fits, observer comparison.

Formats what :class:`~iso15066_report.assessment.record.RegionResult` holds (see :mod:`.assemble` for the
rest of the report); never fits or filters anything.
"""

from __future__ import annotations

from markupsafe import Markup

from ..core.standard import speed_axis
from ..assessment.impacts.force_filter import HALF_WIDTH_CYCLES, MAX_PEAK_REDUCTION
from ..assessment.impacts.force_filter import describe as describe_filter
from ..core.standard import iso
from ..assessment.record import Analysis, RegionResult, TrialResult
from . import figures
from .contact_figure import speed_figure
from .contact_rows import location_rows, pressure_heat_map_figure, speed_force_limit_text
from .method_view import coverage_line
from .verdict_reasons import verdict_words
from .trial_warnings import region_flags
from .observer_view import observer_caption, observer_notes, observer_rows
from .view import MISSING, NBSP, RegionView, Row, TrialRow, number, speed_number
from .text import cut, strip_controls
from .speed_words import (
    ENERGY_MODEL_NOT_AVAILABLE,
    PROVISIONAL_LEGEND,
    UNSUPPORTED_LEGEND,
    band_level,
    extrapolated_legend,
    one_sided_level,
    rule_words,
    speed,
    tolerance_words,
)
from .table_cells import (
    MODEL_NAMES,
    filter_cells,
    fit_row,
    pressure_cell,
    quasi_static_cell,
    reimpact_cell,
)
from .region_reasons import model_words, response_words
from .speed_reasons import note_words

ADVISED_AGAINST = (
    "Transient contact with the skull, forehead and face is not permissible (ISO/TS 15066 "
    "A.3.2): an operating speed on this contact point is not permissible unless the "
    "application prevents head contact by design; the numbers below are for information."
)


def speed_axis_note(trials) -> str:
    """What the fit's speed axis is, and which trials had no encoder."""
    if speed_axis.is_contact():  # a robot arm's contact speed, as the lab set it
        return ("The fit's speed is, per trial, the contact speed of the robot at the contact "
                "point in mm/s, as the campaign states it (campaign.toml [trials] "
                "speed_mm_s; no motor signals are recorded, so no encoder speed is compared "
                "and no actuator converts it). The permissible speed holds at the tested "
                "contact point and direction only.")
    lower = sum(1 for t in trials if t.contact_speed_rpm is not None
                and t.contact_speed_rpm < t.speed_rpm)
    without = sum(1 for t in trials if t.contact_speed_rpm is None)
    words = ("The fit's speed is, per trial, the lower of the commanded motor speed and the "
             "speed measured from the encoder over the last 20 ms before contact "
             "(conservative: where the motor ran slower than commanded, the force belongs to "
             "the lower speed, which steepens the line); more than 3 % apart is flagged, more "
             f"than 10 % not assessed; {lower} of {len(trials)} trials contacted below their "
             "commanded speed and are fitted at the measured one")
    if without:
        words += (f"; {without} trials have no encoder record (device only) and are fitted "
                  "at their commanded speed")
    return words + ". The permissible speed holds at the tested contact radius and direction only."


def region_view(analysis: Analysis, region: RegionResult, index: int) -> RegionView:
    """The report section of ``region`` (``index``: its position, for anchors and figure ids)."""
    trials = analysis.trials_in(region)
    speed_legend, fit_legend = _speed_legends(region, trials)
    return RegionView(
        # the section's anchor: one region per actuator shares the body region's key
        key=region.key if region.actuator is None else f"{region.key}-{index}",
        name=region.name,
        verdict=region.verdict,
        reason=(f"Verdict {region.verdict}: "
                f"{verdict_words(region.verdict_reason, region.validation)}"),
        notes=tuple(_region_notes(region, trials)),
        limit_rows=_limit_rows(region, trials),
        speed_rows=_speed_rows(analysis, region, trials),
        trials=_trial_rows(region, trials),
        fits=tuple(fit_row(f, f.model == region.chosen_model
                            and region.permissible_speed.status != "not determined")
                   for f in region.fits),
        fit_caption=_fit_caption(analysis, region, fit_legend),
        force_speed_svg=speed_figure(analysis, region, index),  # the certificate's figure
        observers=observer_rows(region.observers, analysis.parameters.observer.lowpass_cutoff),
        observer_caption=observer_caption(region.observers),
        observer_notes=observer_notes(region.observers),
        observer_svg=_observer_svg(region, index),
        speed_legend=speed_legend,
        basis=(f"Basis of the permissible speed: {tolerance_words(analysis)} of the chosen "
               f"model ({MODEL_NAMES[region.chosen_model]}): "
               f"{_sentence(model_words(region.chosen_model_reasons, region.fits))}"),
        coverage=coverage_line(region.force_verdict, region.pressure_verdict),
        flags=region_flags(analysis, region),
        pressure_svg=pressure_heat_map_figure(region, trials, index),
        pressure_caption=_pressure_caption(region, trials),
        force_filter=_force_filter_note(analysis),
    )


def _region_notes(region: RegionResult, trials: tuple[TrialResult, ...]) -> list[str]:
    """The notes above the region's tables: head contact advised against, the quasi-static
    basis of the head's speeds, the bounds' notes, the speed axis, re-impacts above the first
    impact, and why both energy-model speeds are printed."""
    notes: list[str] = []
    if region.transient_contact_advised_against:
        notes.append(ADVISED_AGAINST)
    if region.speed_limit_basis == "quasi-static":
        notes.append(
            f"The permissible speeds of this region are derived, and every contact is judged, "
            f"against its quasi-static limit, "
            f"{number(region.quasi_static_force_limit, 0, 'N')} (and the quasi-static pressure "
            f"limit), not the transient {number(region.transient_force_limit, 0, 'N')} "
            "([analysis] head_transient_limit = \"quasi-static\", the default).")
    for bound in (region.permissible_speed, region.allowed_speed, region.conservative_speed):
        note = note_words(bound)
        if note and note not in notes:
            notes.append(note)
    notes.append(speed_axis_note(trials))
    above = [t for t in trials if t.reimpact_above_first]
    if above:
        notes.append(
            f"{len(above)} of {len(trials)} trials have a re-impact above their first impact "
            f"({', '.join(t.trial_id for t in above)}): the controller drives into the body "
            "again. Every impact is checked against the limits; each trial's first impact and "
            "its highest peak are fitted as two responses, and the lower of their speeds "
            "stands.")
    if region.energy_model_lower:
        notes.append(ENERGY_MODEL_NOTE)
    return notes


def _limit_rows(region: RegionResult, trials: tuple[TrialResult, ...]) -> tuple[Row, ...]:
    """The region's limits: forces [N], K [N/mm], m_H [kg] and the judged locations'
    pressure limits."""
    return (
        ("Quasi-static force limit", number(region.quasi_static_force_limit, 0, "N")),
        ("Transient force limit", number(region.transient_force_limit, 0, "N")),
        ("Effective spring constant K",
         number(region.spring_constant / iso.N_PER_M_PER_N_PER_MM, 0, "N/mm")),
        ("Effective human mass m_H", number(region.human_mass, 1, "kg")),
        *location_rows(trials),
    )


def _speed_rows(analysis: Analysis, region: RegionResult,
                trials: tuple[TrialResult, ...]) -> tuple[Row, ...]:
    """The region's speeds: the permissible one and what limits it, each response's bound,
    the operating speed, the fit's point estimate and one-sided bounds, the energy model's
    speeds (J_d and J_hat, the lower marked) and the highest speed tested."""
    energy = region.energy_model
    reflected = region.energy_model_reflected
    lower_mark = {"J_hat": ("", " (lower)"), "J_d": (" (lower)", "")}.get(
                      region.energy_model_lower, ("", ""))
    tested = [t.speed_rpm for t in trials]
    one_sided = one_sided_level(analysis)
    return (
        ("Maximum permissible speed",
         ", ".join(filter(None, (speed(region.permissible_speed),
                                 rule_words(region.permissible_speed, analysis))))),
        ("Which response limits it", response_words(region.response_reason) or MISSING),
        ("First-impact line (tolerance bound)", speed(region.first_impact_speed)),
        ("Highest-peak line (tolerance bound)", speed(region.highest_peak_speed)),
        *_unanalysed_rows(region),
        ("Operating speed ([application])",
         speed_number(region.operating_speed_rpm) if region.operating_speed_rpm is not None
         else "not given: characterised"),
        ("Speeds derived against", speed_force_limit_text(region)),
        ("Point estimate (fit reaches the limit)", speed(region.allowed_speed)),
        (f"One-sided {one_sided} confidence bound of the mean", speed(region.confidence_speed)),
        (f"One-sided {one_sided} prediction bound of one new test",
         speed(region.conservative_speed)),
        *((("Energy model Eq. 1-3", ENERGY_MODEL_NOT_AVAILABLE),)
          if energy is None or reflected is None else (
            (f"Energy model Eq. 1-3 with J_d (m_R {number(energy.robot_mass, 1, 'kg')})",
             f"{speed_number(energy.motor_speed_rpm)}, "
             f"{number(energy.contact_speed, 3, 'm/s')}{lower_mark[0]}"),
            (f"Energy model Eq. 1-3 with J_hat (m_R {number(reflected.robot_mass, 1, 'kg')})",
             f"{speed_number(reflected.motor_speed_rpm)}, "
             f"{number(reflected.contact_speed, 3, 'm/s')}{lower_mark[1]}"))),
        ("Highest speed tested", speed_number(max(tested)) if tested else MISSING),
    )


def _trial_rows(region: RegionResult, trials: tuple[TrialResult, ...]) -> tuple[TrialRow, ...]:
    """One row per trial: speed, peaks and margin [N] (none without an impact), its role
    (characterisation or confirmation), verdict, pressure, model ratio and filter change."""
    return tuple(
        TrialRow(
            trial=t.trial_id,
            file=t.source_file,
            speed=speed_number(t.speed_rpm),
            repetition=str(t.repetition),
            peak_force=number(t.peak_force, 1, "N"),
            first_impact=number(t.first_impact_force, 1, "N"),
            role=("characterisation" if t.trial_id in region.characterisation_trials else
                  "confirmation" if region.operating_speed_rpm is not None
                  and t.speed_rpm <= region.operating_speed_rpm else ""),
            reimpact=reimpact_cell(t),
            quasi_static_force=quasi_static_cell(t),
            # No impact, no check: a margin would read as a pass (NOT ASSESSED is never one).
            margin=number(t.margin, 1, "N") if t.peak_measured else MISSING,
            margin_percent=number(t.margin_percent, 1, "%") if t.peak_measured else MISSING,
            verdict=t.verdict,
            pressure=pressure_cell(t),
            model_ratio=number(t.model_force_ratio, 3),
            **filter_cells(t),
        )
        for t in trials
    )


def _speed_legends(region: RegionResult, trials: tuple[TrialResult, ...]) -> tuple[str, str]:
    """The legends under the speed table and the fit table: which bounds are extrapolated
    beyond the tested speeds, unsupported, or provisional."""
    tested_assessed = tuple(t.speed_rpm for t in trials if t.peak_measured)  # the fit's data
    shown_bounds = [region.permissible_speed, region.allowed_speed, region.confidence_speed,
                    region.conservative_speed]
    fit_bounds = [b for f in region.fits
                  for b in (f.allowed_speed, f.conservative_speed, f.tolerance_speed)]
    speed_legend = " ".join(filter(None, (
        extrapolated_legend(tested_assessed)
        if any(b.extrapolated and not b.unsupported for b in shown_bounds) else "",
        UNSUPPORTED_LEGEND if any(b.unsupported for b in shown_bounds) else "",
        PROVISIONAL_LEGEND if region.permissible_speed.provisional else "")))
    fit_legend = " ".join(filter(None, (
        extrapolated_legend(tested_assessed)
        if any(b.extrapolated and not b.unsupported for b in fit_bounds) else "",
        UNSUPPORTED_LEGEND if any(b.unsupported for b in fit_bounds) else "")))
    return speed_legend, fit_legend


def _fit_caption(analysis: Analysis, region: RegionResult, fit_legend: str) -> str:
    """The fit table's caption: the bands' and bounds' levels, the lack-of-fit test, the
    chosen model and why, the slope's unit, and the fit legend."""
    reason = _sentence(model_words(region.chosen_model_reasons, region.fits))
    alpha = analysis.parameters.settings.alpha
    fit_caption = (
        f"Fitted on each trial's first impact. Bands two-sided {band_level(analysis)} (the "
        f"paper's level); "
        f"the prediction bound of one new test is the upper end of its band, a one-sided "
        f"{one_sided_level(analysis)} bound. "
        f"Tolerance bound: {tolerance_words(analysis)}, the basis of the permissible speed. "
        f"Lack of fit: F test of the line against the means of the repeated speeds, flagged "
        f"below p{NBSP}={NBSP}{alpha:g}. Chosen model: {MODEL_NAMES[region.chosen_model]}; "
        f"{reason} Slope in N per {speed_axis.unit()} of "
        f"{'contact' if speed_axis.is_contact() else 'motor'} speed; residual diagnostics at "
        f"the 5{NBSP}% "
        "level, flagged when they fail."
    )
    if fit_legend:
        fit_caption += " " + fit_legend
    return fit_caption


def _force_filter_note(analysis: Analysis) -> str:
    """The sentence under a trial table when the measured force was filtered, else empty."""
    settings = analysis.parameters.settings
    if settings.force_filter == "none":
        return ""
    chosen = describe_filter(settings.force_filter, settings.force_filter_order,
                             settings.force_filter_cutoff_hz)
    return (f"Force filter chosen in {settings.force_filter_source}: {chosen}. "
            "Peaks, margins, the force after 0.5 s and the fit stand on the filtered force; "
            "Change: the filtered highest peak against the raw one. Filter rules (Method "
            f"section): a verdict-setting peak lowered by at most {100 * MAX_PEAK_REDUCTION:g} "
            f"%, a cut-off at least {HALF_WIDTH_CYCLES:g} / the impact's half-width, never the "
            "filter alone bringing a recorded peak above the limit under it; a rule not met "
            "(region flags) keeps the campaign from a PASS.")


def _pressure_caption(region: RegionResult, trials: list[TrialResult] | tuple[TrialResult, ...]
                      ) -> str:
    heat = region.pressure_heat_map
    if heat is None:
        return ""
    row = next((t for t in trials if t.trial_id == heat.trial_id), None)
    figures_text = ""
    if row is not None and row.pressure_map is not None:
        m = row.pressure_map
        figures_text = (f" Raw peak {number(m.raw_peak / 1e4, 1, 'N/cm²')}, peak over "
                        f"{number(m.smoothing_area * 1e4, 2, 'cm²')} "
                        f"{number(m.smoothed_peak / 1e4, 1, 'N/cm²')} (the value judged), mean "
                        f"over the contact area {number(m.mean_pressure / 1e4, 1, 'N/cm²')} "
                        f"on {number(m.contact_area * 1e4, 2, 'cm²')}; the map holds "
                        f"{number(m.force, 1, 'N')}.")
    block = f" Shown in blocks of {heat.decimation} x {heat.decimation} cells (block maxima)." \
        if heat.decimation > 1 else ""
    return (f"The pressure map of the region's trial with the highest peak over 1 cm², "
            f"{heat.trial_id} (file {row.pressure_map.file if row and row.pressure_map else ''})."
            f"{figures_text}{block}")


ENERGY_MODEL_NOTE = (
    "Energy model: both speeds are printed; the lower (marked) is set beside the measured "
    "speed, because "
    "inertia shaping (J_d) does not act within a short stiff impact: the twin's chest and skull "
    "peaks follow J_hat, only the soft abdomen's follow J_d. Where the report calls one number "
    "\"the energy-model speed\" (summary, regions.csv) it is the J_hat one. The energy model "
    "of ISO/TS 15066 (Annex A, Eq. 1-3) assumes a free body, not one backed by a rigid "
    "surface: it lies above a test against a grounded pad.")


def _unanalysed_rows(region: RegionResult) -> tuple[Row, ...]:
    """The region's trials listed in campaign.toml [trials] but not analysed, and the speed
    the analysed trials alone give (what running them may raise the provisional one back to)."""
    if not region.unanalysed_trials:
        return ()
    speeds = sorted({rpm for _, rpm in region.unanalysed_trials})
    # the files are named in the speed's note above (a file name would not fit this column)
    rows: list[Row] = [("Listed trials not analysed (absent or rejected)",
                        f"{len(region.unanalysed_trials)}, at "
                        + ", ".join(speed_number(rpm) for rpm in speeds))]
    if region.speed_without_unanalysed is not None:
        rows.append(("Permissible speed of the analysed trials alone (not established)",
                     speed(region.speed_without_unanalysed)))
    return tuple(rows)


def _sentence(text: str) -> str:
    """``text`` stripped, with a final full stop."""
    text = text.strip()
    return text + "." if text and not text.endswith(".") else text


def _observer_svg(region: RegionResult, index: int) -> Markup | None:
    trace = region.observers.trace
    if trace is None or not trace.time:
        return None
    return Markup(figures.observer_comparison_svg(
        figure_id=f"observers-{index}",
        title=f"{region.name}: trial {cut(strip_controls(trace.trial_id), 60)}, "
              f"impact {trace.impact_index + 1}",
        t=trace.time,
        measured=trace.measured_torque,
        estimates={"simple": trace.simple_estimate, "hosm": trace.hosm_estimate},
    ))
