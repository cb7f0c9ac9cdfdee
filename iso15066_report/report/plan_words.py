"""The sentences of the next tests (:class:`~iso15066_report.assessment.record.NextTests`): why
each planned point is where it is (:class:`~iso15066_report.assessment.record.PointReason`),
whether the tested speeds bracket the crossing
(:class:`~iso15066_report.assessment.record.BracketReason`), why the confirmation set runs where
it does (:class:`~iso15066_report.assessment.record.ConfirmationReason`), the region's notes
(:class:`~iso15066_report.assessment.record.PlanNote`), the bound the plan shrinks and how the
design is chosen. The planner gives codes and numbers, only this module puts them in words.
Speeds print in the unit of the campaign being rendered (:func:`speed_axis.using`).

>>> from iso15066_report.assessment.record import PointReason
>>> point_reason_words(PointReason("prior_estimate", fraction=0.7, speed_rpm=704.2))
'0.7 x the prior estimate 704 rpm'
"""

from __future__ import annotations

from typing import Callable

from ..assessment.record import (BracketReason, NextTests, PlanNote, PlannedPoint, PointReason,
                                 RegionPlan)
from ..core.standard import speed_axis
from ..core.standard.speed_axis import speed_text


def _speed(value: float | None) -> str:
    return speed_text(0.0 if value is None else value)


def _g(value: float | None) -> str:
    return f"{0.0 if value is None else value:g}"


def limit_words(plan: RegionPlan) -> str:
    """The limit a region's plan is derived against, by name (``"transient force"``)."""
    return f"{plan.limit_basis} force"


def _confirmation_rule(limit: float, u: float) -> str:
    return f"each trial at or below {limit - u:g} N (limit {limit:g} N less U = {u:g} N)"


#: The words of each point reason code but ``"confirmation"`` (worded with its region's limit).
POINT_WORDS: dict[str, Callable[[PointReason], str]] = {
    "prior_estimate": lambda r: f"{r.fraction:g} x the prior estimate {_speed(r.speed_rpm)}",
    "below_bound_speed": lambda r: f"below the bound speed {_speed(r.speed_rpm)}",
    "above_point_estimate": lambda r: f"above the point estimate {_speed(r.speed_rpm)}",
    "design": lambda r: "shrinks the bound at the limit",
    "narrows_cap": lambda r: (f"between {_speed(r.speed_rpm)} (every trial passes) and "
                              f"{_speed(r.failing_rpm)} (trials fail): narrows the cap"),
    "not_analysed": lambda r: ("listed in campaign.toml [trials] but not analysed: "
                               f"{', '.join(r.trials)}"),
    "too_few_repetitions": lambda r: f"to reach {r.needed} repetitions at the operating speed",
    "small_margin": lambda r: "small margin: more repetitions narrow the tolerance bound",
}


def point_reason_words(reason: PointReason, limit: float = 0.0, u: float = 0.0) -> str:
    """Why a planned point is where it is, in words (``limit`` [N] and the device's ``u`` [N]:
    the region's, for a confirmation point)."""
    if reason.code == "confirmation":
        return _confirmation_rule(limit, u)
    return POINT_WORDS[reason.code](reason)


def point_words(point: PlannedPoint, plan: RegionPlan) -> str:
    """Why ``point`` of ``plan`` is where it is (the plan table's "Why", plan.csv's note)."""
    return point_reason_words(point.reason, plan.limit, plan.force_uncertainty)


#: Where a starting design's prior estimate comes from (after its speed).
PRIOR_WORDS: dict[str, Callable[[BracketReason], str]] = {
    "origin_line": lambda r: "the line through the origin of the data so far",
    "highest_tested": lambda r: "the highest tested speed (no actuator: no energy model)",
    "reduced_speed": lambda r: (f"ISO 10218-1's reduced speed {r.speed_rpm:g} mm/s (no actuator: "
                                "no energy model)"),
    "energy_model": lambda r: "the energy model (Eq. 1-3, the lower of J_d and J_hat)",
}


def _starting(why: str) -> Callable[[BracketReason], str]:
    return lambda r: (f"{why}: a starting design around {_speed(r.speed_rpm)} "
                      f"({PRIOR_WORDS[r.prior or 'origin_line'](r)})")


#: The words of each bracket reason code.
BRACKET_WORDS: dict[str, Callable[[BracketReason], str]] = {
    "bracketed": lambda r: "the tested speeds bracket the crossing",
    "none_at_or_below_bound": lambda r: ("no tested speed at or below the bound speed "
                                         f"({_speed(r.speed_rpm)})"),
    "none_at_or_above_point": lambda r: ("no tested speed at or above the point estimate "
                                         f"({_speed(r.speed_rpm)})"),
    "capped": lambda r: (f"bracketed by tested speeds {_speed(r.speed_rpm)} (every trial passes) "
                         f"and {_speed(r.failing_rpm)} (trials fail)"),
    "validation": lambda r: "validated at the operating speed: no speed sweep",
    "no_rising_fit": _starting("no fit with a rising force yet"),
    "no_speed_at_limit": _starting("the fit gives no speed at the limit"),
}


def bracket_words(plan: RegionPlan) -> str:
    """Whether the tested speeds bracket the crossing, or what they miss, in words."""
    return "; ".join(BRACKET_WORDS[r.code](r) for r in plan.bracket_reasons)


#: The words of each confirmation reason code.
CONFIRMATION_WORDS: dict[str, str] = {
    "operating_speed": "the application's operating speed",
    "bound_rounded_down": "today's bound speed, rounded down",
    "after_a_fit": "after a fit: plan again",
}


def confirmation_basis_words(plan: RegionPlan) -> str:
    """Why the confirmation set runs at its speed, and whether it is done already."""
    reason = plan.confirmation_reason
    words = CONFIRMATION_WORDS[reason.code]
    if reason.done:
        words += (f"; done: {reason.done} trials at {_g(plan.confirmation_speed_rpm)} "
                  f"{speed_axis.unit()}, all PASS")
    return words


def _capped(n: PlanNote) -> str:
    failing = _speed(n.failing_rpm)
    after = ("" if n.middle_rpm is None else
             f"; the bound after the plan ({_speed(n.middle_rpm)}) holds only if every trial at "
             f"{_speed(n.middle_rpm)} passes")
    return (f"the permissible speed is capped at {_speed(n.speed_rpm)} by trials failing at "
            f"{failing}, below the first-impact fit's crossing ({_speed(n.point_rpm)}): tests "
            f"above {failing} cannot raise it; to go higher, remove what fails there (see the "
            f"region's trial table, e.g. re-impacts), then test again{after}")


def _missing_first(n: PlanNote) -> str:
    shown = _speed(n.speed_rpm) if n.speed_rpm is not None else n.status
    return (f"run the listed trials not analysed first ({n.count}): until then the permissible "
            "speed is provisional, capped below them; the rest of the plan stands on the "
            f"analysed trials' {shown} and holds only if they pass")


#: The words of each plan note code.
NOTE_WORDS: dict[str, Callable[[PlanNote], str]] = {
    "plan_again": lambda n: "run these, then plan again: the design and the confirmation need a "
                            "fit",
    "operating_above_bound": lambda n: (
        f"the operating speed {_g(n.speed_rpm)} {speed_axis.unit()} is above today's bound "
        f"speed {_speed(n.bound_rpm)}: the confirmation is not expected to pass"),
    "bound_at_zero": lambda n: "no speed to confirm: the bound is at zero speed",
    "capped": _capped,
    "missing_first": _missing_first,
    "too_few_repetitions": lambda n: f"to reach {n.needed} repetitions at the operating speed",
    "small_margin": lambda n: "small margin: more repetitions narrow the tolerance bound",
    "validated_with_margin": lambda n: "nothing to add: every repetition passes with margin",
}


def notes_words(plan: RegionPlan) -> str:
    """What the lab should know about a region's plan, in words (empty: nothing)."""
    return "; ".join(NOTE_WORDS[n.code](n) for n in plan.notes)


def basis_words(plan: NextTests) -> str:
    """The bound the plan shrinks, in words (level and sidedness).

    >>> from iso15066_report.assessment.record import NextTests
    >>> plan = NextTests(6, 3, 3, "tolerance", 0.1, 0.95, 0.9, "c_optimal", (0.75, 1.25), 11,
    ...                  (), "")
    >>> basis_words(plan)
    'one-sided tolerance bound: 95 % of contacts at 90 % confidence'
    >>> import dataclasses
    >>> basis_words(dataclasses.replace(plan, basis="prediction"))
    'upper end of the two-sided 90 % prediction band (one-sided 95 %)'
    """
    if plan.basis == "prediction":
        return (f"upper end of the two-sided {100 * (1 - plan.alpha):g} % prediction band "
                f"(one-sided {100 * (1 - plan.alpha / 2):g} %)")
    return (f"one-sided tolerance bound: {100 * plan.coverage:g} % of contacts at "
            f"{100 * plan.confidence:g} % confidence")


def criterion_words(plan: NextTests) -> str:
    """How the design trials were chosen, in words (printed with the plan)."""
    low, high = plan.window
    return (
        f"design trials maximise the speed at which the {basis_words(plan)} reaches "
        "the limit, predicted with today's fit (coefficients and residual spread) and the "
        "planned speeds' leverage and degrees of freedom, the lower over the intercept and "
        "through-origin models; equivalently they minimise the variance of the inverse "
        f"prediction at the crossing (c-optimal design). Candidates: {plan.candidates} speeds "
        f"from {low:g} to {high:g} x the point estimate; greedy choice, then exchange"
    )
