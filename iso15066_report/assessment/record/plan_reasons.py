"""Why the next tests are what they are, as codes and the numbers and names they need; the report
puts them in words (:mod:`iso15066_report.report.plan_words`): why a planned point is where it is
(:class:`PointReason`), whether the tested speeds bracket the crossing (:class:`BracketReason`),
why the confirmation set runs where it does (:class:`ConfirmationReason`) and what the lab
should know about a region's plan (:class:`PlanNote`). No program logic reads the words: it
reads these codes.

Speeds are on the campaign's speed axis (``..._rpm`` fields: rpm, or mm/s on a contact-speed
campaign).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .serialisation import Serialisable
from .verdicts import BoundStatus

#: Why a planned point is where it is (:class:`PointReason`).
PointReasonCode = Literal["prior_estimate", "below_bound_speed", "above_point_estimate",
                          "design", "confirmation", "narrows_cap", "not_analysed",
                          "too_few_repetitions", "small_margin"]
#: What each :data:`PointReasonCode` means and which fields of :class:`PointReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md).
POINT_REASON_CODES: dict[str, str] = {
    "prior_estimate": "a starting design point at `fraction` x the prior estimate `speed_rpm` "
                      "of the crossing (the region's `bracket_reasons` say where the estimate "
                      "comes from)",
    "below_bound_speed": "a bracket point below the bound speed `speed_rpm`, so that a tested "
                         "speed lies at or below it",
    "above_point_estimate": "a bracket point above the point estimate `speed_rpm`, so that a "
                            "tested speed lies at or above it",
    "design": "a design point: it shrinks the bound at the limit",
    "confirmation": "the confirmation set: each trial at or below the region's `limit` less "
                    "its `force_uncertainty` U",
    "narrows_cap": "between the cap `speed_rpm` (every trial passes) and `failing_rpm` (trials "
                   "fail): narrows the cap",
    "not_analysed": "the `trials` listed in campaign.toml [trials] at this speed but not "
                    "analysed (absent or rejected): run first",
    "too_few_repetitions": "a validated contact point: more repetitions at the operating speed, "
                           "to reach `needed`",
    "small_margin": "a validated contact point with a small margin: more repetitions narrow "
                    "the tolerance bound",
}


@dataclass(frozen=True)
class PointReason(Serialisable):
    """Why a planned point is where it is (a code and the numbers and names it needs).

    Attributes
    ----------
    code : str
        :data:`PointReasonCode` (:data:`POINT_REASON_CODES` gives each code's meaning and the
        fields it uses; the others keep their defaults).
    fraction : float or None
        [-] ``"prior_estimate"``: the point's speed as a fraction of the prior estimate.
    speed_rpm : float or None
        [rpm] the speed the point is placed against: the prior estimate, the bound speed, the
        point estimate or the cap.
    failing_rpm : float or None
        [rpm] ``"narrows_cap"``: the lowest speed where trials fail.
    trials : tuple of str
        ``"not_analysed"``: the trials listed at this speed but not analysed.
    needed : int or None
        ``"too_few_repetitions"``: the repetitions a validation needs.
    """

    code: PointReasonCode
    fraction: float | None = None
    speed_rpm: float | None = None
    failing_rpm: float | None = None
    trials: tuple[str, ...] = ()
    needed: int | None = None


#: Where a starting design's prior estimate of the crossing comes from.
PriorSource = Literal["origin_line", "highest_tested", "reduced_speed", "energy_model"]
#: Whether the tested speeds bracket the crossing, or why not (:class:`BracketReason`).
BracketReasonCode = Literal["bracketed", "none_at_or_below_bound", "none_at_or_above_point",
                            "capped", "validation", "no_rising_fit", "no_speed_at_limit"]
#: What each :data:`BracketReasonCode` means and which fields of :class:`BracketReason` it uses
#: (published in metrics.schema.json and docs/metrics-json.md).
BRACKET_REASON_CODES: dict[str, str] = {
    "bracketed": "the tested speeds bracket the crossing",
    "none_at_or_below_bound": "no tested speed at or below the bound speed `speed_rpm`",
    "none_at_or_above_point": "no tested speed at or above the point estimate `speed_rpm`",
    "capped": "bracketed by the tested speeds `speed_rpm` (every trial passes) and "
              "`failing_rpm` (trials fail)",
    "validation": "validated at the operating speed: no speed sweep",
    "no_rising_fit": "no fit with a rising force yet: a starting design around the prior "
                     "estimate `speed_rpm` from `prior` (`origin_line`: the line through the "
                     "origin of the data so far; `highest_tested`: the highest tested speed, "
                     "no actuator so no energy model; `reduced_speed`: ISO 10218-1's reduced "
                     "speed in mm/s, no actuator; `energy_model`: Eq. 1-3, the lower of J_d "
                     "and J_hat)",
    "no_speed_at_limit": "the fit gives no speed at the limit: a starting design around the "
                         "prior estimate `speed_rpm` from `prior` (as for `no_rising_fit`)",
}


@dataclass(frozen=True)
class BracketReason(Serialisable):
    """Whether the tested speeds bracket the crossing, or why not (a code and its numbers).

    Attributes
    ----------
    code : str
        :data:`BracketReasonCode` (:data:`BRACKET_REASON_CODES` gives each code's meaning and
        the fields it uses; the others keep their defaults).
    speed_rpm : float or None
        [rpm] the bound speed, the point estimate, the cap or the prior estimate.
    failing_rpm : float or None
        [rpm] ``"capped"``: the lowest speed where trials fail.
    prior : str or None
        :data:`PriorSource`, a starting design's: where its prior estimate comes from.
    """

    code: BracketReasonCode
    speed_rpm: float | None = None
    failing_rpm: float | None = None
    prior: PriorSource | None = None


#: Why the confirmation set runs at its speed (:class:`ConfirmationReason`).
ConfirmationReasonCode = Literal["operating_speed", "bound_rounded_down", "after_a_fit"]
#: What each :data:`ConfirmationReasonCode` means (published in metrics.schema.json and
#: docs/metrics-json.md); with `done`, the set is done already.
CONFIRMATION_REASON_CODES: dict[str, str] = {
    "operating_speed": "the application's operating speed",
    "bound_rounded_down": "today's bound speed, rounded down",
    "after_a_fit": "no fit yet: the confirmation is planned after one (plan again)",
}


@dataclass(frozen=True)
class ConfirmationReason(Serialisable):
    """Why the confirmation set runs at the region's ``confirmation_speed_rpm``, and whether it
    is done already.

    Attributes
    ----------
    code : str
        :data:`ConfirmationReasonCode` (:data:`CONFIRMATION_REASON_CODES` gives each code's
        meaning).
    done : int
        The trials at the confirmation speed when there are enough and all PASS (the set is
        done, not planned again); 0 otherwise.
    """

    code: ConfirmationReasonCode
    done: int = 0


#: What the lab should know about a region's plan (:class:`PlanNote`).
PlanNoteCode = Literal["plan_again", "operating_above_bound", "bound_at_zero", "capped",
                       "missing_first", "too_few_repetitions", "small_margin",
                       "validated_with_margin"]
#: What each :data:`PlanNoteCode` means and which fields of :class:`PlanNote` it uses
#: (published in metrics.schema.json and docs/metrics-json.md).
PLAN_NOTE_CODES: dict[str, str] = {
    "plan_again": "a starting design: run it, then plan again (the design and the confirmation "
                  "need a fit)",
    "operating_above_bound": "the operating speed `speed_rpm` is above today's bound speed "
                             "`bound_rpm`: the confirmation is not expected to pass",
    "bound_at_zero": "no speed to confirm: the bound is at zero speed",
    "capped": "the permissible speed is capped at `speed_rpm` by trials failing at "
              "`failing_rpm`, below the first-impact fit's crossing `point_rpm`: tests above "
              "`failing_rpm` cannot raise it, what fails there must go; with `middle_rpm`, the "
              "bound after the plan holds only if every trial there passes",
    "missing_first": "run the `count` listed trials not analysed first: until then the "
                     "permissible speed is provisional, and the rest of the plan stands on the "
                     "analysed trials' `speed_rpm` (or, without one, their `status`)",
    "too_few_repetitions": "a validated contact point with fewer than `needed` repetitions at "
                           "the operating speed",
    "small_margin": "a validated contact point with a small margin: more repetitions narrow the "
                    "tolerance bound",
    "validated_with_margin": "nothing to add: every repetition passes with margin",
}


@dataclass(frozen=True)
class PlanNote(Serialisable):
    """One thing the lab should know about a region's plan (a code and its numbers).

    Attributes
    ----------
    code : str
        :data:`PlanNoteCode` (:data:`PLAN_NOTE_CODES` gives each code's meaning and the fields
        it uses; the others keep their defaults).
    speed_rpm : float or None
        [rpm] the operating speed, the cap, or the analysed trials' permissible speed.
    bound_rpm : float or None
        [rpm] ``"operating_above_bound"``: today's bound speed.
    failing_rpm, point_rpm : float or None
        [rpm] ``"capped"``: the lowest failing speed, the fit's point estimate.
    middle_rpm : float or None
        [rpm] ``"capped"``: the planned point between the cap and the failing speed (None when
        none is planned).
    count : int or None
        ``"missing_first"``: the trials listed but not analysed.
    status : str or None
        ``"missing_first"``: the analysed trials' permissible speed status when it has no speed.
    needed : int or None
        ``"too_few_repetitions"``: the repetitions a validation needs.
    """

    code: PlanNoteCode
    speed_rpm: float | None = None
    bound_rpm: float | None = None
    failing_rpm: float | None = None
    point_rpm: float | None = None
    middle_rpm: float | None = None
    count: int | None = None
    status: BoundStatus | None = None
    needed: int | None = None


#: The plan's records whose ``code`` the schema publishes with each code's meaning.
PLAN_REASON_CODES: dict[str, dict[str, str]] = {
    "PointReason": POINT_REASON_CODES, "BracketReason": BRACKET_REASON_CODES,
    "ConfirmationReason": CONFIRMATION_REASON_CODES, "PlanNote": PLAN_NOTE_CODES}
