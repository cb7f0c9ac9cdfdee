"""The sentences of a body region's verdict reason
(:class:`~iso15066_report.assessment.record.VerdictReason`, with its trials'
:class:`~iso15066_report.assessment.record.TrialsReason`): one function per code; the analysis
gives codes and numbers, only this module puts them in words. A validation's reason
(:class:`~iso15066_report.assessment.record.ValidationReason`) is worded with its result's
numbers (:func:`validation_words`).

>>> from iso15066_report.assessment.record import TrialsReason
>>> trials_words(TrialsReason("trials_exceed", trials=4, failing=1, worst="abdomen_8000_1"))
'1 of 4 trials exceed a limit (worst: abdomen_8000_1)'
"""

from __future__ import annotations

from typing import Callable

from ..assessment.record import SpeedBound, TrialsReason, ValidationResult, VerdictReason
from ..core.standard import speed_axis


def _rpm(value: float | None) -> str:
    return speed_axis.speed_text(value or 0.0)


def permissible_words(permissible: SpeedBound) -> str:
    """``"permissible up to 3498 rpm"``, or why there is no such speed.

    >>> permissible_words(SpeedBound("bounded", 3497.6))
    'permissible up to 3498 rpm'
    >>> permissible_words(SpeedBound("not determined", None))
    'maximum permissible speed not determined'
    """
    if permissible.speed_rpm is None:
        return f"maximum permissible speed {permissible.status}"
    if permissible.status == "exceeded at zero speed":
        return ("no transient contact permissible (the bound exceeds the limit at "
                f"0 {speed_axis.unit()})")
    return f"permissible up to {_rpm(permissible.speed_rpm)}"


#: The words of each trials code.
TRIALS_WORDS: dict[str, Callable[[TrialsReason], str]] = {
    "trials_exceed": lambda r: f"{r.failing} of {r.trials} trials exceed a limit "
                               f"(worst: {r.worst})",
    "trials_within": lambda r: f"all {r.assessed} assessed trials are within the limits",
    "no_impact": lambda r: "no trial of this region has an impact",
    "not_fully_assessed": lambda r: "no trial of this region could be fully assessed",
}


def trials_words(r: TrialsReason | None) -> str:
    """The verdict of a region's trials at their own speeds, in words (empty: none)."""
    if r is None:
        return ""
    words = TRIALS_WORDS[r.code](r)
    if r.code in ("trials_exceed", "trials_within"):
        if r.without_impact:
            words += f"; {r.without_impact} trials without an impact"
        if r.not_assessed:
            words += f"; {r.not_assessed} trials not assessed (a check could not be made)"
    return words


def _as_driven(r: VerdictReason) -> str:
    v_op, v_axis = r.operating_speed_rpm or 0.0, r.driven_rpm
    return (f" (driven at {_rpm(v_axis)} at contact, as its trials were)"
            if v_axis is not None and round(v_axis) < round(v_op) else "")


def no_operating_speed(r: VerdictReason) -> str:
    """``no_operating_speed``: the permissible speed and the trials at their own speeds."""
    assert r.permissible is not None
    return (f"characterised, not validated: {permissible_words(r.permissible)}; give the "
            "application's operating speed (campaign.toml [application]) for a verdict; the "
            f"trials at their own speeds: {trials_words(r.trials)}")


def confirmation_trials_fail(r: VerdictReason) -> str:
    """``confirmation_trials_fail``: how many, and the worst."""
    return (f"{r.count} of {r.of} trials at or below the operating speed "
            f"{_rpm(r.operating_speed_rpm)} exceed a limit (worst: {r.worst} at "
            f"{_rpm(r.worst_speed_rpm)})")


def above_permissible(r: VerdictReason) -> str:
    """``above_permissible``: both speeds."""
    given = f" the {r.given} trials give" if r.given else ""
    return (f"the operating speed {_rpm(r.operating_speed_rpm)}{_as_driven(r)} is above the "
            f"maximum permissible speed{given} {_rpm(r.speed_rpm)}")


def _are(names: tuple[str, ...]) -> str:
    return f"{', '.join(names)} {'is' if len(names) == 1 else 'are'}"


def pending_trials(r: VerdictReason) -> str:
    """``pending_trials``: the trials pending, and what the lab must do."""
    assert r.permissible is not None
    capped = (f"the region is provisionally {permissible_words(r.permissible)}, below the "
              "operating speed" if r.permissible.speed_rpm is not None else
              "no permissible speed is given for now")
    why = []
    if r.unanalysed:
        why.append(f"{_are(r.unanalysed)} listed in campaign.toml [trials] but not analysed "
                   "(absent or rejected)")
    if r.unassessed:
        why.append(f"{_are(r.unassessed)} not assessed (a check could not be made)")
    todo = ("run the missing trials" if not r.unassessed else "repeat the trials not assessed"
            if not r.unanalysed else "run the missing trials and repeat those not assessed")
    return (f"the operating speed {_rpm(r.operating_speed_rpm)} cannot be validated: "
            f"{' and '.join(why)} and might have failed, so {capped}; {todo}")


def no_permissible_speed(r: VerdictReason) -> str:
    """``no_permissible_speed``: why there is no permissible speed."""
    assert r.permissible is not None
    return (f"the operating speed {_rpm(r.operating_speed_rpm)} cannot be validated: "
            f"{permissible_words(r.permissible)}")


def not_confirmed_at_speed(r: VerdictReason) -> str:
    """``not_confirmed_at_speed``: both speeds, the trials below."""
    lower = f" (the {r.of} trials below it do not confirm it)" if r.of else ""
    return (f"the operating speed {_rpm(r.operating_speed_rpm)}{_as_driven(r)} is at or below "
            f"the maximum permissible speed {_rpm(r.speed_rpm)}, but no assessed trial at the "
            f"operating speed confirms it{lower}: test at the operating speed")


def confirmation_not_assessed(r: VerdictReason) -> str:
    """``confirmation_not_assessed``: the confirmation trials not assessed."""
    return (f"the operating speed {_rpm(r.operating_speed_rpm)} is at or below the maximum "
            f"permissible speed {_rpm(r.speed_rpm)}, but {r.count} of the {r.of} confirmation "
            f"trials at it are not assessed ({', '.join(r.trial_ids)}): a check could not be "
            "made, so they might have failed; repeat them")


def above_tested_speeds(r: VerdictReason) -> str:
    """``above_tested_speeds``: the operating, permissible and highest tested speeds."""
    return (f"the operating speed {_rpm(r.operating_speed_rpm)} is at or below the maximum "
            f"permissible speed {_rpm(r.speed_rpm)}, but above the highest assessed tested "
            f"speed {_rpm(r.tested_rpm)}: the fit is extrapolated there and no trial confirms "
            "it; test at or above the operating speed")


def confirmed(r: VerdictReason) -> str:
    """``confirmed``: both speeds and the trials at the operating speed."""
    return (f"the operating speed {_rpm(r.operating_speed_rpm)}{_as_driven(r)} is at or below "
            f"the maximum permissible speed {_rpm(r.speed_rpm)} and all {r.count} trials at it "
            "pass")


def head_information_only(r: VerdictReason) -> str:
    """``head_information_only``: the application's statement."""
    return ("characterisation only, for information: transient contact with this region is "
            "not permissible (ISO/TS 15066 A.3.2), and the application states that it is "
            f"prevented by design ({r.statement}); these trials never set the campaign's "
            "maximum permissible speed")


def head_not_permissible(r: VerdictReason) -> str:
    """``head_not_permissible``: the operating speed given a head contact point."""
    return ("not permissible: transient contact with this region is not permissible "
            "(ISO/TS 15066 A.3.2), and the application gives it an operating speed of "
            f"{_rpm(r.operating_speed_rpm)} without stating that transient head contact is "
            "prevented by design; state how the application prevents it, or remove the "
            "contact point")


def _statistic(v: ValidationResult) -> str:
    """The tolerance bound of the repetitions' highest peaks against the limit (empty below 2
    repetitions)."""
    if v.bound is None or v.margin is None:
        return ""
    share = f"{100 * v.coverage:g} % of contacts, {100 * v.confidence:g} % confidence"
    return (f"; tolerance bound of the highest peaks ({share}) {v.bound:.1f} N, "
            f"{abs(v.margin):.1f} N {'above' if v.small_margin else 'below'} {v.limit:.1f} N")


def _unmade(v: ValidationResult) -> str:
    n = v.reason.not_assessed
    return f"; {n} not assessed" if n else ""


#: The words of each validation reason code (before the tolerance bound's).
VALIDATION_WORDS: dict[str, Callable[[ValidationResult], str]] = {
    "repetitions_fail": lambda v: (
        f"{v.reason.failing} of {v.repetitions} repetitions at the operating speed "
        f"{_rpm(v.speed_rpm)} exceed a limit (worst: {v.reason.worst}){_unmade(v)}"),
    "too_few_repetitions": lambda v: (
        f"validation at the operating speed {_rpm(v.speed_rpm)} needs at least "
        f"{v.reason.needed} assessed repetitions, {v.repetitions} given{_unmade(v)}: run "
        f"{(v.reason.needed or 0) - v.repetitions} more"),
    "tolerance_bound_above_limit": lambda v: (
        f"all {v.repetitions} repetitions at the operating speed {_rpm(v.speed_rpm)} pass, but "
        "the tolerance bound decides (validation rule) and it is above the limit: conformity "
        f"of {100 * v.coverage:g} % of contacts is not shown; run more repetitions"
        f"{_unmade(v)}"),
    "validated": lambda v: (
        f"validated at the operating speed {_rpm(v.speed_rpm)}: all {v.repetitions} "
        "repetitions pass, every impact and the pressure under the decision rule"
        f"{_unmade(v)}" + ("; passes, small margin: run more repetitions" if v.small_margin
                           else "")),
}


def validation_words(v: ValidationResult) -> str:
    """Why a validation's verdict is what it is, with its tolerance bound against the limit."""
    return VALIDATION_WORDS[v.reason.code](v) + _statistic(v)


#: The words of each verdict reason code (``validation`` is worded from the validation).
VERDICT_WORDS: dict[str, Callable[[VerdictReason], str]] = {
    "trials_not_assessed": lambda r: trials_words(r.trials),
    "no_operating_speed": no_operating_speed,
    "confirmation_trials_fail": confirmation_trials_fail,
    "above_permissible": above_permissible,
    "pending_trials": pending_trials,
    "no_permissible_speed": no_permissible_speed,
    "not_confirmed_at_speed": not_confirmed_at_speed,
    "confirmation_not_assessed": confirmation_not_assessed,
    "above_tested_speeds": above_tested_speeds,
    "confirmed": confirmed,
    "validation": lambda r: "",
    "head_information_only": head_information_only,
    "head_not_permissible": head_not_permissible,
}


def verdict_words(r: VerdictReason, validation: ValidationResult | None = None) -> str:
    """A region's verdict reason in words (``validation``: the region's, for that code)."""
    if r.code == "validation":
        words = validation_words(validation) if validation is not None else ""
    else:
        words = VERDICT_WORDS[r.code](r)
    if r.characterisation:
        words += (f"; {r.characterisation} trials above it are characterisation, not failing "
                  "the verdict")
    if r.head_transient:
        words += "; transient contact with this region is not permissible (ISO/TS 15066 A.3.2)"
    return words
