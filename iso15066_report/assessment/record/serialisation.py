"""The records' JSON: a mixin giving every record ``to_dict``/``from_dict`` through a pydantic
``TypeAdapter`` of its dataclass (strict decoding, unknown keys refused, no NaN), and the
version of the JSON layout.
"""

from __future__ import annotations

import functools
import json
from typing import Any, TypeVar

from pydantic import TypeAdapter, ValidationError


#: Version of the JSON layout below; bump when a field is added, removed or changes meaning
#: (the reader is strict: unknown keys are errors). 2: ``SpeedBound.unsupported`` and
#: ``OverallResult.point_unsupported`` (a fit's speed refuted by a failing tested speed),
#: ``RegionPlan.status`` "capped". 3: the force filter (``AnalysisSettings.force_filter*``,
#: ``raw_peak_force`` of impacts and trials, ``TrialResult.force_filter_findings``) and the
#: ``InputFile.status`` "limits". 4: named actuators (``TrialResult.actuator``,
#: ``RegionResult.actuator``, ``Analysis.actuators``, ``OverallResult.status`` "per actuator").
#: 5: speeds on incomplete data (``SpeedBound.provisional``, ``RegionResult.unanalysed_trials``
#: and ``speed_without_unanalysed``, ``OverallResult.provisional`` and ``provisional_note``,
#: ``PlannedPoint.purpose`` "missing", ``RegionPlan.actuator``). 6: lab workflow:
#: ``DeviceInfo.force_uncertainty_reason``, ``RegionResult.campaign_kind``,
#: ``campaign_kind_reason`` and ``validation`` (:class:`ValidationResult`), the region verdict
#: "INCOMPLETE", ``AnalysisSettings.validation_rule``, ``TrialResult.motor_signals``, the
#: ``contact_point`` of ``RegionResult`` and ``TrialResult``, ``RegionPlan.status``
#: "validation". 7: ``AnalysisSettings.limits_laxer`` (a lab table's values
#: laxer than the package's), ``AnalysisSettings.force_model_tolerance``,
#: ``TrialResult.model_force_ratio`` and ``Analysis.force_model_ratio``.
#: 8: the certificate: ``CampaignInfo.simulated``, ``approvals`` and ``photos``,
#: the input status "photo". 9: the speed axis (``Analysis.speed_axis``: every ``..._rpm``
#: speed is in its unit, rpm or the contact speed in mm/s), ``RegionResult.energy_model`` and
#: ``energy_model_reflected`` None without an actuator (a contact-speed campaign).
#: 10: codes and numbers instead of sentences: ``SpeedBound.note`` replaced by ``reasons``
#: (:class:`SpeedReason`, a code and the numbers it needs, the report words them),
#: ``OverallResult.note``, ``point_note`` and ``provisional_note`` by ``reasons``,
#: ``point_reasons`` and ``provisional_reasons``; ``Blocker.message`` removed, a blocker is
#: its ``kind`` (:data:`BLOCKER_KINDS`) and the names and numbers it found (``files``,
#: ``details``, ``regions``, ``trials``, ``speed``, ``speeds``, ``at_speeds``,
#: ``repetitions``, ``needed``, ``count``, ``of``, ``value``, ``threshold``, ``ratio``,
#: ``status``, ``correlations``, ``byte_equal``); ``FreeMotionSummary.note`` removed; ``RegionResult.body_region`` (the
#: :class:`BodyRegion` used) replaces its copied ``quasi_static_force_limit``,
#: ``transient_force_limit``, ``spring_constant``, ``human_mass`` and
#: ``transient_contact_advised_against``; ``RegionResult.chosen_model_reason`` and
#: ``peak_chosen_model_reason`` replaced by ``chosen_model_reasons`` and
#: ``peak_chosen_model_reasons`` (:class:`ModelReason`), ``response_reason`` a
#: :class:`ResponseReason`, ``campaign_kind_reason`` a :class:`CampaignKindReason`,
#: ``LackOfFit.note`` and ``Diagnostic.note`` by their ``code``; ``TrialResult.location_note``
#: by ``location_source`` (``named`` or ``most_conservative``); ``RegionResult.verdict_reason``
#: a :class:`VerdictReason` (its trials' :class:`TrialsReason`), carried by an
#: ``operating_speed_not_confirmed`` blocker as ``Blocker.reason``; ``ValidationResult.reason``
#: a :class:`ValidationReason`, carried by a ``validation_repetitions`` blocker with its
#: validation (``Blocker.validation``).
#: Measurement findings are a kind and figures: ``PlausibilityFlag.message`` removed (``time``,
#: ``force``, ``duration``, ``rate``, ``at_start`` and the reader's ``detail`` added),
#: ``FilterFinding.message`` removed (``impact``, ``time``, the peaks, ``limit``,
#: ``half_width``, ``needed_cutoff``, ``cutoff``, ``nyquist`` added),
#: ``FreeMotionResidual.note`` removed; ``TrialResult.warnings`` holds only the reader's
#: warnings (``python_warnings`` and ``ImpactResult.outside_control_onset`` added);
#: ``Blocker.flags`` and ``RegionResult.force_filter_trials`` added.
#:
#: ``Check.note`` replaced by ``reasons`` (:class:`CheckReason`), ``TrialResult.note`` by
#: ``reason``, ``ImpactResult.kind_note`` by ``rest_window`` and ``RestSegment.note`` by
#: ``window``; a ``trial_not_assessed`` blocker carries ``trial_reasons``;
#: ``TrialResult.pressure_source`` a code (:data:`PressureSource`).
#:
#: (10, plan notes) ``PlannedPoint.note`` replaced by ``reason`` (:class:`PointReason`),
#: ``RegionPlan.bracket_note`` by ``bracket_reasons`` (:class:`BracketReason`),
#: ``confirmation_basis`` by ``confirmation_reason`` (:class:`ConfirmationReason`), ``note``
#: by ``notes`` (:class:`PlanNote`), ``limit_name`` by ``limit_basis``; ``NextTests.basis``
#: and ``criterion`` codes, with ``alpha``, ``coverage``, ``confidence``, ``window`` and
#: ``candidates``.
#:
#: (10, observer method statements) ``ObserverComparison.filtering`` and
#: ``ObserverMode.filtering`` an :class:`ObserverFiltering` (``code`` ``as_configured`` or
#: ``identical_filtering``, ``lowpass_cutoff_hz``), ``ObserverComparison.smoothing`` a
#: :class:`PeakSmoothing` (``half_width_fraction``, ``min_samples``), ``Gamma.convention`` the
#: code ``ratio_minus_one``, ``LevantSummary.violated`` of :class:`LevantViolation`
#: (``trial_id``, ``impact_index``, ``required_gain``), ``AnalysisSettings.observer_discretisation``
#: the code ``log_sample_period``.
#:
#: (10, region flags) ``RegionResult.flags``: each a :class:`RegionFlag` (``code``
#: ``few_repetitions``, ``spring_rate_differs``, ``energy_model_correction``,
#: ``energy_model_correction_not_applied`` or ``contact_speed_differs``, with ``region``,
#: ``trial_id``, ``speeds``, ``counts``, ``minimum``, ``rate``, ``spring_constant``,
#: ``difference``, ``tolerance``, ``factor``, ``commanded_rpm``, ``measured_rpm``), was a sentence.
SCHEMA_VERSION = 10


_T = TypeVar("_T", bound="Serialisable")


class Serialisable:
    """Mixin: ``to_dict``/``from_dict`` through a pydantic ``TypeAdapter`` of the dataclass.

    Decoding is strict (a number is not a string or a boolean, a status is one of its literals)
    and unknown keys are errors (``__pydantic_config__``); encoding refuses NaN and infinities
    (missing values are None).
    """

    __pydantic_config__ = {"extra": "forbid"}

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able dict (tuples become lists, nested dataclasses dicts)."""
        return json.loads(dump_json(self))  # type: ignore[no-any-return]

    @classmethod
    def from_dict(cls: type[_T], data: dict[str, Any]) -> _T:
        """Inverse of :meth:`to_dict`; unknown keys and wrong types are errors."""
        return load_json(cls, json.dumps(data, allow_nan=False))


@functools.cache
def type_adapter(cls: type) -> TypeAdapter[Any]:
    """The pydantic ``TypeAdapter`` of a record class, built once per class (cached).

    Parameters
    ----------
    cls : type
        A record dataclass (a :class:`Serialisable`).

    Returns
    -------
    pydantic.TypeAdapter
        Validates, dumps and gives the JSON schema of ``cls``.
    """
    return TypeAdapter(cls)


def dump_json(value: Any, indent: int | None = None) -> str:
    """JSON text of a record: fields in order, floats by shortest repr, no NaN.

    Parameters
    ----------
    value : Serialisable
        The record.
    indent : int, optional
        Spaces per level (None: one line).

    Returns
    -------
    str
        The JSON text, non-ASCII characters as they are.

    Raises
    ------
    ValueError
        A float of the record is NaN or infinite (a missing value must be None).
    """
    data = type_adapter(type(value)).dump_python(value, mode="python")
    try:
        return json.dumps(data, indent=indent, allow_nan=False, ensure_ascii=False)
    except ValueError as error:  # json's "Out of range float values are not JSON compliant"
        raise ValueError(f"non-finite float in a {type(value).__name__}; use None") from error


def load_json(cls: type[_T], text: str) -> _T:
    """The record of type ``cls`` from JSON ``text``, decoded strictly.

    Parameters
    ----------
    cls : type
        The record class (a :class:`Serialisable`).
    text : str
        JSON text, e.g. of :func:`dump_json`.

    Returns
    -------
    cls
        The record.

    Raises
    ------
    ValueError
        One line naming ``cls`` and up to five faulty fields (a wrong type, an unknown key).
    """
    try:
        return type_adapter(cls).validate_json(text, strict=True)  # type: ignore[no-any-return]
    except ValidationError as error:
        problems = "; ".join(
            f"{'.'.join(str(p) for p in e['loc']) or cls.__name__}: "
            f"{'unknown key' if e['type'] == 'unexpected_keyword_argument' else e['msg']}"
            for e in error.errors()[:5])
        raise ValueError(f"not a valid {cls.__name__}: {problems}") from None
