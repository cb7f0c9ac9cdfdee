"""The words a verdict is given in (PASS, FAIL, NOT ASSESSED; INCOMPLETE and CHARACTERISED for
a region or campaign), a speed derived from a fit or the reason there is none
(:class:`SpeedBound`), and one comparison with a limit (:class:`Check`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .check_reasons import CheckReason
from .serialisation import Serialisable


Verdict = Literal["PASS", "FAIL", "NOT ASSESSED"]
PASS: Verdict = "PASS"
FAIL: Verdict = "FAIL"
NOT_ASSESSED: Verdict = "NOT ASSESSED"

#: The campaign's verdict (:class:`OverallResult`): a region verdict plus two that only a whole
#: campaign can have. INCOMPLETE: nothing fails, but something a PASS needs is missing or not
#: trustworthy (see :class:`Blocker`); CHARACTERISED: complete and nothing fails, but no
#: operating speed was given, so the report can only say up to which speed contact is permissible.
OverallVerdict = Literal["PASS", "FAIL", "NOT PERMISSIBLE", "INCOMPLETE", "CHARACTERISED",
                         "NOT ASSESSED"]
#: A body region's verdict: PASS / FAIL about the application's operating speed,
#: CHARACTERISED when there is none to validate (or no permissible speed to compare it with):
#: "permissible up to X rpm", neither PASS nor FAIL; NOT ASSESSED without any measured trial.
#: INCOMPLETE: a validation with fewer than 3 repetitions at the operating speed.
RegionVerdict = Literal["PASS", "FAIL", "NOT PERMISSIBLE", "CHARACTERISED", "INCOMPLETE",
                        "NOT ASSESSED"]
INCOMPLETE: OverallVerdict = "INCOMPLETE"
#: A failing verdict: an operating speed on a head contact point (skull,
#: forehead, face), where ISO/TS 15066 (A.3.2) does not permit transient contact, without the
#: application stating that transient head contact is prevented by design.
NOT_PERMISSIBLE: OverallVerdict = "NOT PERMISSIBLE"
CHARACTERISED: OverallVerdict = "CHARACTERISED"

BoundStatus = Literal["bounded", "not bounded", "insufficient data", "exceeded at zero speed",
                      "not determined", "per actuator"]
ModelName = Literal["intercept", "origin"]
#: What a region's permissible speed stands on, a code the report puts in words:
#: ``"tolerance_bound"`` the fitted line's one-sided regression tolerance bound reaching the
#: limit; ``"capped_at_tested_speed"`` a tested speed where every trial passes and the
#: one-sample tolerance bound of the highest peaks is at or under the limit; ``"not_determined"``
#: no number; empty for a speed that is not a permissible speed (fit speeds, bands).
SpeedBasis = Literal["", "tolerance_bound", "capped_at_tested_speed", "not_determined"]
TOLERANCE_BOUND: SpeedBasis = "tolerance_bound"
CAPPED_AT_TESTED_SPEED: SpeedBasis = "capped_at_tested_speed"
NOT_DETERMINED_BASIS: SpeedBasis = "not_determined"
#: The response a permissible speed was derived from: each trial's first impact (at the contact
#: speed) or its highest peak (first impact and re-impacts).
Response = Literal["", "first_impact", "highest_peak"]
#: Why a speed was capped at a tested speed: a failing trial above it, a listed trial not
#: analysed, a trial NOT ASSESSED (it might have failed), the highest-peak line failing lack of
#: fit.
CapReason = Literal["", "failing_trial", "missing_trial", "unassessed_trial",
                    "highest_peak_lack_of_fit"]


#: Why a speed is what it is, a short code the report puts in words (one sentence each,
#: :mod:`iso15066_report.report.speed_reasons`); :data:`SPEED_REASON_CODES` gives each code's
#: meaning and the numbers it needs. No program logic reads the words: it reads these codes.
SpeedReasonCode = Literal[
    "too_few_speeds", "tolerance_bound_not_rising", "band_not_rising", "fit_not_rising",
    "tolerance_bound_exceeded_at_zero", "band_exceeded_at_zero", "fit_exceeded_at_zero",
    "lack_of_fit_failed", "extrapolated", "refuted_by_failing_trials", "failing_trial_cap",
    "highest_peak_lack_of_fit_cap", "unassessed_trial_cap", "missing_trial_cap",
    "unassessed_trials", "missing_trials", "recording_incomplete", "implausible_measurement",
    "force_filter_findings", "model_mismatch", "pressure_not_assessed",
    "unlisted_rejected_files", "provisional_regions", "campaign_incomplete"]
#: What each :data:`SpeedReasonCode` means and which fields of :class:`SpeedReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md; the report's sentence of each
#: is in :mod:`iso15066_report.report.speed_reasons`).
SPEED_REASON_CODES: dict[str, str] = {
    # a fit's speed without a number
    "too_few_speeds": "too few distinct tested speeds for a fit with a band: `distinct_speeds` "
                      "of the `needed_speeds`",
    "tolerance_bound_not_rising": "the upper tolerance bound does not rise with speed: it never "
                                  "reaches the limit",
    "band_not_rising": "the upper band falls with speed (b1 + t sqrt(V11) <= 0): it never "
                       "reaches the limit",
    "fit_not_rising": "the fitted force does not rise with speed: no speed reaches the limit",
    "tolerance_bound_exceeded_at_zero": "the upper tolerance bound is `force` [N] at zero speed, "
                                        "above the `limit` [N]",
    "band_exceeded_at_zero": "the upper band is `force` [N] at zero speed, above the `limit` [N]",
    "fit_exceeded_at_zero": "the fitted line is `force` [N] at zero speed, above the `limit` [N]",
    "lack_of_fit_failed": "no straight line describes the data: the line with intercept fails "
                          "the lack-of-fit test at level `alpha` with `p_value` (null: not "
                          "given), so no permissible speed is given from a line",
    # where a fit's speed lies
    "extrapolated": "the speed lies `side` (below or above) the lowest or highest tested speed "
                    "`speed_rpm` (of `region` when named): a test at this speed must confirm it",
    "refuted_by_failing_trials": "trials (of `region` when named) fail at the tested speed "
                                 "`speed_rpm`, at or below this speed (the fit takes first "
                                 "impacts only): not supported by the data, not a speed to test",
    # a permissible speed capped at a tested speed; `cap` is the cap made (its speed_rpm null
    # when no tested speed qualifies, its rejected_caps the passing speeds that miss the bound)
    "failing_trial_cap": "trials fail at `speed_rpm` (the worst `names[0]`), below the lines' "
                         "bound `line_speed_rpm`: capped at the highest tested speed below it "
                         "where every trial passes within the one-sample tolerance bound (`cap`)",
    "highest_peak_lack_of_fit_cap": "the highest-peak line fails lack of fit, so no line bounds "
                                    "the re-impacts: the speed stands only on tested speeds at "
                                    "or below the first-impact line's `line_speed_rpm` (`cap`)",
    "unassessed_trial_cap": "trials `names` not assessed at `speed_rpm` might have failed, at or "
                            "below the `line_speed_rpm` the others give: capped below them "
                            "(`cap`); provisional",
    "missing_trial_cap": "files `names` listed in campaign.toml [trials] but not analysed might "
                         "have failed, the lowest at `speed_rpm` (`names_at_speed`), at or below "
                         "the `line_speed_rpm` the trials present give: capped below them "
                         "(`cap`); provisional, running them may raise it back",
    # a speed on incomplete data (provisional), its number unchanged
    "unassessed_trials": "trials `names` not assessed at `speed_rpm`, above the speed, might "
                         "have failed",
    "missing_trials": "files `names` listed in campaign.toml [trials] but not analysed, all "
                      "above the speed the trials present give (`line_speed_rpm`, or without a "
                      "number its `status`), might have failed",
    "recording_incomplete": "the recordings of `names` are incomplete (a later contact may be "
                            "missing)",
    "implausible_measurement": "implausible measurement in `names`",
    "force_filter_findings": "the chosen force filter fails its rules on `names`",
    "model_mismatch": "model mismatch in `names` (the campaign's parameters may not describe "
                      "the tested actuator)",
    "pressure_not_assessed": "the pressure of the region is not assessed",
    "unlisted_rejected_files": "rejected files `names` not listed in campaign.toml [trials]: "
                               "their body region is not known",
    # the campaign's maximum on incomplete data (OverallResult.provisional_reasons)
    "provisional_regions": "the permissible speed of the regions `names` is provisional",
    "campaign_incomplete": "the campaign is INCOMPLETE: the maximum is not established",
}

EXTRAPOLATED: SpeedReasonCode = "extrapolated"
REFUTED_BY_FAILING_TRIALS: SpeedReasonCode = "refuted_by_failing_trials"


@dataclass(frozen=True)
class SpeedReason(Serialisable):
    """One reason a speed is what it is: a :data:`SpeedReasonCode` and the numbers it needs.

    Attributes
    ----------
    code : str
        :data:`SpeedReasonCode`: which reason (:data:`SPEED_REASON_CODES` gives each code's
        meaning and the fields it uses; the others keep their defaults).
    speed_rpm : float or None
        [rpm] the tested speed the reason names (where trials fail, are not assessed or are
        missing; the lowest or highest tested speed of an extrapolation).
    line_speed_rpm : float or None
        [rpm] the speed the reason compares with (the lines' bound, the speed the trials
        present give, the first-impact line's speed).
    status : str
        :data:`BoundStatus` of that speed when it has no number; empty otherwise.
    names : tuple of str
        The trials, files or regions the reason names.
    names_at_speed : tuple of str
        Those of ``names`` at ``speed_rpm`` (missing trials).
    region : str
        The printed name of the region whose tested speeds or trials are meant; empty: the
        region of the speed itself.
    side : str
        ``"below"`` or ``"above"`` the tested speeds (``"extrapolated"``); empty otherwise.
    force, limit : float or None
        [N] a curve's value at zero speed and the limit it exceeds.
    alpha, p_value : float or None
        [-] the lack-of-fit test's level and p value (None: not given).
    distinct_speeds, needed_speeds : int or None
        The distinct tested speeds and how many a fit with a band needs.
    cap : SpeedBound or None
        The cap a ``..._cap`` code made (its ``speed_rpm`` None when no tested speed
        qualifies).
    """

    code: SpeedReasonCode
    speed_rpm: float | None = None
    line_speed_rpm: float | None = None
    status: str = ""
    names: tuple[str, ...] = ()
    names_at_speed: tuple[str, ...] = ()
    region: str = ""
    side: Literal["", "below", "above"] = ""
    force: float | None = None
    limit: float | None = None
    alpha: float | None = None
    p_value: float | None = None
    distinct_speeds: int | None = None
    needed_speeds: int | None = None
    cap: SpeedBound | None = None


@dataclass(frozen=True)
class SpeedBound(Serialisable):
    """A speed derived from a fit, or the reason there is none.

    Attributes
    ----------
    status : str
        ``"bounded"`` (``speed_rpm`` holds the number), ``"not bounded"`` (the curve never
        reaches the limit: for the point estimate a slope not positive, for an upper bound one
        that falls with speed, ``b1 + t sqrt(V11) <= 0``),
        ``"insufficient data"`` (fewer than three distinct speeds), ``"exceeded at zero speed"``
        (the curve is above the limit already at 0 rpm; ``speed_rpm`` is 0.0), ``"not
        determined"`` (a region's permissible speed when no straight line describes its data:
        both models fail the lack-of-fit test; ``reasons`` says so).
    speed_rpm : float or None
        [rpm] motor speed at which the curve reaches the limit.
    reasons : tuple of SpeedReason
        Why the speed is what it is (the status, the extrapolation, a cap, what is missing), in
        order: codes and numbers, one sentence each in the report.
    extrapolated : bool
        True when ``speed_rpm`` lies outside the range of tested speeds: the number rests on
        the straight-line model beyond the data, and ISO/TS 15066 verification still needs a
        test at the speed finally used.
    unsupported : bool
        True when ``speed_rpm`` lies at or above a tested speed where a trial of the region
        fails: the fit takes first impacts only, and the data refute this speed (a re-impact,
        the quasi-static force or the pressure fails below it). Never a speed to confirm by a
        test; ``reasons`` names the failing speed. The permissible speed itself is capped instead
        (:func:`~iso15066_report.assessment.bounds.speed_basis.cap_at_failing_trials`).
    provisional : bool
        True when the speed stands on data known to be incomplete for its region: a trial
        listed in campaign.toml ``[trials]`` is absent or rejected (the speed is then capped
        below the lowest such trial's speed, :func:`~iso15066_report.assessment.bounds.speed_basis.
        cap_at_missing_trials`), or a blocker concerns the region's data (an implausible
        measurement, a force-filter finding, the pressure not assessed, a model mismatch, a
        rejected file of unknown region). Not an established speed: every output prints it
        as provisional; ``reasons`` name what is missing and what settles it.
    basis : str
        :data:`SpeedBasis` code of a permissible speed (empty for other speeds).
    response : str
        :data:`Response`: which peak the limiting speed was derived from.
    one_sample_bound : float or None
        [N] at a cap (``basis == "capped_at_tested_speed"``): the one-sided upper one-sample
        tolerance bound of the trials' highest peaks at that tested speed (same coverage and
        confidence as the fit's).
    limit : float or None
        [N] the force the speed is derived against (L, or L - U under guarded acceptance).
    cap_reason : str
        :data:`CapReason`: why the speed is a tested speed rather than the line's.
    rejected_caps : tuple of (float, float or None)
        ([rpm], [N]) tested speeds above the cap where every trial passes but the one-sample
        bound exceeds ``limit`` (None: a single trial, no bound): the cap moved down past
        them.
    tested_speed_rpm : float or None
        [rpm] at a cap: the commanded speed of the tested speed it stands on. ``speed_rpm`` is
        the lowest of it and its trials' measured contact speeds (the speed really
        driven), so it can lie below.
    """

    status: BoundStatus
    speed_rpm: float | None
    reasons: tuple[SpeedReason, ...] = ()
    extrapolated: bool = False
    unsupported: bool = False
    provisional: bool = False
    basis: SpeedBasis = ""
    response: Response = ""
    one_sample_bound: float | None = None
    limit: float | None = None
    cap_reason: CapReason = ""
    rejected_caps: tuple[tuple[float, float | None], ...] = ()
    tested_speed_rpm: float | None = None

    @property
    def is_number(self) -> bool:
        """True when ``speed_rpm`` is a usable speed (bounded or exceeded at zero speed)."""
        return self.speed_rpm is not None


@dataclass(frozen=True)
class Check(Serialisable):
    """One limit check of ISO/TS 15066 (transient force, quasi-static force, pressure).

    Attributes
    ----------
    name : str
        ``"transient force"``, ``"quasi-static force"``, ``"transient pressure"`` or
        ``"quasi-static pressure"``.
    verdict : str
        PASS / FAIL / NOT ASSESSED.
    value : float or None
        The measured quantity ([N] or [Pa]); None when not measurable (no contact area, no
        contact beyond 0.5 s).
    limit : float or None
        The limit of the body region ([N] or [Pa]).
    unit : str
        ``"N"`` or ``"Pa"``.
    margin : float or None
        ``limit - value`` in ``unit`` (positive = below the limit); under guarded acceptance
        after the expanded uncertainty, ``limit - (value + U)``.
    margin_percent : float or None
        [%] ``100 * margin / limit``.
    reasons : tuple of CheckReason
        Why a check is NOT ASSESSED, passes without a value or fails unproven, where its
        pressure comes from, a correction of its value: codes and numbers, in order (the
        report words them, :mod:`iso15066_report.report.check_words`).
    uncertainty : float or None
        [unit] expanded uncertainty U (k = 2) of ``value`` the decision used; None when the
        device gives none (then U = 0).
    decision : str
        The decision rule's finding (ILAC-G8:2019): ``"conforming"``, ``"not proven"``
        (``value <= limit < value + U`` under guarded acceptance: the verdict is FAIL),
        ``"nonconforming"``; empty when no value was judged.
    """

    name: str
    verdict: Verdict
    value: float | None
    limit: float | None
    unit: str
    margin: float | None
    margin_percent: float | None
    reasons: tuple[CheckReason, ...] = ()
    uncertainty: float | None = None
    decision: str = ""
