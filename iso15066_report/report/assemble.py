"""Turn an :class:`~iso15066_report.analysis.Analysis` into the report's :class:`ReportView`.

This is the only place that decides how a number is printed (digits, unit, wording of a missing
value). It selects and formats; it never fits, filters or integrates. The one exception is the
actuator section: see :mod:`iso15066_report.report.actuator_view`.
"""

from __future__ import annotations

import datetime as _dt
import shlex
from pathlib import PurePosixPath

from markupsafe import Markup

from .. import iso
from ..analysis import Analysis, ForceSpeedFit, ObserverComparison, RegionResult, SpeedBound
from . import figures
from .actuator_view import actuator_view
from .view import (
    MISSING,
    NBSP,
    AppendixView,
    FileRow,
    FitRow,
    ObserverRow,
    RegionView,
    ReportView,
    Row,
    SummaryRow,
    TrialRow,
    number,
    percent,
)

TITLE = "ISO/TS 15066 compliance report"
MODEL_NAMES = {"intercept": "OLS with intercept", "origin": "OLS through origin (Eq. 27)"}
OBSERVER_NAMES = {"simple": "Simple DOB (Eq. 18)", "hosm": "HOSM DOB (Eq. 19-20)"}
ADVISED_AGAINST = (
    "ISO/TS 15066 advises against any transient contact with the skull, forehead and face: "
    "whatever the numbers below, the application must avoid transient contact with this region."
)


def region_name(key: str) -> str:
    """Printed name of a region key (the key itself when the table does not know it).

    >>> region_name("upper_arms_and_elbow_joints")
    'Upper arms and elbow joints'
    """
    region = iso.BODY_REGIONS.get(key)
    return region.name if region is not None else key


def speed(bound: SpeedBound) -> str:
    """A :class:`SpeedBound` as printed: ``"6286 rpm"`` or the reason there is no number.

    >>> speed(SpeedBound("bounded", 6285.7)), speed(SpeedBound("not bounded", None))
    ('6286\\xa0rpm', 'not bounded')
    """
    if bound.status == "exceeded at zero speed":
        return f"0{NBSP}rpm (limit exceeded at 0 rpm)"
    if bound.speed_rpm is None:
        return bound.status
    return number(bound.speed_rpm, 0, "rpm")


def utc_time(ns: int | None) -> str:
    """Nanoseconds since the epoch as ``YYYY-MM-DD HH:MM:SS UTC`` (em dash for None).

    >>> utc_time(1_765_000_000_123_456_789)
    '2025-12-06 05:46:40 UTC'
    """
    if ns is None:
        return MISSING
    moment = _dt.datetime.fromtimestamp(ns // 1_000_000_000, tz=_dt.timezone.utc)
    return moment.strftime("%Y-%m-%d %H:%M:%S UTC")


def campaign_epoch(analysis: Analysis) -> int:
    """[s since the epoch] the campaign's start from the logs (0 when unknown), for the PDF."""
    ns = analysis.campaign.start_time_ns
    return 0 if ns is None else int(ns // 1_000_000_000)


def build_view(analysis: Analysis) -> ReportView:
    """Everything the templates print, as formatted text (see :mod:`.view`)."""
    overall = analysis.overall
    level = _level(analysis)
    return ReportView(
        title=TITLE,
        campaign_id=analysis.campaign.campaign_id,
        campaign_rows=_campaign_rows(analysis),
        overall_verdict=overall.verdict,
        overall_statement=_overall_statement(analysis),
        max_speed_rows=_max_speed_rows(analysis, level),
        limiting_region=(region_name(overall.limiting_region)
                         if overall.limiting_region else f"none ({overall.status})"),
        not_assessed=tuple(region_name(k) for k in overall.regions_not_assessed),
        summary=_summary(analysis),
        regions=tuple(_region_view(analysis, r, i) for i, r in enumerate(analysis.regions)),
        actuator=actuator_view(analysis.parameters.actuator, analysis.parameters.controller),
        appendix=_appendix(analysis),
        warnings=_warnings(analysis),
    )


# --------------------------------------------------------------------------- title page


def _level(analysis: Analysis) -> str:
    return f"{100 * (1 - analysis.parameters.settings.alpha):.0f}{NBSP}%"


def _campaign_rows(analysis: Analysis) -> tuple[Row, ...]:
    campaign = analysis.campaign
    rows: list[Row] = [("Device", campaign.device)]
    rows += [("Date (campaign.toml)" if label.lower() == "date" else label[:1].upper() + label[1:],
              value) for label, value in campaign.fields]
    rows.append(("Campaign folder", campaign.folder))
    rows.append(("Date of the campaign (from the logs)",
                 campaign.date or "not recorded in the logs"))
    if campaign.start_time_ns is not None:
        rows.append(("First trial recorded", utc_time(campaign.start_time_ns)))
    if campaign.end_time_ns is not None:
        rows.append(("Last trial recorded", utc_time(campaign.end_time_ns)))
    rows.append(("Trials analysed", str(len(analysis.trials))))
    rows.append(("Files rejected", str(len(analysis.rejected))))
    return tuple(rows)


def _overall_statement(analysis: Analysis) -> str:
    regions = analysis.regions
    failing = [r.name for r in regions if r.verdict == "FAIL"]
    if not regions:
        return "No body region was assessed: the campaign holds no analysable trial."
    if failing:
        return (f"{len(failing)} of {len(regions)} assessed body regions fail: "
                f"{', '.join(failing)}.")
    return f"All {len(regions)} assessed body regions pass."


def _max_speed_rows(analysis: Analysis, level: str) -> tuple[Row, ...]:
    overall = analysis.overall
    rows: list[Row] = []
    if overall.motor_speed_rpm is None:
        rows.append(("Motor speed", f"no number ({overall.status})"))
    else:
        rows += [
            ("Motor speed", number(overall.motor_speed_rpm, 0, "rpm")),
            ("Load (joint) speed", number(overall.load_speed_rpm, 2, "rpm")),
            ("Contact-point speed", number(overall.contact_speed, 3, "m/s")),
        ]
    rows.append(("Basis", f"upper {level} prediction bound of one new test reaching the "
                          "transient limit (conservative)"
                 if overall.basis == "conservative_speed" else overall.basis))
    if overall.point_motor_speed_rpm is not None:
        where = (f" ({region_name(overall.point_limiting_region)})"
                 if overall.point_limiting_region else "")
        rows.append(("Point estimate (fit reaches the limit)",
                     number(overall.point_motor_speed_rpm, 0, "rpm") + where))
    if overall.regions_without_bound:
        rows.append(("Not accounted for (no bound)",
                     ", ".join(region_name(k) for k in overall.regions_without_bound)))
    return tuple(rows)


def _warnings(analysis: Analysis) -> tuple[str, ...]:
    out = [f"{t.source_file}: {w}" for t in analysis.trials for w in t.warnings]
    out += [f"{r.path}: rejected, {r.reason}" for r in analysis.rejected]
    return tuple(out)


def _summary(analysis: Analysis) -> tuple[SummaryRow, ...]:
    assessed = {r.key: r for r in analysis.regions}
    rows = []
    for key, table_region in iso.BODY_REGIONS.items():
        region = assessed.get(key)
        if region is None:
            if key in analysis.overall.regions_not_assessed:
                rows.append(SummaryRow(table_region.name, "0", MISSING,
                                       number(table_region.transient_force_limit, 0, "N"),
                                       MISSING, MISSING, MISSING, "NOT ASSESSED"))
            continue
        rows.append(SummaryRow(
            region=region.name,
            trials=str(region.n_trials),
            max_force=number(region.max_peak_force, 1, "N"),
            limit=number(region.transient_force_limit, 0, "N"),
            allowed_speed=speed(region.allowed_speed),
            conservative_speed=speed(region.conservative_speed),
            energy_speed=number(region.energy_model.motor_speed_rpm, 0, "rpm"),
            verdict=region.verdict,
        ))
    # Regions the ISO table does not know (never expected: readers reject them) still print.
    rows += [SummaryRow(r.name, str(r.n_trials), number(r.max_peak_force, 1, "N"),
                        number(r.transient_force_limit, 0, "N"), speed(r.allowed_speed),
                        speed(r.conservative_speed),
                        number(r.energy_model.motor_speed_rpm, 0, "rpm"), r.verdict)
             for r in analysis.regions if r.key not in iso.BODY_REGIONS]
    return tuple(rows)


# --------------------------------------------------------------------------- regions


def _region_view(analysis: Analysis, region: RegionResult, index: int) -> RegionView:
    level = _level(analysis)
    trials = analysis.trials_of(region.key)
    notes: list[str] = []
    if region.transient_contact_advised_against:
        notes.append(ADVISED_AGAINST)
    for bound in (region.allowed_speed, region.conservative_speed):
        if bound.note and bound.note not in notes:
            notes.append(bound.note)

    limit_rows: tuple[Row, ...] = (
        ("Quasi-static force limit", number(region.quasi_static_force_limit, 0, "N")),
        ("Transient force limit", number(region.transient_force_limit, 0, "N")),
        ("Effective spring constant K",
         number(region.spring_constant / iso.N_PER_M_PER_N_PER_MM, 0, "N/mm")),
        ("Effective human mass m_H", number(region.human_mass, 1, "kg")),
    )
    energy = region.energy_model
    reflected = region.energy_model_reflected
    tested = [t.speed_rpm for t in trials]
    speed_rows: tuple[Row, ...] = (
        (f"Fit reaches the limit ({MODEL_NAMES[region.chosen_model]})",
         speed(region.allowed_speed)),
        (f"Upper {level} confidence band reaches the limit", speed(region.confidence_speed)),
        (f"Upper {level} prediction bound reaches the limit", speed(region.conservative_speed)),
        (f"Energy model Eq. 1-3 with J_d (m_R {number(energy.robot_mass, 1, 'kg')})",
         f"{number(energy.motor_speed_rpm, 0, 'rpm')}, {number(energy.contact_speed, 3, 'm/s')}"),
        (f"Energy model Eq. 1-3 with J_hat (m_R {number(reflected.robot_mass, 1, 'kg')})",
         f"{number(reflected.motor_speed_rpm, 0, 'rpm')}, "
         f"{number(reflected.contact_speed, 3, 'm/s')}"),
        ("Highest speed tested", number(max(tested), 0, "rpm") if tested else MISSING),
    )
    trial_rows = tuple(
        TrialRow(
            trial=t.trial_id,
            file=t.source_file,
            speed=number(t.speed_rpm, 0, "rpm"),
            repetition=str(t.repetition),
            peak_force=number(t.peak_force, 1, "N"),
            quasi_static_force=(number(t.quasi_static_force, 1, "N")
                                if t.quasi_static_force is not None else "none (< 0.5 s)"),
            margin=number(t.margin, 1, "N"),
            margin_percent=number(t.margin_percent, 1, "%"),
            verdict=t.verdict,
        )
        for t in trials
    )
    chosen = region.fit(region.chosen_model)
    others = [f for f in region.fits if f.model != region.chosen_model and f.band is not None]
    other_fit = ((MODEL_NAMES[others[0].model], others[0].band.speed_rpm, others[0].band.mean)
                 if others and others[0].band is not None else None)
    svg = None
    if trials:
        band = chosen.band
        svg = Markup(figures.force_speed_svg(
            figure_id=f"force-speed-{index}",
            region_name=region.name,
            speeds_rpm=[t.speed_rpm for t in trials],
            peak_forces=[t.peak_force for t in trials],
            verdicts=[t.verdict for t in trials],
            grid_rpm=band.speed_rpm if band else (),
            fit_mean=band.mean if band else (),
            confidence_band=(band.confidence_lower, band.confidence_upper) if band else None,
            prediction_band=(band.prediction_lower, band.prediction_upper) if band else None,
            transient_limit=region.transient_force_limit,
            allowed_speed_rpm=region.allowed_speed.speed_rpm,
            conservative_speed_rpm=region.conservative_speed.speed_rpm,
            energy_model_speed_rpm=energy.motor_speed_rpm,
            fit_label=MODEL_NAMES[region.chosen_model],
            confidence_level=1 - analysis.parameters.settings.alpha,
            other_fit=other_fit,
        ))
    reason = region.chosen_model_reason.strip()
    if reason and not reason.endswith("."):
        reason += "."
    fit_caption = (
        f"Bands at {level} (the paper's level). Chosen model: "
        f"{MODEL_NAMES[region.chosen_model]}; {reason} "
        "Slope in N per rpm of motor speed; diagnostics at the 5 % level, flagged when they fail."
    )
    return RegionView(
        key=region.key,
        name=region.name,
        verdict=region.verdict,
        reason=f"Verdict {region.verdict}: {region.verdict_reason}",
        notes=tuple(notes),
        limit_rows=limit_rows,
        speed_rows=speed_rows,
        trials=trial_rows,
        fits=tuple(_fit_row(f, f.model == region.chosen_model) for f in region.fits),
        fit_caption=fit_caption,
        force_speed_svg=svg,
        observers=_observer_rows(region.observers),
        observer_caption=_observer_caption(region.observers),
        observer_svg=_observer_svg(region, index),
    )


def _fit_row(fit: ForceSpeedFit, chosen: bool) -> FitRow:
    if fit.status != "fitted":
        return FitRow(MODEL_NAMES[fit.model], chosen, MISSING, MISSING, MISSING, MISSING,
                      f"{fit.n} ({fit.distinct_speeds} speeds)", speed(fit.allowed_speed),
                      speed(fit.conservative_speed), fit.status)
    diagnostics = []
    for d in fit.diagnostics:
        if d.passed is None:
            diagnostics.append(f"{d.name}: not run{(' (' + d.note + ')') if d.note else ''}")
        else:
            p = f"p{NBSP}={NBSP}{d.p_value:.3f}" if d.p_value is not None else ""
            diagnostics.append(f"{d.name} {p}: {'ok' if d.passed else 'FLAGGED'}")
    intercept = ("0 (fixed)" if fit.model == "origin" else number(fit.intercept, 1, "N"))
    return FitRow(
        model=MODEL_NAMES[fit.model],
        chosen=chosen,
        slope=number(fit.slope, 5, "N/rpm"),
        intercept=intercept,
        r_squared=number(fit.r_squared, 3),
        residual_se=number(fit.residual_std_error, 2, "N"),
        n=f"{fit.n} ({fit.distinct_speeds} speeds)",
        allowed_speed=speed(fit.allowed_speed),
        conservative_speed=speed(fit.conservative_speed),
        diagnostics="; ".join(diagnostics) or MISSING,
    )


def _observer_rows(comparison: ObserverComparison) -> tuple[ObserverRow, ...]:
    rows = []
    gamma = comparison.gamma
    for agg in comparison.aggregates:
        if agg.mean_abs_nu is None:
            abs_nu = MISSING
        elif agg.std_abs_nu is None:
            abs_nu = percent(agg.mean_abs_nu)
        else:
            abs_nu = f"{percent(agg.mean_abs_nu)} \u00b1 {percent(agg.std_abs_nu)}"
        if agg.observer == "hosm":
            gamma_text = (f"{100 * gamma.value:+.1f}{NBSP}% (n = {gamma.n_impacts})"
                          if gamma.value is not None else f"not computable (n = {gamma.n_impacts})")
        else:
            gamma_text = "reference"
        rows.append(ObserverRow(
            observer=OBSERVER_NAMES.get(agg.observer, agg.observer),
            abs_nu=abs_nu,
            half_width=(number(1000 * agg.mean_half_width, 0, "ms")
                        if agg.mean_half_width is not None else MISSING),
            lag=(number(1000 * agg.mean_peak_lag, 1, "ms")
                 if agg.mean_peak_lag is not None else MISSING),
            integral_error=percent(agg.mean_integral_error),
            gamma=gamma_text,
            impacts=str(agg.n_impacts),
        ))
    return tuple(rows)


def _observer_caption(comparison: ObserverComparison) -> str:
    parts = []
    trace = comparison.trace
    if trace is not None:
        shown = ("every sample shown" if trace.decimation <= 1
                 else f"1 in {trace.decimation} samples shown")
        parts.append(f"Representative impact: trial {trace.trial_id} ({trace.source_file}), "
                     f"impact {trace.impact_index + 1}, {shown}.")
    parts.append("Definitions on the summary page.")
    return " ".join(parts)


def _observer_svg(region: RegionResult, index: int) -> Markup | None:
    trace = region.observers.trace
    if trace is None or not trace.time:
        return None
    return Markup(figures.observer_comparison_svg(
        figure_id=f"observers-{index}",
        title=f"{region.name}: trial {trace.trial_id}, impact {trace.impact_index + 1}",
        t=trace.time,
        measured=trace.measured_torque,
        estimates={"simple": trace.simple_estimate, "hosm": trace.hosm_estimate},
    ))


# --------------------------------------------------------------------------- appendix


def _appendix(analysis: Analysis) -> AppendixView:
    by_file = {t.source_file: t for t in analysis.trials}
    by_name = {PurePosixPath(t.source_file).name: t for t in analysis.trials}
    files = []
    for f in analysis.inputs:
        name = PurePosixPath(f.path).name
        trial = (by_file.get(f.path) or by_name.get(name)
                 or by_name.get(name.replace(".force.csv", ".csv")))  # the device half of a pair
        files.append(FileRow(
            file=f.path,
            sha256=f.sha256 or (trial.sha256 if trial else "") or MISSING,
            trial=trial.trial_id if trial else f"({f.status})",
            region=region_name(trial.body_region) if trial else MISSING,
        ))
    settings = analysis.parameters.settings
    observer = analysis.parameters.observer
    parameters: tuple[Row, ...] = (
        ("Band level 1 - alpha", f"{_level(analysis)} (alpha = {settings.alpha:g})"),
        ("Impact threshold", f"{percent(settings.threshold_fraction, 0)} of the trial's peak, "
                             f"at least {settings.noise_factor:g} x device noise"),
        ("Bounces merged within", number(settings.merge_gap, 3, "s")),
        ("Shortest impact", number(settings.min_impact_duration, 3, "s")),
        ("Quasi-static after onset", number(settings.quasi_static_delay, 2, "s")),
        ("Estimate baseline window", number(settings.baseline_window, 3, "s")),
        ("Impact window tail", number(settings.tail_window, 3, "s")),
        ("Observer discretisation", settings.observer_discretisation),
        ("Low-pass cutoff (both observers)", number(observer.lowpass_cutoff, 1, "Hz")),
        ("Luenberger gains l1, l2", f"{observer.luenberger_l1:g}{NBSP}1/s, "
                                    f"{observer.luenberger_l2:g}{NBSP}1/s\u00b2"),
        ("HOSM gain N", f"{observer.hosm_gain:g}"),
        ("HOSM alpha1, alpha2, alpha3",
         f"{observer.hosm_alpha1:g}, {observer.hosm_alpha2:g}, {observer.hosm_alpha3:g}"),
        ("Sign convention of gamma (Eq. 26)", analysis.observers.gamma.convention),
        ("Maximum permissible speed stands on", analysis.overall.basis),
    )
    versions = tuple((v.name, v.version) for v in analysis.versions)
    command = (shlex.join(analysis.command) if analysis.command
               else "(not run from the command line)")
    return AppendixView(
        files=tuple(files),
        rejected=tuple((r.path, r.reason) for r in analysis.rejected),
        parameter_rows=parameters,
        version_rows=versions,
        command_line=command,
    )
