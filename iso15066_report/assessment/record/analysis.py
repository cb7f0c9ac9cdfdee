"""The root of the ``Analysis`` record (what :func:`iso15066_report.analyze` returns) and its schema.

Everything the report prints lives in this package; renderers never recompute. This module
holds the root (:class:`Analysis`) and the JSON Schema of ``metrics.json``; the branches are in
:mod:`.trial`, :mod:`.measurement`, :mod:`.fit`, :mod:`.observer`, :mod:`.region`,
:mod:`.design`, :mod:`.campaign`, :mod:`.plan`, the verdict words and :class:`SpeedBound` in
:mod:`.verdicts`, the pydantic JSON machinery in :mod:`.serialisation`. The tree is::

    Analysis
    ├── campaign: CampaignInfo            identifiers, campaign date from the logs
    ├── parameters: AnalysisParameters    actuator, controller, observer, analysis settings
    ├── inputs: InputFile...              every input file with its SHA-256 and status
    ├── rejected: RejectedInput...        files that could not be analysed, with the reason
    ├── skipped: SkippedInput...          look-alike files not read; missing_trials: [trials] absent
    ├── trials: TrialResult...            one row per trial (speed, repetition, peak force, ...)
    │   └── impacts: ImpactResult...      each impact: checks and per-observer metrics
    ├── regions: RegionResult...          per assessed body region: fits, bands, speeds, verdict
    │   ├── fits: ForceSpeedFit x 2       "intercept" and "origin" models (Eq. 27)
    │   └── observers: ObserverComparison aggregates per observer, gamma, a representative trace
    ├── observers: ObserverComparison     the same aggregates over the whole campaign
    ├── overall: OverallResult            maximum permissible speed, limiting region
    ├── versions: PackageVersion...       package and dependency versions
    ├── actuator_design: ActuatorDesign   inertia breakdown, bandwidths, Figure 3 (BandwidthGrid)
    └── plan: NextTests                    next tests per region: bracket, design, confirmation

Conventions: SI units inside, ``_rpm`` suffix for motor speeds in rpm; a speed that cannot be
given as a number is a :class:`SpeedBound` with a ``status`` other than ``"bounded"`` and
``speed_rpm`` None ("not bounded", "insufficient data"), never a number. Missing floats are
None, never NaN, so the JSON is standard JSON.

:meth:`Analysis.to_json` and :meth:`Analysis.from_json` round-trip losslessly
(``Analysis.from_json(a.to_json()) == a``); floats are written with Python's shortest repr.

Examples
--------
>>> from iso15066_report.assessment.record import SpeedBound, SpeedReason
>>> bound = SpeedBound(status="not bounded", speed_rpm=None,
...                    reasons=(SpeedReason("band_not_rising"),))
>>> SpeedBound.from_dict(bound.to_dict()) == bound
True
>>> bound.is_number
False
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from .campaign import (
    AnalysisParameters, ApplicationInfo, CampaignInfo, InputFile, PackageVersion,
    RejectedInput, SettingRow, SkippedInput,
)
from .design import ActuatorDesign
from .measurement import FILTER_FINDING_KINDS, FLAG_KINDS, ForceModelRatio
from .observer import ObserverComparison
from .plan import NextTests
from .plan_reasons import PLAN_REASON_CODES
from .region import OverallResult, RegionResult
from .serialisation import SCHEMA_VERSION, Serialisable, dump_json, load_json, type_adapter
from .trial import PRESSURE_SOURCES, TrialResult
from .fit import DIAGNOSTIC_CODES, LACK_OF_FIT_CODES
from .region_reasons import (CAMPAIGN_KIND_CODES, MODEL_REASON_CODES, RESPONSE_REASON_CODES,
                             TRIALS_REASON_CODES, VERDICT_REASON_CODES)
from .blocker import BLOCKER_KINDS
from .check_reasons import CHECK_REASON_CODES
from .region_flags import REGION_FLAG_CODES
from .validation import VALIDATION_REASON_CODES
from .verdicts import SPEED_REASON_CODES
from .observer import FILTERING_CODES, GAMMA_CONVENTIONS, SMOOTHING_CODES
from .campaign import DISCRETISATION_CODES

#: The records whose ``code`` the schema publishes with each code's meaning.
PUBLISHED_CODES: dict[str, dict[str, str]] = {
    "SpeedReason": SPEED_REASON_CODES, "ModelReason": MODEL_REASON_CODES,
    "ResponseReason": RESPONSE_REASON_CODES, "LackOfFit": LACK_OF_FIT_CODES,
    "Diagnostic": DIAGNOSTIC_CODES, "CampaignKindReason": CAMPAIGN_KIND_CODES,
    "TrialsReason": TRIALS_REASON_CODES, "VerdictReason": VERDICT_REASON_CODES,
    "ValidationReason": VALIDATION_REASON_CODES, "CheckReason": CHECK_REASON_CODES,
    "RegionFlag": REGION_FLAG_CODES,
    **PLAN_REASON_CODES}
#: Other coded fields the schema publishes with each code's meaning, as (record, field).
PUBLISHED_FIELD_CODES: dict[tuple[str, str], dict[str, str]] = {
    ("ObserverFiltering", "code"): FILTERING_CODES, ("PeakSmoothing", "code"): SMOOTHING_CODES,
    ("Gamma", "convention"): GAMMA_CONVENTIONS,
    ("AnalysisSettings", "observer_discretisation"): DISCRETISATION_CODES,
    ("TrialResult", "pressure_source"): PRESSURE_SOURCES}
#: The records whose ``kind`` the schema publishes with each kind's meaning and the fields it
#: uses.
PUBLISHED_KINDS: dict[str, dict[str, str]] = {
    "Blocker": BLOCKER_KINDS, "PlausibilityFlag": FLAG_KINDS,
    "FilterFinding": FILTER_FINDING_KINDS}
from ...core.actuator.model import ActuatorParams


@dataclass(frozen=True)
class ActuatorAssessment(Serialisable):
    """One named actuator of a campaign (``[actuators.NAME]``) and what its trials give.

    The permissible speed depends on the actuator (reflected inertia, gear ratio, lever arm),
    so trials of different actuators are never pooled in one force-speed fit: each actuator
    has its own regions (:attr:`RegionResult.actuator`) and its own maximum.

    Attributes
    ----------
    name : str
        The ``NAME`` of ``[actuators.NAME]``.
    parameters : ActuatorParams
        What its trials were analysed with.
    design : ActuatorDesign or None
        Its design record (the report prints one actuator section per actuator).
    overall : OverallResult
        Verdict and maximum permissible speed over this actuator's regions only (motor, load
        and contact speed of this actuator, its limiting region); its blockers are those of
        its regions (the campaign's ``overall`` holds every blocker).
    n_trials : int
        Trials analysed with it.
    """

    name: str
    parameters: ActuatorParams
    design: ActuatorDesign | None
    overall: OverallResult
    n_trials: int


@dataclass(frozen=True)
class Analysis(Serialisable):
    """Everything :func:`~iso15066_report.assessment.campaign.pipeline.analyze` found for one campaign.

    Attributes
    ----------
    schema_version : int
    campaign : CampaignInfo
    parameters : AnalysisParameters
    inputs : tuple of InputFile
        Sorted by path.
    rejected : tuple of RejectedInput
        Sorted by path.
    trials : tuple of TrialResult
        Sorted by region (table order), speed, repetition, file.
    regions : tuple of RegionResult
        Assessed regions in the standard's order (head to feet).
    observers : ObserverComparison
        Aggregates over every impact of the campaign (trace None).
    overall : OverallResult
    versions : tuple of PackageVersion
        This package first, then its dependencies.
    command : tuple of str
        The command line that produced it (filled by the CLI; empty from Python).
    actuator_design : ActuatorDesign or None
        Inertia breakdown, sensitivities, bandwidths and Figure 3 of ``parameters.actuator``
        (the report's actuator section); None leaves the section out.
    skipped : tuple of SkippedInput
        Look-alike files not read (sorted by path).
    missing_trials : tuple of str
        ``[trials]`` entries of campaign.toml whose file is absent: the campaign cannot PASS.
    settings : tuple of SettingRow
        Every ``[analysis]``, ``[validation]`` and ``[mapping]`` setting, changed ones marked.
    plan : NextTests or None
        The next tests (:func:`iso15066_report.assessment.plan.plan.plan_tests`); None leaves the report's
        "Next tests" section out.
    application : ApplicationInfo or None
        campaign.toml ``[application]``; None when the campaign gives none (characterised).
    actuators : tuple of ActuatorAssessment
        One per named actuator (``[actuators.NAME]``), in name order: its parameters, design
        and maximum permissible speed; empty for the single unnamed ``[actuator]`` (then
        ``parameters.actuator``, ``actuator_design`` and ``overall`` say it).
    force_model_ratio : ForceModelRatio or None
        The trials' measured-to-model force ratio, its mean and scatter (None: no trial has
        one).
    speed_axis : str
        The unit of every trial speed, fit, bound and permissible speed in this record (the
        fields named ``..._rpm`` included): ``"motor_rpm"``, the commanded motor speed [rpm]
        of an actuator rig, or ``"contact_speed_mm_s"``, the contact speed [mm/s] of a robot
        arm whose motor signals are not recorded (no actuator: no rpm, no conversion, no
        energy-model speed). Set by campaign.toml ``[trials]`` ``speed_rpm`` or ``speed_mm_s``.
    """

    schema_version: int
    campaign: CampaignInfo
    parameters: AnalysisParameters
    inputs: tuple[InputFile, ...]
    rejected: tuple[RejectedInput, ...]
    trials: tuple[TrialResult, ...]
    regions: tuple[RegionResult, ...]
    observers: ObserverComparison
    overall: OverallResult
    versions: tuple[PackageVersion, ...]
    command: tuple[str, ...] = ()
    actuator_design: ActuatorDesign | None = None
    skipped: tuple[SkippedInput, ...] = ()
    missing_trials: tuple[str, ...] = ()
    settings: tuple[SettingRow, ...] = ()
    plan: NextTests | None = None
    application: ApplicationInfo | None = None
    actuators: tuple[ActuatorAssessment, ...] = ()
    force_model_ratio: ForceModelRatio | None = None
    speed_axis: Literal["motor_rpm", "contact_speed_mm_s"] = "motor_rpm"

    def to_json(self, indent: int | None = 1) -> str:
        """JSON text; lossless (floats by shortest repr), keys in field order, no NaN."""
        return dump_json(self, indent)

    @classmethod
    def from_json(cls, text: str) -> "Analysis":
        """Inverse of :meth:`to_json`."""
        data = json.loads(text)
        version = data.get("schema_version") if isinstance(data, dict) else None
        if version != SCHEMA_VERSION:
            raise ValueError(
                f"metrics JSON has schema_version {version!r}; this package reads {SCHEMA_VERSION}"
            )
        return load_json(cls, text)

    def region(self, key: str) -> RegionResult:
        """The result of one assessed region by canonical key."""
        for candidate in self.regions:
            if candidate.key == key:
                return candidate
        raise KeyError(key)

    def trials_in(self, region: RegionResult) -> tuple[TrialResult, ...]:
        """The trial rows of one assessed region: its body region, its actuator."""
        return tuple(t for t in self.trials
                     if t.body_region == region.key and t.actuator == region.actuator)

    def trials_of(self, key: str) -> tuple[TrialResult, ...]:
        """The trial rows of one region, in table order."""
        return tuple(t for t in self.trials if t.body_region == key)


#: The committed JSON Schema of ``metrics.json`` (shipped inside the package).
SCHEMA_FILE = Path(__file__).resolve().parents[2] / "metrics.schema.json"


def write_json_schema(path: Path = SCHEMA_FILE) -> Path:
    """Write :func:`json_schema` to ``path`` (default the shipped ``metrics.schema.json``).

    Regenerate after changing a record: ``python3 -m iso15066_report.assessment.record``.
    """
    path.write_text(json.dumps(json_schema(), indent=1, ensure_ascii=False) + "\n",
                    encoding="utf-8")
    return path


def json_schema() -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of ``metrics.json``, generated from :class:`Analysis`
    (committed as ``metrics.schema.json``; a test fails when the two differ)."""
    schema = type_adapter(Analysis).json_schema(mode="serialization")
    # each reason code with its meaning (the same values as the enum pydantic writes)
    published = {**{(record, "code"): codes for record, codes in PUBLISHED_CODES.items()},
                 **PUBLISHED_FIELD_CODES}
    for (record, field), codes in published.items():
        code = schema["$defs"][record]["properties"][field]
        values = code.pop("enum") if "enum" in code else [code.pop("const")]  # one code: const
        assert set(values) == set(codes), (record, field)
        code["oneOf"] = [{"const": key, "description": meaning} for key, meaning in codes.items()]
    # each blocker, flag and filter finding kind with its meaning and the fields it uses
    for record, kinds in PUBLISHED_KINDS.items():
        schema["$defs"][record]["properties"]["kind"]["oneOf"] = [
            {"const": key, "description": meaning} for key, meaning in kinds.items()]
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = f"https://iso15066-report/metrics.schema.v{SCHEMA_VERSION}.json"
    return schema
