"""The reasons a campaign cannot pass, as the certificate prints them.

A :class:`~iso15066_report.assessment.record.Blocker`'s words for the lab
(:mod:`.blocker_words`) name the campaign.toml key to change, the model equation a check uses,
the observer that found it. The certificate speaks to the lab's customer in the standard's
words: what is missing or not shown, and that the campaign therefore cannot pass. The lab's
words stay in the terminal summary and the engineering report. The kinds the certificate
rewords are built from the blocker's fields (its files, counts, ratio, regions and speeds),
never read back out of a sentence; every other kind's words are already in a safety
engineer's words and are printed as they are, cleaned by :func:`plain_words`. Its regular
expressions only clean text: they drop the lab's references (a campaign.toml key, section or
``[trials]`` list, a model equation) from the words of :mod:`.blocker_words` and the findings
they quote; none takes a name or a number out of them. Selects and formats; never recomputes.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from ..assessment.record import Blocker
from .blocker_words import blocker_words, permissible_speeds, shown_files

#: What the chosen force filter does, for each force filter kind.
_FILTER_WHAT = {
    "force_filter_lowers_peak": "lowers the peak forces by more than the accepted amount",
    "force_filter_cutoff_too_low": "has a cut-off frequency too low for the impacts' duration",
    "force_filter_hides_exceedance": "brings a recorded peak above the limit under it",
}


def _missing_trial(b: Blocker) -> str:
    name = b.files[0] if b.files else "a listed trial"
    return (f"Trial missing: {name} is listed in the test plan but its recording is absent; "
            "the campaign cannot pass without it.")


def _rejected(b: Blocker) -> str:
    path = b.files[0] if b.files else "an input file"
    return (f"File not accepted: {path} could not be assessed (the reason is in the appendix); "
            "its trial might have failed, so the campaign cannot pass.")


def _no_operating_speed(b: Blocker) -> str:
    speeds = permissible_speeds(b)
    return ("No operating speed of the application was given: the campaign characterises the "
            "maximum permissible speeds" + (f" ({speeds})" if speeds else "")
            + ", it validates no application.")


def _uncertainty(b: Blocker) -> str:
    if b.status == "zero without reason":
        return ("The measurement uncertainty is stated as zero without a reason: the decision "
                "rule then has no guard band, so the campaign cannot pass until the lab "
                "states why.")
    return ("The measurement uncertainty of the force measuring device is not stated: the "
            "decision rule judges each force plus its expanded uncertainty against the limit, "
            "so the campaign cannot pass without it.")


def _force_filter(b: Blocker) -> str:
    files = shown_files(b)
    return (f"The force filter applied {_FILTER_WHAT[b.kind]}"
            + (f" ({files})" if files else "")
            + ": a filtered peak under the limit does not show that the contact is under "
              "it, so the campaign cannot pass on these peaks.")


def _model_ratio(b: Blocker) -> str:
    r = b.ratio
    what = (f" (on average {r.mean:.3f} times, accepted {1.0 - r.tolerance:.2f} to "
            f"{1.0 + r.tolerance:.2f})" if r is not None else "")
    return ("The measured forces do not agree with the forces expected from the robot's "
            f"drive{what}: the calibration and unit of the force measuring device, the lever "
            "arm and the robot's parameters must be checked before the campaign can pass.")


def _model_mismatch(b: Blocker) -> str:
    where = f" (in {b.count} of {b.of} trials)" if b.count is not None else ""
    return ("The robot's parameters used in the analysis do not describe the tested robot"
            f"{where}: the campaign cannot pass until they do.")


def _implausible(b: Blocker) -> str:
    # The model-consistency check names the equation and the observers' model it uses.
    return plain_words(blocker_words(b).replace("the observers' model", "the robot's drive model"))


#: Blocker kinds the certificate rewords; every other kind's words are printed as they are
#: (after :func:`plain_words`).
_WORDS: dict[str, Callable[[Blocker], str]] = {
    "missing_trial": _missing_trial,
    "rejected_input": _rejected,
    "no_operating_speed": _no_operating_speed,
    "measurement_uncertainty_not_stated": _uncertainty,
    "force_model_ratio_off": _model_ratio,
    "model_mismatch": _model_mismatch,
    "implausible_measurement": _implausible,
    **{kind: _force_filter for kind in _FILTER_WHAT},
}

#: The lab's references in a sentence, and what the certificate says instead: the trial list
#: of campaign.toml is the test plan; a parenthesis that only points at a campaign.toml key, a
#: model equation and any other section reference are the lab's words.
_TEST_PLAN = re.compile(r"(?:in )?(?:campaign\.toml \[trials\]|\[trials\] of campaign\.toml)")
_POINTER = re.compile(r" ?\((?:campaign\.toml )?\[[a-z_.]+\][^()]*\)")
_SECTION = re.compile(r"(?:campaign\.toml )?\[[a-z_]+(?:\.[A-Za-z0-9_-]+)*\] ?")
_EQUATION = re.compile(r" ?\((?:Eq|Eqs)\. [\d\-, ]+\)")


def plain_words(text: str) -> str:
    """``text`` in the certificate's words: "listed in campaign.toml [trials]" is "listed in
    the test plan"; a parenthesis pointing at a key, a model equation and a section reference
    are left out; campaign.toml is "the campaign file".

    >>> plain_words("x.csv is listed in campaign.toml [trials] but not analysed")
    'x.csv is listed in the test plan but not analysed'
    >>> plain_words("give the operating speed (campaign.toml [application]) for a verdict")
    'give the operating speed for a verdict'
    """
    text = _TEST_PLAN.sub("in the test plan", text)
    text = _EQUATION.sub("", _POINTER.sub("", text))
    text = _SECTION.sub("", text).replace("campaign.toml", "the campaign file")
    return re.sub(r"  +", " ", text).strip()


def certificate_blocker(blocker: Blocker) -> str:
    """One blocker's sentence on the certificate, with a capital and a full stop."""
    reword = _WORDS.get(blocker.kind)
    words = reword(blocker) if reword is not None else plain_words(blocker_words(blocker))
    words = words[:1].upper() + words[1:]
    return words if words.endswith(".") else words + "."


def certificate_blockers(blockers: tuple[Blocker, ...] | list[Blocker]) -> tuple[str, ...]:
    """The certificate's sentences, one per blocker, in the analysis's order."""
    return tuple(certificate_blocker(b) for b in blockers)
