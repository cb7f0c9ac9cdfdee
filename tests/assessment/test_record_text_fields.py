"""Every text field of metrics.json is a name, the lab's own text, a reader's message about a
file, a command line or a code: never a sentence the analysis wrote. The report writes every
sentence (report/); a sentence stored by the assessment would be read back by program logic
sooner or later, and a change of wording would change the schema.

Each field whose type holds ``str`` (a ``Literal`` is a code that pydantic checks) is listed
below under what it holds, so a new text field fails :func:`test_every_text_field_is_classified`
until someone says which it is; a code field typed plain ``str`` lists its values, and the
analysed campaigns must not hold any other.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from pathlib import Path

import pytest

from iso15066_report.assessment.campaign.pipeline import analyze
from iso15066_report.assessment.record import (BLOCKER_KINDS, FILTER_FINDING_KINDS, FLAG_KINDS,
                                               Analysis)
from iso15066_report.assessment.record.verdicts import BoundStatus

REPO = Path(__file__).resolve().parents[2]

#: Identifiers and names: trial ids, region and location keys and names, files, hashes,
#: package names and versions, observer names.
NAMES = {
    "CampaignInfo.id", "CampaignInfo.folder", "CampaignInfo.date", "CampaignInfo.photos",
    "AnalysisSettings.limits_edition", "AnalysisSettings.limits_file",
    "AnalysisSettings.limits_sha256", "LimitDeviation.region", "ObserverSetting.key",
    "InputFile.path", "InputFile.sha256", "RejectedInput.path", "SkippedInput.path",
    "TrialResult.trial_id", "TrialResult.source_file", "TrialResult.sha256",
    "TrialResult.body_region", "TrialResult.online_observer", "TrialResult.location_name",
    "TrialResult.contact_point", "TrialResult.actuator", "CheckReason.file",
    "PressureMapResult.file", "PressureMapResult.sha256", "ObserverImpactMetrics.observer",
    "RegionResult.key", "RegionResult.name", "RegionResult.trial_ids",
    "RegionResult.force_filter_trials", "RegionResult.characterisation_trials",
    "RegionResult.actuator", "RegionResult.unanalysed_trials", "RegionResult.contact_point",
    "BodyRegion.key", "BodyRegion.name", "BodyArea.name", "Diagnostic.name",
    "SpeedReason.names", "SpeedReason.names_at_speed", "SpeedReason.region",
    "TrialsReason.worst", "VerdictReason.worst", "VerdictReason.trial_ids",
    "VerdictReason.unanalysed", "VerdictReason.unassessed", "ObserverAggregate.observer",
    "Trace.trial_id", "Trace.source_file", "RestSegment.trial_id", "LevantViolation.trial_id",
    "FreeMotionSummary.flagged", "PressureHeatMap.trial_id", "ValidationResult.trial_ids",
    "ValidationReason.worst", "OverallResult.limiting_region",
    "OverallResult.point_limiting_region", "OverallResult.regions_not_assessed",
    "OverallResult.regions_without_bound", "OverallResult.not_assessed_limits",
    "Blocker.files", "Blocker.regions", "Blocker.trials", "PackageVersion.name",
    "PackageVersion.version", "Analysis.missing_trials", "RegionPlan.key", "RegionPlan.name",
    "RegionPlan.actuator", "PointReason.trials", "NextTests.twin_file",
    "ApplicationInfo.region_speeds_rpm", "ActuatorAssessment.name", "DeviceInfo.spring_rates",
    "RegionFlag.region", "RegionFlag.trial_id",
}
#: Where the standard's limits come from: "ISO/TS 15066:2016 Table A.2 row 1 (...)", or the
#: lab's limits table's row.
CITATIONS = {"BodyArea.source", "BodyRegion.source"}
#: The lab's own text, printed as written: campaign.toml (device, approvals, application, the
#: settings table's values) and the reasons it gives.
LAB_TEXT = {
    "CampaignInfo.device", "CampaignInfo.fields", "CampaignInfo.approvals", "DeviceInfo.name",
    "DeviceInfo.serial", "DeviceInfo.calibration_date", "DeviceInfo.certificate",
    "DeviceInfo.force_uncertainty_reason", "DeviceInfo.pad", "VerdictReason.statement",
    "ApplicationInfo.description", "ApplicationInfo.head_contact_prevented_by_design",
    "SettingRow.key", "SettingRow.value", "SettingRow.unit", "SettingRow.default",
}
#: A reader's message about one file (io: why a file was not read, what it warns of, a
#: [trials] row contradicting the file's record), kept as the reader wrote it.
READER_MESSAGES = {
    "RejectedInput.reason", "SkippedInput.reason", "TrialResult.warnings",
    "TrialResult.python_warnings", "PlausibilityFlag.detail", "Blocker.details",
}
#: Command lines.
COMMANDS = {"Analysis.command", "NextTests.simulate_command"}
#: Codes typed plain ``str``, with every value they may hold.
CODES: dict[str, set[str]] = {
    "AnalysisSettings.decision_rule": {"guarded acceptance", "simple acceptance"},
    "AnalysisSettings.head_transient_limit": {"quasi-static", "transient"},
    "AnalysisSettings.force_filter_source": {"package default", "campaign.toml [analysis]"},
    "LimitDeviation.quantity": {"quasi_static_force", "quasi_static_pressure",
                                "transient_multiplier", "spring_constant", "effective_mass",
                                "location_missing", "location_added"},
    "ObserverSetting.source": {"table_2", "campaign", "tune", "command_line",
                               "package_default"},
    "Check.name": {"transient force", "quasi-static force", "transient pressure",
                   "quasi-static pressure"},
    "Check.unit": {"N", "Pa"},
    "CheckReason.unit": {"", "N", "Pa"},
    "Check.decision": {"", "conforming", "not proven", "nonconforming"},
    "PlausibilityFlag.kind": set(FLAG_KINDS),
    "FilterFinding.kind": set(FILTER_FINDING_KINDS),
    "Blocker.kind": set(BLOCKER_KINDS),
    "Blocker.status": {"not stated", "zero without reason"},
    "SpeedReason.status": {"", *typing.get_args(BoundStatus)},
    "VerdictReason.given": {"", "analysed", "assessed"},
    "RegionResult.speed_limit_basis": {"transient", "quasi-static"},
    "RegionResult.energy_model_lower": {"", "J_hat", "J_d"},
    "OverallResult.basis": {"tolerance_speed"},
}

CLASSES = (NAMES, CITATIONS, LAB_TEXT, READER_MESSAGES, COMMANDS, set(CODES))


def _holds_str(annotation: object) -> bool:
    """Whether a field's type holds plain ``str`` (a Literal does not)."""
    if annotation is str:
        return True
    return any(_holds_str(a) for a in typing.get_args(annotation)
               if a is not Ellipsis and typing.get_origin(annotation) is not typing.Literal)


def text_fields() -> dict[str, type]:
    """``{"Record.field": record}`` for every text field of the records under Analysis."""
    seen: set[type] = set()
    found: dict[str, type] = {}

    def walk(record: type) -> None:
        if record in seen or not dataclasses.is_dataclass(record):
            return
        seen.add(record)
        hints = typing.get_type_hints(record)
        for field in dataclasses.fields(record):
            if _holds_str(hints[field.name]):
                found[f"{record.__name__}.{field.name}"] = record
            stack = [hints[field.name]]
            while stack:
                annotation = stack.pop()
                if isinstance(annotation, type):
                    walk(annotation)
                stack.extend(typing.get_args(annotation))

    walk(Analysis)
    return found


def test_every_text_field_is_classified() -> None:
    fields = set(text_fields())
    assert len(fields) > 100  # the walk reached the records (119 text fields at writing)
    listed = [name for group in CLASSES for name in group]
    assert len(listed) == len(set(listed)), "a field is listed twice"
    assert fields - set(listed) == set(), "a new text field: say what it holds"
    assert set(listed) - fields == set(), "listed, but no longer a text field"


def field_values(analysis: Analysis) -> dict[str, set[str]]:
    """``{"Record.field": every text it holds}`` over ``analysis`` (tuples and records walked)."""
    values: dict[str, set[str]] = {}

    def collect(name: str, value: object) -> None:
        if isinstance(value, str):
            values.setdefault(name, set()).add(value)
        elif isinstance(value, (tuple, list)):
            for item in value:
                collect(name, item)
        else:
            walk(value)

    def walk(record: object) -> None:
        if dataclasses.is_dataclass(record):
            for field in dataclasses.fields(record):
                collect(f"{type(record).__name__}.{field.name}", getattr(record, field.name))
        elif isinstance(record, (tuple, list)):
            for item in record:
                walk(item)

    walk(analysis)
    return values


@pytest.fixture(scope="module")
def csv_analysis() -> Analysis:
    """tests/csv_campaign: a CSV campaign with flags, a rejected input and blockers."""
    return analyze(REPO / "tests" / "csv_campaign")


def test_code_fields_hold_only_their_codes(sample_analysis, csv_analysis) -> None:
    for analysis in (sample_analysis, csv_analysis):
        values = field_values(analysis)
        for name, codes in CODES.items():
            assert values.get(name, set()) <= codes, name
    # the walk saw the records: the sample's checks, blockers and the CSV campaign's flags
    sample, csv = field_values(sample_analysis), field_values(csv_analysis)
    assert sample["Check.name"] == CODES["Check.name"]
    assert sample["AnalysisSettings.decision_rule"] == {"guarded acceptance"}
    assert csv["Blocker.kind"] and csv["Blocker.kind"] <= set(BLOCKER_KINDS)
