"""The sentences of the reasons a speed is what it is
(:class:`~iso15066_report.assessment.record.SpeedReason`): one function per reason code, and the
notes built from them (a bound's note, the maximum's, the provisional maximum's).
The analysis gives codes and numbers; only this module puts them in words, so a change of
wording changes no verdict.

>>> from iso15066_report.assessment.record import SpeedBound, SpeedReason
>>> note_words(SpeedBound("bounded", 7253.0, (SpeedReason(
...     "extrapolated", speed_rpm=4000.0, side="above"),), extrapolated=True))
'extrapolated above the highest tested speed (4000 rpm): confirm by a test at this speed'
"""

from __future__ import annotations

from typing import Callable, Sequence

from ..assessment.record import OverallResult, SpeedBound, SpeedReason
from ..core.standard.speed_axis import speed_text, unit


def _named(items: Sequence[str]) -> str:
    """At most five names, then how many more."""
    return ", ".join(items[:5]) + (f" and {len(items) - 5} more" if len(items) > 5 else "")


def _files_words(names: Sequence[str]) -> str:
    return f"{_named(names)} {'is' if len(names) == 1 else 'are'}"


def cap_words(cap: SpeedBound) -> str:
    """The cap in words, with its numbers (every printed cap says what it is).

    >>> cap_words(SpeedBound("bounded", 400.0, basis="capped_at_tested_speed",
    ...                      one_sample_bound=115.2, limit=125.0))
    'capped at the tested speed 400 rpm (all trials pass; one-sample tolerance bound 115.2 N <= 125 N)'
    >>> cap_words(SpeedBound("bounded", 387.2, basis="capped_at_tested_speed",
    ...                      one_sample_bound=115.2, limit=125.0, tested_speed_rpm=400.0))[:95]
    'capped at the tested speed 400 rpm, driven at 387 rpm (the lowest measured contact speed there)'
    """
    assert cap.speed_rpm is not None
    tested = cap.tested_speed_rpm if cap.tested_speed_rpm is not None else cap.speed_rpm
    driven = (f", driven at {speed_text(cap.speed_rpm)} (the lowest measured contact speed there)"
              if round(cap.speed_rpm) < round(tested) else "")
    return (f"capped at the tested speed {speed_text(tested)}{driven} (all trials pass; one-sample "
            f"tolerance bound {cap.one_sample_bound:.1f} N <= {cap.limit:g} N)")


def rejected_words(cap: SpeedBound) -> str:
    """Why higher passing tested speeds are no cap, or empty (in the response's reason and, in
    the report, the cap's).

    >>> rejected_words(SpeedBound("bounded", 300.0, rejected_caps=((400.0, 127.47),),
    ...                           limit=125.0))
    'at 400 rpm every trial passes but the one-sample tolerance bound of the highest peaks is 127.5 N, above 125 N'
    """
    parts = []
    for speed, bound in cap.rejected_caps:
        if bound is None:  # a single trial
            parts.append(f"at {speed_text(speed)} a single trial passes (no tolerance bound from "
                         "one trial)")
        else:
            parts.append(f"at {speed_text(speed)} every trial passes but the one-sample tolerance "
                         f"bound of the highest peaks is {bound:.1f} N, above {cap.limit:g} N")
    return "; ".join(parts)


def _with_rejected(why: str, cap: SpeedBound | None) -> str:
    skipped = rejected_words(cap) if cap is not None else ""
    return f"{why}; {skipped}" if skipped else why


def _cap(reason: SpeedReason) -> SpeedBound:
    assert reason.cap is not None, reason.code
    return reason.cap


def _failing_trial_cap(r: SpeedReason) -> str:
    cap = _cap(r)
    why = _with_rejected(
        f"trials fail at {speed_text(r.speed_rpm or 0.0)} (worst: {r.names[0]}), below the lines' "
        f"bound of {speed_text(r.line_speed_rpm or 0.0)} (a re-impact, the quasi-static force or "
        "the pressure can fail below it)", cap)
    if cap.speed_rpm is None:
        return (f"{why}; no lower tested speed where every trial passes within the one-sample "
                "tolerance bound: test lower")
    return (f"{why}; so it is {cap_words(cap)}, the highest tested speed below them that meets "
            "both (conservative)")


def _highest_peak_cap(r: SpeedReason) -> str:
    cap = _cap(r)
    why = _with_rejected(
        "the highest-peak line (first impact and re-impacts) fails the lack-of-fit test, so no "
        "line bounds the re-impacts between tested speeds: the speed stands only on tested "
        f"speeds at or below the first-impact line's {speed_text(r.line_speed_rpm or 0.0)}", cap)
    if cap.speed_rpm is None:
        return f"{why}; no such tested speed meets the one-sample tolerance bound"
    return f"{why}: {cap_words(cap)}"


def _unassessed_trials(r: SpeedReason) -> str:
    return (f"provisional: trials not assessed at {speed_text(r.speed_rpm or 0.0)} "
            f"({', '.join(r.names)}) might have failed")


def _unassessed_trial_cap(r: SpeedReason) -> str:
    cap = _cap(r)
    why = (f"{_unassessed_trials(r)}, at or below the {speed_text(r.line_speed_rpm or 0.0)} the "
           "others give")
    if cap.speed_rpm is None:
        return (f"{why}, and no lower tested speed has every trial assessed and passing within "
                "the one-sample tolerance bound")
    return (f"{why}: {cap_words(cap)}, the highest tested speed below them where every trial is "
            "assessed and passes (conservative)")


def _listed(r: SpeedReason) -> str:
    return (f"provisional: {_files_words(r.names)} listed in campaign.toml [trials] but not "
            "analysed (absent or rejected), and might have failed")


def _present(r: SpeedReason) -> str:
    return speed_text(r.line_speed_rpm) if r.line_speed_rpm is not None else r.status


def _missing_trials(r: SpeedReason) -> str:
    gives = (f"which give {_present(r)}" if r.line_speed_rpm is not None else
             f"which give no permissible speed ({r.status})")
    return (f"{_listed(r)}; the speed stands on the trials present, {gives}; running the "
            "missing trials settles it (their forces may move the fit)")


def _missing_trial_cap(r: SpeedReason) -> str:
    cap, lowest, present = _cap(r), speed_text(r.speed_rpm or 0.0), _present(r)
    why = _with_rejected(f"{_listed(r)}; the lowest at {lowest} ({', '.join(r.names_at_speed)}), "
                         f"at or below the {present} the trials present give", cap)
    if cap.speed_rpm is None:
        return (f"{why}; no lower tested speed where every trial is present and passes within "
                "the one-sample tolerance bound, so no permissible speed is given; running the "
                f"missing trials may raise it back to {present}")
    return (f"{why}; so it is {cap_words(cap)}, the highest tested speed below {lowest} where "
            "every trial is present and that meets both (conservative); running the missing "
            f"trials may raise it back to {present}")


def _too_few_speeds(r: SpeedReason) -> str:
    n = r.distinct_speeds or 0
    return (f"{n} distinct speed{'s' if n != 1 else ''} (at least {r.needed_speeds} needed for a "
            "fit with a band)")


def _at_zero(curve: str) -> Callable[[SpeedReason], str]:
    def words(r: SpeedReason) -> str:
        return (f"the {curve} is {r.force or 0.0:.1f} N at {speed_text(0)}, above the "
                f"{r.limit:g} N limit")
    return words


def _lack_of_fit_failed(r: SpeedReason) -> str:
    p = f"p = {r.p_value:.3g}" if r.p_value is not None else "p not given"
    return ("no straight line describes these data: the line with intercept fails the "
            f"lack-of-fit test at {r.alpha:g} ({p}), and the line through the origin, a special "
            "case of it, cannot rescue it; so no permissible speed is given from a line; test at "
            "more speeds or model the curvature")


def _extrapolated(r: SpeedReason) -> str:
    of = f" of {r.region}" if r.region else ""
    which = "lowest" if r.side == "below" else "highest"
    return (f"extrapolated {r.side} the {which} tested speed{of} ({r.speed_rpm:g} {unit()}): "
            "confirm by a test at this speed")


def _refuted(r: SpeedReason) -> str:
    who = f"{r.region}: trials" if r.region else "trials"
    return (f"{who} fail at {speed_text(r.speed_rpm or 0.0)}, at or below this speed (the fit "
            "takes first impacts only): not supported by the data, not a speed to test")


def _constant(text: str) -> Callable[[SpeedReason], str]:
    return lambda r: text


def _in_files(head: str, tail: str) -> Callable[[SpeedReason], str]:
    return lambda r: f"provisional: {head} {_named(r.names)} {tail}"


#: One sentence per reason code (:data:`~iso15066_report.assessment.record.SpeedReasonCode`).
WORDS: dict[str, Callable[[SpeedReason], str]] = {
    "too_few_speeds": _too_few_speeds,
    "tolerance_bound_not_rising": _constant(
        "the upper tolerance bound never reaches the limit (it does not rise with speed), so the "
        "data give no speed"),
    "band_not_rising": _constant(
        "the upper bound falls with speed (b1 + t sqrt(V11) <= 0): it never reaches the limit, so "
        "the data give no speed"),
    "fit_not_rising": _constant(
        "the fitted force does not rise with speed, so no speed reaches the limit"),
    "tolerance_bound_exceeded_at_zero": _at_zero("upper tolerance bound"),
    "band_exceeded_at_zero": _at_zero("upper band"),
    "fit_exceeded_at_zero": _at_zero("fit"),
    "lack_of_fit_failed": _lack_of_fit_failed,
    "extrapolated": _extrapolated,
    "refuted_by_failing_trials": _refuted,
    "failing_trial_cap": _failing_trial_cap,
    "highest_peak_lack_of_fit_cap": _highest_peak_cap,
    "unassessed_trial_cap": _unassessed_trial_cap,
    "missing_trial_cap": _missing_trial_cap,
    "unassessed_trials": _unassessed_trials,
    "missing_trials": _missing_trials,
    "recording_incomplete": _in_files(
        "the recording of", "is incomplete (a later contact may be missing, so the trial "
        "supports no speed)"),
    "implausible_measurement": _in_files(
        "implausible measurement in", "(until it is explained, the trial's forces and so this "
        "speed are not trusted)"),
    "force_filter_findings": _in_files(
        "the chosen force filter fails its rules on", "(a filtered peak may understate the "
        "contact force)"),
    "model_mismatch": _in_files(
        "model mismatch in", "(the campaign's parameters may not describe the tested actuator)"),
    "pressure_not_assessed": _constant(
        "provisional: the pressure of this region is not assessed (a pressure failure below this "
        "speed could not be seen)"),
    "unlisted_rejected_files": _in_files(
        "rejected file(s)", "not listed in campaign.toml [trials]: their body region is not "
        "known, they may be trials of this region and might have failed"),
    "provisional_regions": lambda r: (
        f"the permissible speed of {_named(r.names)} stands on incomplete data (the region pages "
        "say what is missing)"),
    "campaign_incomplete": _constant(
        "the campaign is INCOMPLETE: the maximum is not established until every reason listed "
        "with the verdict is resolved"),
}


def reason_words(reason: SpeedReason) -> str:
    """The sentence of one reason."""
    return WORDS[reason.code](reason)


def reasons_words(reasons: Sequence[SpeedReason]) -> str:
    """The sentences of ``reasons`` joined by "; " (empty without any)."""
    return "; ".join(reason_words(r) for r in reasons)


def note_words(bound: SpeedBound) -> str:
    """A speed's note: why it is what it is, every reason in order (empty without any)."""
    return reasons_words(bound.reasons)


def provisional_words(overall: OverallResult) -> str:
    """Why the maximum is provisional, in one sentence (empty when it is not).

    >>> from iso15066_report.assessment.record import SpeedReason
    >>> o = OverallResult("INCOMPLETE", "tolerance_speed", "bounded", 300.0, None, None, "chest",
    ...                   None, None, (), (), provisional=True,
    ...                   provisional_reasons=(SpeedReason("campaign_incomplete"),))
    >>> provisional_words(o)[:40]
    'Provisional: the campaign is INCOMPLETE:'
    """
    if not overall.provisional_reasons:
        return ""
    return f"Provisional: {reasons_words(overall.provisional_reasons)}."
