"""The sentences of a body region's fit and response reasons: a lack-of-fit test's and a
residual test's finding (:class:`~iso15066_report.assessment.record.LackOfFit`,
:class:`~iso15066_report.assessment.record.Diagnostic`), why a response's model was chosen
(:class:`~iso15066_report.assessment.record.ModelReason`, worded from the response's fits) and
which response limits the permissible speed
(:class:`~iso15066_report.assessment.record.ResponseReason`) and why a region is a validation
or a characterisation (:class:`~iso15066_report.assessment.record.CampaignKindReason`). One
function per code; the
analysis gives codes and numbers, only this module puts them in words.

>>> from iso15066_report.assessment.record import ModelReason
>>> model_reason_words(ModelReason("guarded_acceptance", force=275.0, limit=280.0,
...                                uncertainty=5.0), ())
'speeds derived against 275.0 N, the largest reading that conforms to the 280 N limit under guarded acceptance (U = 5 N)'
"""

from __future__ import annotations

from typing import Callable, Sequence

from ..assessment.record import (CampaignKindReason, Diagnostic, ForceSpeedFit, LackOfFit,
                                 ModelReason, ResponseReason, SpeedBound)
from ..core.standard.speed_axis import speed_text
from .speed_reasons import rejected_words

#: The models in words, as the reasons print them.
MODEL_WORDS = {"intercept": "with intercept", "origin": "through the origin"}


def lack_of_fit_words(lof: LackOfFit) -> str:
    """Why a lack-of-fit test was not made, or what its failure means (empty when it passed).

    >>> lack_of_fit_words(LackOfFit(None, None, -1, 3, 0.1, None, "no_lack_of_fit_df", 2))
    'not tested: 1 distinct speeds leave no degrees of freedom for lack of fit of a 2-parameter line'
    """
    if lof.code == "no_repeated_speed":
        return "not tested: no speed was repeated, so there is no pure error"
    if lof.code == "no_lack_of_fit_df":
        assert lof.parameters is not None
        return (f"not tested: {lof.df_lack_of_fit + lof.parameters} distinct speeds leave no "
                f"degrees of freedom for lack of fit of a {lof.parameters}-parameter line")
    if lof.code == "exact_fit":
        return "not tested: the line passes through every repeated value exactly"
    if lof.code == "lack_of_fit":
        return (f"lack of fit (p = {lof.p_value:.3g} < {lof.alpha:g}): the straight line does "
                "not describe these data")
    if lof.code == "lack_of_fit_exact_repetitions":
        return ("lack of fit: the repetitions agree exactly and the straight line misses their "
                "means, so it does not describe these data")
    return ""


def diagnostic_words(d: Diagnostic) -> str:
    """Why a residual test was not run, or what its failure means (empty when it passed)."""
    if d.code == "too_few_residuals":
        return f"not run: n = {d.n} < {d.n_needed}"
    if d.code == "residuals_all_equal":
        return "not run: residuals are all equal"
    if d.code == "squared_residuals_all_equal":
        return "not run: squared residuals are all equal"
    if d.code == "not_normal":
        return f"residuals not normal (p = {d.p_value:.3g} < {d.level})"
    if d.code == "variance_changes":
        return f"residual variance changes with speed (p = {d.p_value:.3g} < {d.level})"
    return ""


def _lof_words(fit: ForceSpeedFit) -> str:
    lof = fit.lack_of_fit
    if lof is None or lof.passed is None:
        return (f"{MODEL_WORDS[fit.model]}: lack of fit "
                f"{lack_of_fit_words(lof) if lof else 'not tested'}")
    verdict = "passes" if lof.passed else "fails"
    return f"{MODEL_WORDS[fit.model]} {verdict} lack of fit (p = {lof.p_value:.3g})"


def _speed_words(bound: SpeedBound) -> str:
    return bound.status if bound.speed_rpm is None else speed_text(bound.speed_rpm)


def _fitted(fits: Sequence[ForceSpeedFit]) -> list[ForceSpeedFit]:
    return [f for f in fits if f.status == "fitted"]


def _tests(fits: Sequence[ForceSpeedFit]) -> str:
    return "; ".join(_lof_words(f) for f in _fitted(fits))


def _level(fits: Sequence[ForceSpeedFit]) -> str:
    first = (_fitted(fits) or list(fits))[0]  # every fit has the same levels
    return (f"upper tolerance bound ({100 * first.coverage:g} % of contacts, "
            f"{100 * first.confidence:g} % confidence)")


def _fit(fits: Sequence[ForceSpeedFit], model: str) -> ForceSpeedFit:
    return next(f for f in fits if f.model == model)


def _no_line(r: ModelReason, fits: Sequence[ForceSpeedFit]) -> str:
    return (f"{_tests(fits)}: no line is used; {MODEL_WORDS[r.model]} is drawn, it has the "
            f"lower {_level(fits)} speed")


def _lower_of_two(r: ModelReason, fits: Sequence[ForceSpeedFit]) -> str:
    speeds = ", ".join(f"{MODEL_WORDS[f.model]} {_speed_words(f.tolerance_speed)}"
                       for f in _fitted(fits))
    return f"the lower {_level(fits)} speed of the two models ({speeds}); {_tests(fits)}"


def _only_model(r: ModelReason, fits: Sequence[ForceSpeedFit]) -> str:
    assert r.left_out is not None
    return (f"{MODEL_WORDS[r.model]}: the only model not contradicted by the data "
            f"({_tests(fits)}; {MODEL_WORDS[r.left_out]} left out); its {_level(fits)} speed "
            f"{_speed_words(_fit(fits, r.model).tolerance_speed)}")


def _guarded(r: ModelReason, fits: Sequence[ForceSpeedFit]) -> str:
    u = (f"U = {r.uncertainty:.3g} N" if r.uncertainty is not None else
         f"U = {r.uncertainty_percent:.3g} % of the reading")
    return (f"speeds derived against {r.force:.1f} N, the largest reading that conforms to the "
            f"{r.limit:.0f} N limit under guarded acceptance ({u})")


#: One sentence per model reason code
#: (:data:`~iso15066_report.assessment.record.ModelReasonCode`), from the reason and the fits.
MODEL_WORDS_OF: dict[str, Callable[[ModelReason, Sequence[ForceSpeedFit]], str]] = {
    "too_few_speeds_for_fit": lambda r, fits: (
        "through the origin (Eq. 27); too few distinct speeds for a fit"),
    "no_line_fits": _no_line,
    "lower_of_two_models": _lower_of_two,
    "only_model_not_contradicted": _only_model,
    "guarded_acceptance": _guarded,
}


def model_reason_words(reason: ModelReason, fits: Sequence[ForceSpeedFit]) -> str:
    """The sentence of one model reason, worded from the response's ``fits``."""
    return MODEL_WORDS_OF[reason.code](reason, fits)


def model_words(reasons: Sequence[ModelReason], fits: Sequence[ForceSpeedFit]) -> str:
    """Why the model was chosen: every reason's sentence joined by "; " (the region's
    ``chosen_model_reasons`` with its ``fits``, or the highest-peak ones with ``peak_fits``)."""
    return "; ".join(model_reason_words(r, fits) for r in reasons)


def _rpm(speed_rpm: float | None) -> str:
    return speed_text(speed_rpm or 0.0)


def _highest_peak_lack_of_fit(r: ResponseReason) -> str:
    why = ("the highest-peak line (first impact and re-impacts) fails the lack-of-fit test, "
           "so no line bounds the re-impacts between tested speeds: the speed stands only "
           f"on tested speeds at or below the first-impact line's {_rpm(r.first_speed_rpm)}")
    skipped = rejected_words(r.cap) if r.cap is not None else ""
    return f"{why}; {skipped}" if skipped else why


#: One sentence per response reason code
#: (:data:`~iso15066_report.assessment.record.ResponseReasonCode`).
RESPONSE_WORDS: dict[str, Callable[[ResponseReason], str]] = {
    "first_impact_no_speed": lambda r: "the first-impact line gives no permissible speed",
    "first_impact_exceeded_at_zero": lambda r: (
        f"the first-impact bound exceeds the limit at {speed_text(0)}"),
    "highest_peak_lack_of_fit": _highest_peak_lack_of_fit,
    "highest_peak_no_speed": lambda r: (
        f"the first-impact line limits it ({_rpm(r.first_speed_rpm)}); the highest-peak line "
        f"gives no speed ({r.peak_status})"),
    "highest_peak_limits": lambda r: (
        f"the highest-peak line (first impact and re-impacts) limits it: "
        f"{_rpm(r.peak_speed_rpm)}, below the first-impact line's {_rpm(r.first_speed_rpm)}, "
        "because re-impacts reach higher forces than the first contact"),
    "same_speed": lambda r: (
        f"the first-impact and highest-peak lines give the same speed, "
        f"{_rpm(r.first_speed_rpm)} (no re-impact above its first impact)"),
    "first_impact_limits": lambda r: (
        f"the first-impact line limits it: {_rpm(r.first_speed_rpm)}, below the "
        f"highest-peak line's {_rpm(r.peak_speed_rpm)}"),
}


def response_words(reason: ResponseReason | None) -> str:
    """Which response limits the permissible speed and why (empty without a reason)."""
    return RESPONSE_WORDS[reason.code](reason) if reason is not None else ""


def campaign_kind_words(reason: CampaignKindReason | None) -> str:
    """Why the region is a validation or a characterisation (empty without a reason).

    >>> campaign_kind_words(CampaignKindReason("speed_sweep", 3000.0, speeds=3))
    'a speed sweep (3 speeds tested): the permissible speed from the fit, the operating speed 3000 rpm validated against it'
    """
    if reason is None:
        return ""
    v_op = reason.operating_speed_rpm
    if reason.code == "validation":
        return (f"validation: every trial at the operating speed {_rpm(v_op)} "
                f"({reason.repetitions} repetitions), no speed sweep, so no fit and no "
                "permissible speed")
    why = (f"a speed sweep ({reason.speeds} speeds tested)" if reason.code == "speed_sweep" else
           f"tested at {_rpm(reason.speed_rpm)} only" if reason.code == "single_speed" else
           "no trial")
    if v_op is None:
        return f"{why}; no operating speed given"
    if reason.code == "speed_sweep":
        return (f"{why}: the permissible speed from the fit, the operating speed {_rpm(v_op)} "
                "validated against it")
    return why
