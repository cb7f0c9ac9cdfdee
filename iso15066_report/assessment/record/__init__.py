"""The ``Analysis`` record: frozen dataclasses holding every number a report prints, their
JSON (pydantic ``TypeAdapter``) and the published ``metrics.schema.json``. Pure data: no
computation, no file reading beyond JSON. Import the types from this package
(``from iso15066_report.assessment.record import Analysis``), not from its modules.

Modules: :mod:`.analysis` (the root and the schema), :mod:`.trial`, :mod:`.measurement`,
:mod:`.fit`, :mod:`.observer`, :mod:`.region` (and the overall result), :mod:`.region_reasons`
(why a region's model and response), :mod:`.region_flags` (the findings on a region's page),
:mod:`.check_reasons` (why a limit check is what it is),
:mod:`.blocker`, :mod:`.design`, :mod:`.campaign`, :mod:`.plan` (and :mod:`.plan_reasons`: why
the next tests are what they are), :mod:`.validation`, :mod:`.verdicts`, :mod:`.serialisation`,
:mod:`.from_section` (a record from its campaign.toml section, the shared fields by name).

May import: :mod:`iso15066_report.core.standard`,
:mod:`iso15066_report.core.actuator`, :mod:`iso15066_report.core.observers` (the parameter types the record
embeds; pydantic).

``python3 -m iso15066_report.assessment.record`` regenerates ``iso15066_report/metrics.schema.json``.
"""

from .serialisation import SCHEMA_VERSION
from .from_section import from_section, shared_fields
from .verdicts import (
    Verdict,
    PASS,
    FAIL,
    NOT_ASSESSED,
    OverallVerdict,
    RegionVerdict,
    INCOMPLETE,
    CHARACTERISED,
    NOT_PERMISSIBLE,
    BoundStatus,
    ModelName,
    SpeedBound,
    SpeedReason,
    SpeedReasonCode,
    SPEED_REASON_CODES,
    EXTRAPOLATED,
    REFUTED_BY_FAILING_TRIALS,
    Check,
    SpeedBasis,
    TOLERANCE_BOUND,
    CAPPED_AT_TESTED_SPEED,
    NOT_DETERMINED_BASIS,
)
from .check_reasons import CheckReason, CheckReasonCode, CHECK_REASON_CODES
from .region_flags import RegionFlag, RegionFlagCode, REGION_FLAG_CODES
from .trial import (
    ObserverImpactMetrics, LevantCheck, FreeMotionResidual, ImpactResult, TrialResult,
    PressureSource, PRESSURE_SOURCES,
)
from .measurement import (PlausibilityFlag, FLAG_KINDS, PressureMapResult, PressureHeatMap,
                          FilterFinding, FILTER_FINDING_KINDS, ForceModelRatio)
from .fit import (Band, Diagnostic, DiagnosticCode, DIAGNOSTIC_CODES, LackOfFit, LackOfFitCode,
                  LACK_OF_FIT_CODES, ForceSpeedFit)
from .region_reasons import (ModelReason, ModelReasonCode, MODEL_REASON_CODES, ResponseReason,
                             ResponseReasonCode, RESPONSE_REASON_CODES, CampaignKindReason,
                             CampaignKindCode, CAMPAIGN_KIND_CODES, TrialsReason,
                             TrialsReasonCode, TRIALS_REASON_CODES, VerdictReason,
                             VerdictReasonCode, VERDICT_REASON_CODES)
from .observer import (
    ObserverAggregate,
    Gamma,
    Trace,
    ObserverMode,
    RestSegment,
    LevantSummary,
    FreeMotionSummary,
    ObserverComparison,
    ObserverFiltering,
    FilteringCode,
    FILTERING_CODES,
    PeakSmoothing,
    SmoothingCode,
    SMOOTHING_CODES,
    GammaConvention,
    GAMMA_CONVENTIONS,
    LevantViolation,
)
from .validation import (CampaignKind, ValidationReason, ValidationReasonCode,
                         VALIDATION_REASON_CODES, ValidationResult, ValidationRule)
from .blocker import BLOCKER_KINDS, Blocker
from .region import RegionResult, OverallResult
from .design import BandwidthGrid, ActuatorDesign
from .campaign import (
    CampaignInfo,
    AnalysisSettings,
    DeviceInfo,
    AnalysisParameters,
    ObserverSetting,
    InputFile,
    RejectedInput,
    SettingRow,
    SkippedInput,
    PackageVersion,
    ApplicationInfo,
    ObserverDiscretisation,
    DISCRETISATION_CODES,
)
from .plan import PlannedPoint, RegionPlan, NextTests, PlanBasis, DesignCriterion, LimitBasis
from .plan_reasons import (PointReason, PointReasonCode, POINT_REASON_CODES, BracketReason,
                           BracketReasonCode, BRACKET_REASON_CODES, PriorSource,
                           ConfirmationReason, ConfirmationReasonCode,
                           CONFIRMATION_REASON_CODES, PlanNote, PlanNoteCode, PLAN_NOTE_CODES)
from .analysis import ActuatorAssessment, Analysis, SCHEMA_FILE, write_json_schema, json_schema

__all__ = ["ActuatorAssessment", "SCHEMA_VERSION", "Verdict", "PASS", "FAIL", "NOT_ASSESSED", "OverallVerdict",
           "RegionVerdict", "INCOMPLETE", "CHARACTERISED", "NOT_PERMISSIBLE", "BoundStatus", "ModelName",
           "SpeedBasis", "TOLERANCE_BOUND", "CAPPED_AT_TESTED_SPEED", "NOT_DETERMINED_BASIS",
           "SpeedBound", "SpeedReason", "SpeedReasonCode", "SPEED_REASON_CODES", "EXTRAPOLATED",
           "REFUTED_BY_FAILING_TRIALS", "Check", "CheckReason", "CheckReasonCode",
           "CHECK_REASON_CODES", "ObserverImpactMetrics", "LevantCheck", "FreeMotionResidual",
           "ImpactResult", "ForceModelRatio", "PlausibilityFlag", "FLAG_KINDS", "PressureMapResult",
           "PressureHeatMap", "FilterFinding", "FILTER_FINDING_KINDS", "TrialResult", "PressureSource", "PRESSURE_SOURCES", "Band",
           "Diagnostic", "LackOfFit", "ForceSpeedFit",
           "DiagnosticCode", "DIAGNOSTIC_CODES", "LackOfFitCode", "LACK_OF_FIT_CODES",
           "RegionFlag", "RegionFlagCode", "REGION_FLAG_CODES",
           "ModelReason", "ModelReasonCode", "MODEL_REASON_CODES", "ResponseReason",
           "ResponseReasonCode", "RESPONSE_REASON_CODES", "CampaignKindReason",
           "CampaignKindCode", "CAMPAIGN_KIND_CODES", "TrialsReason", "TrialsReasonCode",
           "TRIALS_REASON_CODES", "VerdictReason", "VerdictReasonCode", "VERDICT_REASON_CODES",
           "ObserverAggregate", "Gamma", "Trace", "ObserverMode", "RestSegment",
           "LevantSummary", "FreeMotionSummary", "ObserverComparison", "ObserverFiltering",
           "FilteringCode", "FILTERING_CODES", "PeakSmoothing", "SmoothingCode",
           "SMOOTHING_CODES", "GammaConvention", "GAMMA_CONVENTIONS", "LevantViolation",
           "ObserverDiscretisation", "DISCRETISATION_CODES", "RegionResult",
           "CampaignKind", "ValidationResult", "ValidationRule", "ValidationReason",
           "ValidationReasonCode", "VALIDATION_REASON_CODES",
           "Blocker", "BLOCKER_KINDS", "OverallResult", "BandwidthGrid", "ActuatorDesign", "CampaignInfo",
           "AnalysisSettings", "DeviceInfo", "AnalysisParameters", "ObserverSetting", "InputFile", "RejectedInput",
           "SettingRow", "SkippedInput", "PlannedPoint", "RegionPlan", "NextTests",
           "PlanBasis", "DesignCriterion", "LimitBasis", "PointReason", "PointReasonCode",
           "POINT_REASON_CODES", "BracketReason", "BracketReasonCode", "BRACKET_REASON_CODES",
           "PriorSource", "ConfirmationReason", "ConfirmationReasonCode",
           "CONFIRMATION_REASON_CODES", "PlanNote", "PlanNoteCode", "PLAN_NOTE_CODES",
           "PackageVersion", "ApplicationInfo", "Analysis", "SCHEMA_FILE", "write_json_schema",
           "json_schema", "from_section", "shared_fields"]
