"""The per-impact and per-region CSV tables written beside the report.

Columns carry their unit in the name (``peak_force_N``; a speed's ``_rpm``, or ``_mm_s`` on a
contact-speed campaign, :mod:`~iso15066_report.core.standard.speed_axis`, where the energy-model
columns, which need an actuator, are empty); missing values are empty cells; floats
are written with Python's shortest round-trip repr, so the CSVs are as exact as ``metrics.json``
and byte-identical for the same analysis.
"""

from __future__ import annotations

import csv
import io
import re
from pathlib import Path
from typing import Any, Iterable, Sequence

from ..core.standard import iso, speed_axis
from ..assessment.record import Analysis, ForceSpeedFit, ModelName, NextTests, RegionResult
from ..core.observers.estimators import OBSERVERS
from .plan_words import point_words
from .region_reasons import model_words
from .speed_reasons import note_words
from .text import csv_cell

IMPACT_COLUMNS: tuple[str, ...] = (
    "trial_id", "source_file", "body_region", "speed_rpm", "repetition", "impact_index",
    "onset_time_s", "peak_time_s", "end_time_s", "duration_s", "threshold_N", "peak_force_N",
    "quasi_static_force_N", "transient_limit_N", "transient_margin_N",
    "transient_margin_percent", "transient_verdict", "quasi_static_limit_N",
    "quasi_static_verdict", "verdict",
) + tuple(
    f"{observer}_{column}"
    for observer in OBSERVERS
    for column in ("measured_peak_Nm", "estimated_peak_Nm", "nu", "abs_nu", "peak_lag_s",
                   "half_width_s", "integral_error")
) + (
    # observer basis: kind, smoothing, Levant, raw peaks, identical filtering
    "observer_impact_kind", "smoothing_window_s", "levant_max_torque_rate_Nm_per_s",
    "levant_required_gain", "levant_hosm_gain", "levant_satisfied",
) + tuple(
    f"{observer}_{column}"
    for observer in OBSERVERS
    for column in ("estimated_peak_raw_Nm", "nu_raw", "identical_filtering_nu")
) + (
    # with a chosen force filter (peak_force_N is then filtered): the peak as recorded
    "raw_peak_force_N",
)

#: Per model (``intercept_``, ``origin_``): the fit, its lack of fit and its four speeds.
_MODEL_COLUMNS: tuple[str, ...] = (
    "slope_N_per_rpm", "intercept_N", "residual_std_error_N", "lack_of_fit_F",
    "lack_of_fit_p", "lack_of_fit_passed", "allowed_speed_rpm", "confidence_speed_rpm",
    "prediction_speed_rpm", "tolerance_speed_rpm", "tolerance_speed_status",
)

REGION_COLUMNS: tuple[str, ...] = (
    "body_region", "name", "verdict", "n_trials", "max_peak_force_N", "transient_limit_N",
    "quasi_static_limit_N", "chosen_model", "slope_N_per_rpm", "intercept_N",
    "allowed_speed_rpm", "allowed_speed_status", "confidence_speed_rpm",
    "conservative_speed_rpm", "conservative_speed_status", "energy_model_speed_rpm",
    "energy_model_contact_speed_m_per_s", "transient_contact_advised_against",
    "permissible_speed_rpm", "permissible_speed_status", "permissible_speed_provisional",
    "permissible_speed_note", "unanalysed_trials", "basis", "basis_reason",
    "tolerance_coverage", "tolerance_confidence",
) + tuple(f"{model}_{column}" for model in ("intercept", "origin") for column in _MODEL_COLUMNS)


PLAN_COLUMNS: tuple[str, ...] = (
    "body_region", "purpose", "speed_rpm", "repetitions", "predicted_force_N", "limit_N",
    "force_uncertainty_N", "point_speed_rpm", "bound_speed_rpm", "expected_bound_speed_rpm",
    "bracketed", "confirmation_pass_probability", "note",
)


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return csv_cell(str(value))  # a trial name "=cmd()" must not run in a spreadsheet


def _axis_column(name: str) -> str:
    """A column's name in the campaign's speed unit: ``speed_rpm`` -> ``speed_mm_s`` and
    ``slope_N_per_rpm`` -> ``slope_N_per_mm_s`` on a contact-speed axis."""
    if not speed_axis.is_contact():
        return name
    return re.sub(r"rpm(?=_|$)", "mm_s", name)


def _csv_text(columns: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow([_axis_column(c) for c in columns])
    for row in rows:
        writer.writerow([_cell(v) for v in row])
    return buffer.getvalue()


def _with_actuator(analysis: Analysis, columns: Sequence[str], rows: list[list[Any]],
                   names: Sequence[str | None]) -> str:
    """The CSV text, with a last ``actuator`` column when the campaign names its actuators
    (a campaign with the single unnamed ``[actuator]`` keeps its columns)."""
    if not analysis.actuators:
        return _csv_text(columns, rows)
    return _csv_text((*columns, "actuator"), [row + [name] for row, name in zip(rows, names)])


def _with_contact_point(analysis: Analysis, columns: Sequence[str], rows: list[list[Any]],
                        names: Sequence[str | None], points: Sequence[str | None]) -> str:
    """:func:`_with_actuator`'s CSV text, then a last ``contact_point`` column when the
    application names contact points (every table speaks of them)."""
    if not any(r.contact_point for r in analysis.regions):
        return _with_actuator(analysis, columns, rows, names)
    rows = [row + [point] for row, point in zip(rows, points)]
    if not analysis.actuators:
        return _csv_text((*columns, "contact_point"), rows)
    return _csv_text((*columns, "contact_point", "actuator"),
                     [row + [name] for row, name in zip(rows, names)])


def impacts_csv(analysis: Analysis) -> str:
    """One row per impact of every analysed trial (trials without impact get one empty row)."""
    rows = []
    names: list[str | None] = []
    points: list[str | None] = []
    for trial in analysis.trials:
        head = [trial.trial_id, trial.source_file, trial.body_region, trial.speed_rpm,
                trial.repetition]
        if not trial.impacts:
            rows.append(head + [None] * (len(IMPACT_COLUMNS) - len(head)))
            names.append(trial.actuator)
            points.append(trial.contact_point)
            continue
        for impact in trial.impacts:
            metrics = {m.observer: m for m in impact.observers}
            row = head + [
                impact.index, impact.onset_time, impact.peak_time, impact.end_time,
                impact.duration, impact.threshold, impact.peak_force, impact.quasi_static_force,
                impact.transient.limit, impact.transient.margin, impact.transient.margin_percent,
                impact.transient.verdict, impact.quasi_static.limit, impact.quasi_static.verdict,
                impact.verdict,
            ]
            for observer in OBSERVERS:
                m = metrics.get(observer)
                row += ([None] * 7 if m is None else
                        [m.measured_peak, m.estimated_peak, m.nu, m.abs_nu, m.peak_lag,
                         m.half_width, m.integral_error])
            levant = impact.levant
            row += [impact.kind, impact.smoothing_window] + (
                [None] * 4 if levant is None else
                [levant.max_torque_rate, levant.required_gain, levant.hosm_gain,
                 levant.satisfied])
            identical = {m.observer: m for m in impact.identical_filtering}
            for observer in OBSERVERS:
                m = metrics.get(observer)
                same = identical.get(observer)
                row += [None if m is None else m.estimated_peak_raw,
                        None if m is None else m.nu_raw,
                        None if same is None else same.nu]
            row.append(impact.raw_peak_force)
            rows.append(row)
            names.append(trial.actuator)
            points.append(trial.contact_point)
    return _with_contact_point(analysis, IMPACT_COLUMNS, rows, names, points)


def _model_cells(fit: ForceSpeedFit | None) -> list[Any]:
    if fit is None:
        return [None] * len(_MODEL_COLUMNS)
    lof = fit.lack_of_fit
    return [fit.slope, fit.intercept, fit.residual_std_error,
            lof.statistic if lof else None, lof.p_value if lof else None,
            lof.passed if lof else None, fit.allowed_speed.speed_rpm,
            fit.confidence_speed.speed_rpm, fit.conservative_speed.speed_rpm,
            fit.tolerance_speed.speed_rpm, fit.tolerance_speed.status]


def regions_csv(analysis: Analysis) -> str:
    """One row per ISO body region: assessed ones with their numbers, the others NOT ASSESSED.

    Both models with their lack of fit and tolerance speed, the permissible speed (the basis of
    the maximum), the chosen model and why.
    """
    rows: list[list[Any]] = []
    names: list[str | None] = []
    points: list[str | None] = []
    for key, table in iso.BODY_REGIONS.items():
        of_key = [r for r in analysis.regions if r.key == key]  # one per actuator
        if not of_key:
            rows.append([key, table.name, "NOT ASSESSED", 0, None, table.transient_force_limit,
                         table.quasi_static_force_limit] + [None] * 10
                        + [table.transient_contact_advised_against]
                        + [None] * (len(REGION_COLUMNS) - 18))
            names.append(None)
            points.append(None)
            continue
        for r in of_key:
            rows.append(_region_row(analysis, r))
            names.append(r.actuator)
            points.append(r.contact_point)
    return _with_contact_point(analysis, REGION_COLUMNS, rows, names, points)


def _region_row(analysis: Analysis, r: RegionResult) -> list[Any]:
    settings = analysis.parameters.settings
    fit = r.fit(r.chosen_model)
    return [
        r.key, r.name, r.verdict, r.n_trials, r.max_peak_force, r.transient_force_limit,
        r.quasi_static_force_limit, r.chosen_model, fit.slope, fit.intercept,
        r.allowed_speed.speed_rpm, r.allowed_speed.status, r.confidence_speed.speed_rpm,
        r.conservative_speed.speed_rpm, r.conservative_speed.status,
        # the energy-model speed with J_hat (the lower one; the free-body model);
        # empty without an actuator (a contact-speed campaign)
        *((None, None) if r.energy_model_reflected is None else
          (r.energy_model_reflected.motor_speed_rpm, r.energy_model_reflected.contact_speed)),
        r.transient_contact_advised_against,
        r.permissible_speed.speed_rpm, r.permissible_speed.status,
        r.permissible_speed.provisional, note_words(r.permissible_speed),
        ";".join(name for name, _ in r.unanalysed_trials), analysis.overall.basis,
        model_words(r.chosen_model_reasons, r.fits), settings.coverage,
        settings.confidence,
        *_model_cells(_fit_of(r, "intercept")), *_model_cells(_fit_of(r, "origin")),
    ]


def plan_csv(plan: NextTests) -> str:
    """One row per planned point (bracket, design, confirmation) of every region, with a last
    ``actuator`` column when the campaign names its actuators (the tests of one actuator's
    region run on that actuator only)."""
    rows, names = [], []
    for r in plan.regions:
        for p in r.points:
            rows.append([
                r.key, p.purpose, p.speed_rpm, p.repetitions, p.predicted_force, r.limit,
                r.force_uncertainty, r.point_speed_rpm, r.bound_speed_rpm,
                r.expected_bound_speed_rpm, r.bracketed,
                r.confirmation_pass_probability if p.purpose == "confirmation" else None,
                point_words(p, r),
            ])
            names.append(r.actuator)
    if not any(r.actuator is not None for r in plan.regions):
        return _csv_text(PLAN_COLUMNS, rows)
    return _csv_text((*PLAN_COLUMNS, "actuator"), [row + [n] for row, n in zip(rows, names)])


def _fit_of(region: RegionResult, model: ModelName) -> ForceSpeedFit | None:
    try:
        return region.fit(model)
    except KeyError:
        return None


def write_tables(analysis: Analysis, folder: Path) -> list[Path]:
    """Write ``impacts.csv``, ``regions.csv`` and (with a plan) ``plan.csv`` into ``folder``;
    return their paths."""
    out = []
    tables = [("impacts.csv", impacts_csv(analysis)), ("regions.csv", regions_csv(analysis))]
    if analysis.plan is not None:
        tables.append(("plan.csv", plan_csv(analysis.plan)))
    for name, text in tables:
        path = Path(folder) / name
        path.write_bytes(text.encode("utf-8"))
        out.append(path)
    return out
