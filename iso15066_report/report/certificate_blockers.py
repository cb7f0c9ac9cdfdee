"""The reasons a campaign cannot pass, as the certificate prints them.

A :class:`~iso15066_report.assessment.record.Blocker`'s message is written for the lab: it names the
campaign.toml key to change, the model equation a check uses, the observer that found it. The
certificate speaks to the lab's customer in the standard's words: what is missing or not shown,
and that the campaign therefore cannot pass. The lab's message stays in metrics.json, the
terminal summary and the engineering report. Selects and formats; never recomputes.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from ..assessment.record import Blocker
from .speed_reasons import blocker_words

#: Blocker kinds whose message the certificate rewords; every other kind's message is already
#: in a safety engineer's words and is printed as it is (after :func:`plain_words`).
_MISSING = re.compile(r"trial missing: (?P<name>.+?) is listed in")
_PERMISSIBLE = re.compile(r"permissible speeds: (?P<speeds>.*)$")
_FILTER = re.compile(r"in (?P<n>\d+) trial\(s\) \((?P<files>.*?)\):")
_RATIO = re.compile(r"the measured force is (?P<mean>[\d.]+) times .*? accepted "
                    r"(?P<low>[\d.]+) to (?P<high>[\d.]+)")
_MISMATCH = re.compile(r"model mismatch in (?P<n>\d+) of (?P<of>\d+) trials \((?P<names>.*?)\):")
_FILTER_WHAT = {
    "force_filter_lowers_peak": "lowers the peak forces by more than the accepted amount",
    "force_filter_cutoff_too_low": "has a cut-off frequency too low for the impacts' duration",
    "force_filter_hides_exceedance": "brings a recorded peak above the limit under it",
}


def _group(pattern: re.Pattern[str], message: str, name: str, default: str = "") -> str:
    found = pattern.search(message)
    return found.group(name) if found else default


def _missing_trial(message: str) -> str:
    name = _group(_MISSING, message, "name", "a listed trial")
    return (f"Trial missing: {name} is listed in the test plan but its recording is absent; "
            "the campaign cannot pass without it.")


_REJECTED = re.compile(r"file rejected: (?P<path>[^:(]+?)(?::| \()")


def _rejected(message: str) -> str:
    path = _group(_REJECTED, message, "path", "an input file")
    return (f"File not accepted: {path} could not be assessed (the reason is in the appendix); "
            "its trial might have failed, so the campaign cannot pass.")


def _no_operating_speed(message: str) -> str:
    speeds = _group(_PERMISSIBLE, message, "speeds")
    return ("No operating speed of the application was given: the campaign characterises the "
            "maximum permissible speeds" + (f" ({speeds})" if speeds else "")
            + ", it validates no application.")


def _uncertainty(message: str) -> str:
    if "U = 0 without a reason" in message:
        return ("The measurement uncertainty is stated as zero without a reason: the decision "
                "rule then has no guard band, so the campaign cannot pass until the lab "
                "states why.")
    return ("The measurement uncertainty of the force measuring device is not stated: the "
            "decision rule judges each force plus its expanded uncertainty against the limit, "
            "so the campaign cannot pass without it.")


def _force_filter(kind: str) -> Callable[[str], str]:
    def words(message: str) -> str:
        files = _group(_FILTER, message, "files")
        return (f"The force filter applied {_FILTER_WHAT[kind]}"
                + (f" ({files})" if files else "")
                + ": a filtered peak under the limit does not show that the contact is under "
                  "it, so the campaign cannot pass on these peaks.")
    return words


def _model_ratio(message: str) -> str:
    found = _RATIO.search(message)
    what = (f" (on average {found.group('mean')} times, accepted {found.group('low')} to "
            f"{found.group('high')})" if found else "")
    return ("The measured forces do not agree with the forces expected from the robot's "
            f"drive{what}: the calibration and unit of the force measuring device, the lever "
            "arm and the robot's parameters must be checked before the campaign can pass.")


def _model_mismatch(message: str) -> str:
    found = _MISMATCH.search(message)
    where = f" (in {found.group('n')} of {found.group('of')} trials)" if found else ""
    return ("The robot's parameters used in the analysis do not describe the tested robot"
            f"{where}: the campaign cannot pass until they do.")


def _implausible(message: str) -> str:
    # The model-consistency check names the equation and the observers' model it uses.
    return plain_words(message.replace("the observers' model", "the robot's drive model"))


_WORDS: dict[str, Callable[[str], str]] = {
    "missing_trial": _missing_trial,
    "rejected_input": _rejected,
    "no_operating_speed": _no_operating_speed,
    "measurement_uncertainty_not_stated": _uncertainty,
    "force_model_ratio_off": _model_ratio,
    "model_mismatch": _model_mismatch,
    "implausible_measurement": _implausible,
    **{kind: _force_filter(kind) for kind in _FILTER_WHAT},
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
    words = _WORDS.get(blocker.kind, plain_words)(blocker_words(blocker))
    words = words[:1].upper() + words[1:]
    return words if words.endswith(".") else words + "."


def certificate_blockers(blockers: tuple[Blocker, ...] | list[Blocker]) -> tuple[str, ...]:
    """The certificate's sentences, one per blocker, in the analysis's order."""
    return tuple(certificate_blocker(b) for b in blockers)
