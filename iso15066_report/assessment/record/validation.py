"""A contact point validated at its operating speed: :class:`ValidationResult`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .serialisation import Serialisable
from .verdicts import RegionVerdict

#: Which result decides a validation: every repetition under the decision rule (the measuring
#: labs' practice, the default), or the tolerance bound of the repetitions' highest peaks.
ValidationRule = Literal["each repetition", "tolerance bound"]
#: Why a region's verdict is what it is: a speed sweep (the permissible speed from the fit, the
#: operating speed validated against it) or repetitions at the operating speed alone.
CampaignKind = Literal["characterisation", "validation"]


#: Why a validation's verdict is what it is (:class:`ValidationReason`).
ValidationReasonCode = Literal["repetitions_fail", "too_few_repetitions",
                               "tolerance_bound_above_limit", "validated"]
#: What each :data:`ValidationReasonCode` means and which fields it uses, of
#: :class:`ValidationReason` and of its :class:`ValidationResult` (published in
#: metrics.schema.json and docs/metrics-json.md). Every code also counts the trials
#: `not_assessed` and, with 2 or more repetitions, the result's tolerance `bound` against its
#: `limit`.
VALIDATION_REASON_CODES: dict[str, str] = {
    "repetitions_fail": "`failing` of the `repetitions` at the operating speed `speed_rpm` "
                        "exceed a limit (worst: `worst`)",
    "too_few_repetitions": "fewer than `needed` assessed repetitions at the operating speed "
                           "`speed_rpm`: INCOMPLETE",
    "tolerance_bound_above_limit": "every repetition passes, but under the \"tolerance bound\" "
                                   "rule the `bound` above the `limit` decides: FAIL",
    "validated": "every repetition at the operating speed `speed_rpm` passes (with "
                 "`small_margin`: the bound is above the limit, run more repetitions)",
}


@dataclass(frozen=True)
class ValidationReason(Serialisable):
    """Why a validation's verdict is what it is (a code and the counts it needs; the speed, the
    repetitions and the tolerance bound are its :class:`ValidationResult`'s).

    Attributes
    ----------
    code : str
        :data:`ValidationReasonCode` (:data:`VALIDATION_REASON_CODES` gives each code's
        meaning).
    failing : int
        ``"repetitions_fail"``: the repetitions that fail.
    worst : str or None
        ``"repetitions_fail"``: the failing repetition with the least margin.
    needed : int or None
        The assessed repetitions a validation needs.
    not_assessed : int
        The region's trials not assessed (a check could not be made).
    """

    code: ValidationReasonCode
    failing: int = 0
    worst: str | None = None
    needed: int | None = None
    not_assessed: int = 0


@dataclass(frozen=True)
class ValidationResult(Serialisable):
    """Repetitions of one contact at its operating speed, and the statistical margin.

    Attributes
    ----------
    rule : str
        The validation rule that decided the verdict (``[analysis] validation_rule``).
    speed_rpm : float
        [rpm] the operating speed, where every repetition was made.
    repetitions : int
        Assessed repetitions there (at least 3 for a verdict).
    trial_ids : tuple of str
        The repetitions.
    highest_peaks : tuple of float
        [N] each repetition's highest peak force over all its impacts (re-impacts included).
    limit : float
        [N] the force the peaks are compared with: the limit, less U under guarded acceptance.
    coverage, confidence : float
        p and 1 - alpha of the tolerance bound.
    factor : float or None
        [-] k of the one-sided one-sample tolerance bound (noncentral t; n = 3, 95 % / 90 %:
        5.311); None with fewer than 2 repetitions.
    bound : float or None
        [N] mean + k s of ``highest_peaks``.
    margin : float or None
        [N] ``limit - bound``: negative when the bound is above the limit.
    small_margin : bool
        The bound is above the limit: the repetitions pass, but do not show with the stated
        confidence that 95 % of contacts would ("run more repetitions").
    verdict : str
        PASS, FAIL or INCOMPLETE (fewer than 3 repetitions).
    reason : ValidationReason
        Why (a code and its counts; the report words it with this result's numbers).
    """

    rule: ValidationRule
    speed_rpm: float
    repetitions: int
    trial_ids: tuple[str, ...]
    highest_peaks: tuple[float, ...]
    limit: float
    coverage: float
    confidence: float
    factor: float | None
    bound: float | None
    margin: float | None
    small_margin: bool
    verdict: RegionVerdict
    reason: ValidationReason
