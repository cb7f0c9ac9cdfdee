"""Why a body region's model and response are what they are, as codes and numbers the report
puts in words (:mod:`iso15066_report.report.region_reasons`): which fit model a response's
speed comes from (:class:`ModelReason`), which response limits the permissible speed
(:class:`ResponseReason`) and why the region is a validation or a characterisation
(:class:`CampaignKindReason`). No program logic reads the words: it reads these codes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .serialisation import Serialisable
from .verdicts import BoundStatus, ModelName, SpeedBound

#: Why a response's fit model was chosen (:class:`ModelReason`).
ModelReasonCode = Literal["too_few_speeds_for_fit", "no_line_fits", "lower_of_two_models",
                          "only_model_not_contradicted", "guarded_acceptance"]
#: What each :data:`ModelReasonCode` means and which fields of :class:`ModelReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md); the sentence is worded from
#: these and the response's fits (their lack-of-fit tests and tolerance speeds).
MODEL_REASON_CODES: dict[str, str] = {
    "too_few_speeds_for_fit": "too few distinct speeds for a fit: the line through the origin "
                              "(Eq. 27) is shown",
    "no_line_fits": "the line with intercept fails the lack-of-fit test: no line is used; "
                    "`model`, the one with the lower tolerance-bound speed, is drawn",
    "lower_of_two_models": "both models pass (or cannot be given) the lack-of-fit test: "
                           "`model` has the lower tolerance-bound speed of the two",
    "only_model_not_contradicted": "`model` is the only model the lack-of-fit test does not "
                                   "contradict (`left_out` fails it)",
    "guarded_acceptance": "the speeds are derived against `force` [N], the largest reading "
                          "that conforms to the `limit` [N] under guarded acceptance (the "
                          "device's expanded uncertainty `uncertainty` [N] or "
                          "`uncertainty_percent` [%] of the reading)",
}


@dataclass(frozen=True)
class ModelReason(Serialisable):
    """One reason a response's fit model was chosen (a code and the numbers it needs).

    Attributes
    ----------
    code : str
        :data:`ModelReasonCode` (:data:`MODEL_REASON_CODES` gives each code's meaning and the
        fields it uses; the others keep their defaults).
    model : str
        The model chosen (or drawn, ``"no_line_fits"``).
    left_out : str or None
        ``"only_model_not_contradicted"``: the model the lack-of-fit test rejects.
    force, limit : float or None
        [N] ``"guarded_acceptance"``: the force the speeds are derived against and the limit.
    uncertainty : float or None
        [N] ``"guarded_acceptance"``: the device's absolute expanded uncertainty U.
    uncertainty_percent : float or None
        [%] ``"guarded_acceptance"``: U as a percentage of the reading (when not absolute).
    """

    code: ModelReasonCode
    model: ModelName = "intercept"
    left_out: ModelName | None = None
    force: float | None = None
    limit: float | None = None
    uncertainty: float | None = None
    uncertainty_percent: float | None = None


#: Which response limits a region's permissible speed and why (:class:`ResponseReason`).
ResponseReasonCode = Literal["first_impact_no_speed", "first_impact_exceeded_at_zero",
                             "highest_peak_lack_of_fit", "highest_peak_no_speed",
                             "highest_peak_limits", "same_speed", "first_impact_limits"]
#: What each :data:`ResponseReasonCode` means and which fields of :class:`ResponseReason` it
#: uses (published in metrics.schema.json and docs/metrics-json.md).
RESPONSE_REASON_CODES: dict[str, str] = {
    "first_impact_no_speed": "the first-impact line gives no permissible speed",
    "first_impact_exceeded_at_zero": "the first-impact bound exceeds the limit at zero speed",
    "highest_peak_lack_of_fit": "the highest-peak line fails the lack-of-fit test, so no line "
                                "bounds the re-impacts: the speed stands only on tested speeds "
                                "at or below the first-impact line's `first_speed_rpm` (`cap`: "
                                "the cap made, with the passing tested speeds that miss the "
                                "one-sample bound)",
    "highest_peak_no_speed": "the first-impact line limits it (`first_speed_rpm`); the "
                             "highest-peak line gives no speed (`peak_status`)",
    "highest_peak_limits": "the highest-peak line limits it: `peak_speed_rpm`, below the "
                           "first-impact line's `first_speed_rpm` (re-impacts reach higher "
                           "forces than the first contact)",
    "same_speed": "the first-impact and highest-peak lines give the same speed, "
                  "`first_speed_rpm`",
    "first_impact_limits": "the first-impact line limits it: `first_speed_rpm`, below the "
                           "highest-peak line's `peak_speed_rpm`",
}


@dataclass(frozen=True)
class ResponseReason(Serialisable):
    """Which response (first impact or highest peak) limits the permissible speed, and why.

    Attributes
    ----------
    code : str
        :data:`ResponseReasonCode` (:data:`RESPONSE_REASON_CODES` gives each code's meaning and
        the fields it uses; the others keep their defaults).
    first_speed_rpm, peak_speed_rpm : float or None
        [rpm] the first-impact and highest-peak lines' chosen tolerance speeds.
    peak_status : str
        ``"highest_peak_no_speed"``: the highest-peak speed's status.
    cap : SpeedBound or None
        ``"highest_peak_lack_of_fit"``: the cap at a tested speed made.
    """

    code: ResponseReasonCode
    first_speed_rpm: float | None = None
    peak_speed_rpm: float | None = None
    peak_status: BoundStatus | None = None
    cap: SpeedBound | None = None


#: Why a region is a validation or a characterisation (:class:`CampaignKindReason`).
CampaignKindCode = Literal["speed_sweep", "single_speed", "no_trial", "validation"]
#: What each :data:`CampaignKindCode` means and which fields of :class:`CampaignKindReason` it
#: uses (published in metrics.schema.json and docs/metrics-json.md).
CAMPAIGN_KIND_CODES: dict[str, str] = {
    "speed_sweep": "a characterisation: a speed sweep of `speeds` tested speeds; with an "
                   "`operating_speed_rpm`, the permissible speed from the fit and the operating "
                   "speed validated against it",
    "single_speed": "a characterisation: tested at `speed_rpm` only (not the "
                    "`operating_speed_rpm`, or none given)",
    "no_trial": "a characterisation without any trial",
    "validation": "a validation: every trial (`repetitions`) at the `operating_speed_rpm`, no "
                  "speed sweep, so no fit and no permissible speed",
}


@dataclass(frozen=True)
class CampaignKindReason(Serialisable):
    """Why a region is a validation or a characterisation (a code and the numbers it needs).

    Attributes
    ----------
    code : str
        :data:`CampaignKindCode` (:data:`CAMPAIGN_KIND_CODES` gives each code's meaning and the
        fields it uses; the others keep their defaults).
    operating_speed_rpm : float or None
        [rpm] the region's operating speed; None when the application gives none.
    speeds : int or None
        ``"speed_sweep"``: the number of distinct tested speeds.
    speed_rpm : float or None
        [rpm] ``"single_speed"``: the one tested speed.
    repetitions : int or None
        ``"validation"``: the trials at the operating speed.
    """

    code: CampaignKindCode
    operating_speed_rpm: float | None = None
    speeds: int | None = None
    speed_rpm: float | None = None
    repetitions: int | None = None


#: How a region's trials, each at its own speed, came out (:class:`TrialsReason`).
TrialsReasonCode = Literal["trials_exceed", "trials_within", "no_impact", "not_fully_assessed"]
#: What each :data:`TrialsReasonCode` means and which fields of :class:`TrialsReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md).
TRIALS_REASON_CODES: dict[str, str] = {
    "trials_exceed": "`failing` of `trials` trials exceed a limit (the worst, least margin: "
                     "`worst`)",
    "trials_within": "all `assessed` assessed trials are within the limits",
    "no_impact": "no trial of the region has an impact",
    "not_fully_assessed": "no trial of the region could be fully assessed",
}


@dataclass(frozen=True)
class TrialsReason(Serialisable):
    """The verdict of a region's trials, each at its own speed: why (a code and its numbers).

    Attributes
    ----------
    code : str
        :data:`TrialsReasonCode` (:data:`TRIALS_REASON_CODES` gives each code's meaning).
    trials, failing, assessed : int
        The region's trials, those that fail, those assessed.
    worst : str or None
        ``"trials_exceed"``: the failing trial with the least margin.
    without_impact, not_assessed : int
        Trials without an impact, and with one but not assessed (a check could not be made);
        counted beside a PASS or FAIL.
    """

    code: TrialsReasonCode
    trials: int = 0
    failing: int = 0
    assessed: int = 0
    worst: str | None = None
    without_impact: int = 0
    not_assessed: int = 0


#: Why a region's verdict about its operating speed is what it is (:class:`VerdictReason`).
VerdictReasonCode = Literal[
    "trials_not_assessed", "no_operating_speed", "confirmation_trials_fail",
    "above_permissible", "pending_trials", "no_permissible_speed", "not_confirmed_at_speed",
    "confirmation_not_assessed", "above_tested_speeds", "confirmed", "validation",
    "head_information_only", "head_not_permissible"]
#: What each :data:`VerdictReasonCode` means and which fields of :class:`VerdictReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md). ``characterisation`` (the
#: trials above the operating speed, not failing the verdict) and ``head_transient`` (the
#: head rule's note) are counted and flagged beside any code.
VERDICT_REASON_CODES: dict[str, str] = {
    "trials_not_assessed": "no trial could be assessed: `trials` says why",
    "no_operating_speed": "characterised, not validated: `permissible` (no operating speed "
                          "given); `trials`: the trials at their own speeds",
    "confirmation_trials_fail": "`count` of the `of` trials at or below the "
                                "`operating_speed_rpm` exceed a limit (worst: `worst` at "
                                "`worst_speed_rpm`)",
    "above_permissible": "the `operating_speed_rpm` (driven at `driven_rpm` at contact) is "
                         "above the maximum permissible speed `speed_rpm` (the one the "
                         "`given` trials give while others are pending)",
    "pending_trials": "the `operating_speed_rpm` cannot be validated: `unanalysed` are listed "
                      "but not analysed, `unassessed` not assessed, and might have failed; "
                      "`permissible`: the provisional speed",
    "no_permissible_speed": "the `operating_speed_rpm` cannot be validated: `permissible` "
                            "gives no speed",
    "not_confirmed_at_speed": "the `operating_speed_rpm` (driven at `driven_rpm`) is at or "
                              "below the permissible `speed_rpm`, but no assessed trial at it "
                              "confirms it (`of`: the trials below it)",
    "confirmation_not_assessed": "the `operating_speed_rpm` is at or below the permissible "
                                 "`speed_rpm`, but `count` of the `of` confirmation trials at "
                                 "it (`trial_ids`) are not assessed",
    "above_tested_speeds": "the `operating_speed_rpm` is at or below the permissible "
                           "`speed_rpm`, but above the highest assessed tested speed "
                           "`tested_rpm`: the fit is extrapolated there",
    "confirmed": "the `operating_speed_rpm` (driven at `driven_rpm`) is at or below the "
                 "permissible `speed_rpm` and all `count` trials at it pass",
    "validation": "a validation: the region's `validation` gives the verdict and why",
    "head_information_only": "a head contact point the application states is prevented by "
                             "design (`statement`): characterisation only, for information",
    "head_not_permissible": "a head contact point given the `operating_speed_rpm` without "
                            "stating that transient head contact is prevented by design",
}


@dataclass(frozen=True)
class VerdictReason(Serialisable):
    """Why a region's verdict about its operating speed is what it is (a code and its numbers).

    Attributes
    ----------
    code : str
        :data:`VerdictReasonCode` (:data:`VERDICT_REASON_CODES` gives each code's meaning and
        the fields it uses; the others keep their defaults).
    trials : TrialsReason or None
        ``"trials_not_assessed"``, ``"no_operating_speed"``: the trials at their own speeds.
    permissible : SpeedBound or None
        [rpm] the region's permissible speed.
    operating_speed_rpm, driven_rpm : float or None
        [rpm] the operating speed, and as driven at contact (as its trials were).
    speed_rpm : float or None
        [rpm] the maximum permissible speed compared with.
    given : str
        ``"above_permissible"``: ``"analysed"`` or ``"assessed"`` when the speed is the one
        those trials give while others are pending; empty otherwise.
    count, of : int or None
        The counts the code names.
    worst : str or None
        ``"confirmation_trials_fail"``: the failing trial with the least margin.
    worst_speed_rpm, tested_rpm : float or None
        [rpm] its speed; ``"above_tested_speeds"``: the highest assessed tested speed.
    trial_ids, unanalysed, unassessed : tuple of str
        The trials the code names; ``"pending_trials"``: those listed but not analysed, and
        those not assessed.
    characterisation : int
        Trials above the operating speed: characterisation, not failing the verdict.
    statement : str or None
        ``"head_information_only"``: the application's statement.
    head_transient : bool
        A head contact point whose verdict stays: transient contact is not permissible there.
    """

    code: VerdictReasonCode
    trials: TrialsReason | None = None
    permissible: SpeedBound | None = None
    operating_speed_rpm: float | None = None
    driven_rpm: float | None = None
    speed_rpm: float | None = None
    given: str = ""
    count: int | None = None
    of: int | None = None
    worst: str | None = None
    worst_speed_rpm: float | None = None
    tested_rpm: float | None = None
    trial_ids: tuple[str, ...] = ()
    unanalysed: tuple[str, ...] = ()
    unassessed: tuple[str, ...] = ()
    characterisation: int = 0
    statement: str | None = None
    head_transient: bool = False
