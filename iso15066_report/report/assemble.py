"""Turn an :class:`~iso15066_report.assessment.record.Analysis` into the report's :class:`ReportView`.

This module and its section modules (:mod:`.region_view`, :mod:`.actuator_view`,
:mod:`.max_speed_view`, ...) are the only places that decide how a number is printed (digits,
unit, wording of a missing value). They select and format; they never fit, filter or
integrate.
"""

from __future__ import annotations

import datetime as _dt
import shlex
from pathlib import PurePosixPath


from ..core.standard import iso, speed_axis
from ..core.actuator import ActuatorParams
from ..assessment.record import Analysis, RegionResult
from .actuator_view import actuator_views
from .plan_view import plan_view
from .max_speed_view import basis_words, max_speed_notes, max_speed_rows
from .observer_view import observer_setting_rows
from .observer_words import DISCRETISATION_WORDS, GAMMA_CONVENTION_WORDS
from .method_view import coverage_line, device_rows, method_rows, rule_rows
from .workflow_view import workflow_rows
from .region_view import region_view
from .blocker_words import blocker_words
from .trial_warnings import trial_warnings
from .speed_words import (
    PROVISIONAL_LEGEND,
    UNSUPPORTED_LEGEND,
    band_level,
    prediction_words,
    region_name,
    energy_speed_words,
    rule_tag,
    speed,
    tolerance_words,
)
from .view import (
    MISSING,
    NBSP,
    AppendixView,
    FileRow,
    ReportView,
    Row,
    SummaryRow,
    number,
    percent,
    speed_number,
)

TITLE = "ISO/TS 15066 engineering report"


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


def judged_limit(region: RegionResult) -> float:
    """[N] the limit the region's contacts and speeds are judged against: the transient limit,
    or the quasi-static one for the head under the default rule (``speed_force_limit``)."""
    return (region.speed_force_limit if region.speed_force_limit is not None
            else region.transient_force_limit)


def build_view(analysis: Analysis) -> ReportView:
    """Everything the templates print, as formatted text (see :mod:`.view`)."""
    overall = analysis.overall
    level = band_level(analysis)
    return ReportView(
        title=TITLE,
        campaign_id=analysis.campaign.id,
        campaign_rows=_campaign_rows(analysis),
        overall_verdict=overall.verdict,
        overall_statement=_overall_statement(analysis),
        overall_blockers=tuple(blocker_words(b) for b in overall.blockers),
        max_speed_rows=max_speed_rows(analysis, level),
        limiting_region=limiting_words(analysis),
        not_assessed=tuple(region_name(k) for k in overall.regions_not_assessed),
        summary=_summary(analysis),
        regions=tuple(region_view(analysis, r, i) for i, r in enumerate(analysis.regions)),
        actuators=actuator_views(analysis),
        appendix=_appendix(analysis),
        warnings=_warnings(analysis),
        max_speed_notes=max_speed_notes(analysis),
        plan=None if analysis.plan is None else plan_view(analysis.plan),
        tolerance_words=tolerance_words(analysis),
        speed_kind=("contact speeds of the robot at the contact point in mm/s"
                    if speed_axis.is_contact() else "motor speeds"),
        prediction_words=prediction_words(analysis),
        rule_rows=rule_rows(analysis),
        coverage=coverage_line(analysis.overall.force_verdict, analysis.overall.pressure_verdict),
        device_rows=device_rows(analysis.parameters.device),
        method_rows=method_rows(analysis),
        summary_legend=" ".join(filter(None, (
            UNSUPPORTED_LEGEND if any(
                b.unsupported for r in analysis.regions
                for b in (r.permissible_speed, r.allowed_speed, r.conservative_speed)) else "",
            PROVISIONAL_LEGEND if any(r.permissible_speed.provisional
                                      for r in analysis.regions) else ""))),
    )


# --------------------------------------------------------------------------- title page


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
    if analysis.missing_trials:
        rows.append(("Listed trials missing", str(len(analysis.missing_trials))))
    if analysis.skipped:
        rows.append(("Look-alike files not read", str(len(analysis.skipped))))
    rows += application_rows(analysis)
    return tuple(rows)


def actuator_params(analysis: Analysis, name: str | None) -> ActuatorParams:
    """The parameters of the actuator ``name`` (None: the campaign's single one)."""
    for assessed in analysis.actuators:
        if assessed.name == name:
            return assessed.parameters
    return analysis.parameters.actuator


def limiting_words(analysis: Analysis) -> str:
    """The limiting region of the maximum permissible speed (per actuator with several)."""
    overall = analysis.overall
    if analysis.actuators:
        return "; ".join(f"actuator {a.name}: " + (
            region_name(a.overall.limiting_region) if a.overall.limiting_region
            else f"none ({a.overall.status})") for a in analysis.actuators)
    return (region_name(overall.limiting_region) if overall.limiting_region
            else f"none ({overall.status})")


def application_rows(analysis: Analysis) -> tuple[Row, ...]:
    """The application and its operating speed (campaign.toml ``[application]``), or
    the request for one: the verdict is about that speed."""
    application = analysis.application
    given = {id(r): r.operating_speed_rpm for r in analysis.regions
             if r.operating_speed_rpm is not None}
    if application is None or not given:
        keys = ("operating_contact_speed_mm_s (or operating_contact_speed [m/s])"
                if speed_axis.is_contact() else
                "operating_speed_rpm (or operating_contact_speed)")
        return (("Operating speed", "not given: the campaign is characterised, not validated; "
                 f"give campaign.toml [application] {keys} for a verdict"),)
    rows: list[Row] = []
    if application.description:
        rows.append(("Application", application.description))

    def words(rpm: float, actuator: ActuatorParams) -> str:
        if speed_axis.is_contact():  # the contact speed as given: no actuator converts it
            return f"{speed_number(rpm)} at the contact point"
        contact = rpm / actuator.gear_ratio * iso.RAD_PER_S_PER_RPM * actuator.lever_arm
        return f"{speed_number(rpm)} motor ({number(contact, 3, 'm/s')} at the contact point)"

    common = application.operating_speed_rpm
    if common is not None:
        rows.append(("Operating speed", words(common, analysis.parameters.actuator)))
    for region in analysis.regions:
        rpm = given.get(id(region))
        if rpm is not None and (common is None or abs(rpm - common) > 1e-9):
            rows.append((f"Operating speed, {region.name}",
                         words(rpm, actuator_params(analysis, region.actuator))))
    unset = [r.name for r in sorted(analysis.regions, key=lambda r: (r.key, r.actuator or ""))
             if r.verdict != "NOT ASSESSED" and id(r) not in given]
    if unset:
        rows.append(("Operating speed not given for", ", ".join(unset)
                     + " (characterised, not validated)"))
    return tuple(rows) + workflow_rows(analysis)


def _overall_statement(analysis: Analysis) -> str:
    regions = analysis.regions
    # A region whose trials all lack an impact is NOT ASSESSED: never counted as assessed.
    # A head contact point kept out of reach by design is for information:
    # named apart, never counted among the passing ones.
    information = [r.name for r in regions if r.information_only]
    also = (f" For information only (head contact prevented by design): "
            f"{', '.join(information)}." if information else "")
    assessed = [r for r in regions if r.verdict != "NOT ASSESSED" and not r.information_only]
    failing = [r.name for r in assessed if r.verdict in ("FAIL", "NOT PERMISSIBLE")]
    if not regions:
        return "No body region was assessed: the campaign holds no analysable trial."
    if not assessed:
        return "No body region was assessed: no trial has an impact."
    if failing:
        return (f"{len(failing)} of {len(assessed)} assessed body regions fail: "
                f"{', '.join(failing)}." + also)
    verdict = analysis.overall.verdict
    if verdict == "INCOMPLETE":
        return (f"No assessed body region fails, but the campaign is incomplete, so it cannot "
                f"pass ({len(analysis.overall.blockers)} reasons below)." + also)
    if verdict == "CHARACTERISED":
        return ("No assessed body region fails: the campaign characterises the permissible "
                "speeds; give the application's operating speed for a verdict." + also)
    return f"All {len(assessed)} assessed body regions pass." + also


def rejected_line(path: str, reason: str) -> str:
    """``path: reason`` for a rejected file, the path once (readers' reasons begin with it).

    >>> rejected_line("x.mcap", "x.mcap: not a readable MCAP file")
    'x.mcap: not a readable MCAP file'
    >>> rejected_line("x.mcap", "truncated")
    'x.mcap: truncated'
    """
    return reason if reason.startswith(f"{path}: ") else f"{path}: {reason}"


def _warnings(analysis: Analysis) -> tuple[str, ...]:
    out = [f"{t.source_file}: {w}" for t in analysis.trials for w in trial_warnings(t)]
    out += ["rejected " + rejected_line(r.path, r.reason) for r in analysis.rejected]
    out += [f"not read: {f.path}: {f.reason}" for f in analysis.skipped]
    return tuple(out)


def _summary(analysis: Analysis) -> tuple[SummaryRow, ...]:
    rows = []
    for key, table_region in iso.BODY_REGIONS.items():
        # one row per actuator that assessed the region (its printed name says which)
        of_key = [r for r in analysis.regions if r.key == key]
        if not of_key:
            if key in analysis.overall.regions_not_assessed:
                # the limit from the table the analysis used (a lab's with --limits); a
                # record without it (older metrics.json): the package's, as judged
                limit = dict(analysis.overall.not_assessed_limits).get(
                    key, table_region.quasi_static_force_limit
                    if table_region.transient_contact_advised_against
                    else table_region.transient_force_limit)
                rows.append(SummaryRow(table_region.name, "0", MISSING, number(limit, 0, "N"),
                                       MISSING, MISSING, MISSING, "NOT ASSESSED", MISSING))
            continue
        rows += [SummaryRow(
            region=region.name,
            trials=str(region.n_trials),
            max_force=number(region.max_peak_force, 1, "N"),
            limit=number(judged_limit(region), 0, "N"),
            allowed_speed=speed(region.allowed_speed),
            conservative_speed=speed(region.conservative_speed),
            energy_speed=energy_speed_words(region),
            verdict=region.verdict,
            permissible_speed=speed(region.permissible_speed) + rule_tag(region.permissible_speed),
        ) for region in of_key]
    # Regions the ISO table does not know (never expected: readers reject them) still print.
    rows += [SummaryRow(r.name, str(r.n_trials), number(r.max_peak_force, 1, "N"),
                        number(judged_limit(r), 0, "N"), speed(r.allowed_speed),
                        speed(r.conservative_speed),
                        energy_speed_words(r), r.verdict,
                        speed(r.permissible_speed))
             for r in analysis.regions if r.key not in iso.BODY_REGIONS]
    return tuple(rows)


def _with_unit(text: str, unit: str) -> str:
    """A setting's value with its unit ("none": a setting not given has no unit)."""
    return f"{text}{NBSP}{unit}" if unit and text != "none" else text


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
        ("Band level 1 - alpha", f"two-sided {band_level(analysis)} (alpha = {settings.alpha:g}); "
                                 "the upper end of each band is a one-sided "
                                 f"{100 * (1 - settings.alpha / 2):g}{NBSP}% bound"),
        ("Tolerance bound", f"{tolerance_words(analysis)}: coverage p = {settings.coverage:g}, "
                            f"confidence 1 - alpha = {settings.confidence:g}"),
        ("Lack-of-fit test level", f"p < {settings.alpha:g} flags a model"),
        ("Impact threshold", f"{percent(settings.force_threshold_fraction, 0)} of the trial's "
                             f"peak, at least {settings.noise_multiple:g} x device noise"),
        ("Bounces merged within", number(settings.merge_gap, 3, "s")),
        ("Shortest impact", number(settings.min_impact_duration, 3, "s")),
        ("Quasi-static after onset", number(settings.quasi_static_delay, 2, "s")),
        ("Estimate baseline window", number(settings.baseline_window, 3, "s")),
        ("Impact window tail", number(settings.tail_window, 3, "s")),
        ("Observer discretisation", DISCRETISATION_WORDS[settings.observer_discretisation]),
        *observer_setting_rows(observer, analysis.parameters.observer_sources),
        ("Sign convention of gamma (Eq. 26)",
         GAMMA_CONVENTION_WORDS[analysis.observers.gamma.convention]),
        ("Maximum permissible speed stands on",
         f"{basis_words(analysis)} ({analysis.overall.basis})"),
    )
    versions = tuple((v.name, v.version) for v in analysis.versions)
    command = (shlex.join(analysis.command) if analysis.command
               else "(not run from the command line)")
    return AppendixView(
        files=tuple(files),
        rejected=tuple((r.path, r.reason) for r in analysis.rejected),
        skipped=tuple((f.path, f.reason) for f in analysis.skipped),
        settings=tuple((row.key, _with_unit(row.value, row.unit),
                        _with_unit(row.default, row.unit), row.changed)
                       for row in analysis.settings),
        parameter_rows=parameters,
        version_rows=versions,
        command_line=command,
    )
