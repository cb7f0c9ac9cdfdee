"""The sentences of the reasons a campaign is not a plain PASS
(:class:`~iso15066_report.assessment.record.Blocker`): one function per blocker kind, written for
the lab (the campaign.toml key to change, the model equation a check uses). The analysis gives
the kind with its names and numbers; only this module puts them in words (the terminal summary,
the engineering report, the certificate's own wording starts from them), so a change of wording
changes no verdict.

>>> blocker_words(Blocker("missing_trial", files=("chest_r2.csv",)))
'trial missing: chest_r2.csv is listed in [trials] of campaign.toml but the file is absent (the campaign cannot pass without it)'
"""

from __future__ import annotations

from typing import Callable, Sequence

from ..assessment.impacts.force_filter import (CUTOFF_TOO_LOW, HIDES_EXCEEDANCE, LOWERS_PEAK,
                                               MAX_PEAK_REDUCTION)
from ..assessment.record import Blocker
from .check_words import reason_words
from .finding_words import MODEL_MISMATCH, flag_words
from .verdict_reasons import permissible_words, validation_words, verdict_words
from ..core.standard import speed_axis
from ..core.standard.speed_axis import speed_text
from .speed_reasons import note_words

#: Look-alike files and trials not assessed named in one sentence at most (the report's input
#: appendix lists them all).
NAMED_FILES = 10


def _first(items: Sequence[str], n: int, sep: str = ", ", more: str = " and {} more") -> str:
    """The first ``n`` of ``items`` joined by ``sep``, then how many more."""
    return sep.join(items[:n]) + (more.format(len(items) - n) if len(items) > n else "")


def _one(items: Sequence[str]) -> str:
    return items[0] if items else ""


def _naming(path: str, reason: str) -> str:
    """``reason``, prefixed with ``path`` unless it already names the file."""
    name = path.replace("\\", "/").rsplit("/", 1)[-1]
    return reason if path in reason or name in reason else f"{path}: {reason}"


def rejected_file(b: Blocker) -> str:
    """``rejected_input``: the file (its reader's reason names it) and why it matters."""
    return (f"file rejected: {_naming(_one(b.files), _one(b.details))} (its trial might have "
            "failed, so the campaign cannot pass)")


def missing_trial(b: Blocker) -> str:
    """``missing_trial``: the listed trial whose file is absent."""
    return (f"trial missing: {_one(b.files)} is listed in [trials] of campaign.toml but the "
            "file is absent (the campaign cannot pass without it)")


def permissible_speeds(b: Blocker) -> str:
    """The regions of a ``no_operating_speed`` blocker with their permissible speeds."""
    return "; ".join(f"{name} {permissible_words(bound)}"
                     for name, bound in zip(b.regions, b.speeds))


def no_operating_speed(b: Blocker) -> str:
    """``no_operating_speed``: the campaign.toml keys to give and the permissible speeds."""
    keys = ("operating_contact_speed_mm_s or operating_contact_speed"
            if speed_axis.is_contact() else "operating_speed_rpm or operating_contact_speed")
    return (f"no operating speed given (campaign.toml [application] {keys}): characterised, "
            f"not validated; permissible speeds: {permissible_speeds(b)}")


def region_reason(b: Blocker) -> str:
    """``validation_repetitions``: the region and the reason its validation gives."""
    return f"{_one(b.regions)}: {validation_words(b.validation) if b.validation else ''}"


def not_confirmed(b: Blocker) -> str:
    """``operating_speed_not_confirmed``: the region and its verdict reason."""
    return f"{_one(b.regions)}: {verdict_words(b.reason) if b.reason is not None else ''}"


def speed_not_determined(b: Blocker) -> str:
    """``speed_not_determined``: the region, with the status and reasons of its speed."""
    words = f"maximum permissible speed not determined for {_one(b.regions)}"
    bound = b.speed
    if bound is None:
        return words
    note = note_words(bound)
    if bound.status == "not determined":
        why = note or bound.status
    else:
        why = f"{bound.status} ({note})" if note else bound.status
    return f"{words}: {why}"


def pressure_not_assessed(b: Blocker) -> str:
    """``pressure_not_assessed``: the regions whose pressure is not assessed."""
    return (f"pressure not assessed for {', '.join(b.regions)}: ISO/TS 15066 requires force "
            "and pressure below their limits; give a pressure map, a peak pressure or the "
            "contact area for every trial")


def application_region(b: Blocker) -> str:
    """``application_region_not_assessed``: an application's region no trial covers."""
    return (f"{_one(b.regions)}: the application gives an operating speed for this body "
            "region, but no assessed trial covers it: the contact is not validated (test it, "
            "or remove it from the application)")


def unread_look_alike(b: Blocker) -> str:
    """``unread_look_alike``: the files (with the reason each is not read)."""
    named = _first([f"{f} ({r})" for f, r in zip(b.files, b.details)], NAMED_FILES, "; ",
                   "; and {} more")
    return (f"files that look like trials are not read: {named}; a trial out of sight might "
            "have failed, so the campaign cannot pass: move them into the campaign folder "
            "under their proper names, or out of it")


def few_repetitions(b: Blocker) -> str:
    """``few_repetitions``: the tested speeds with their repetitions under the region's
    permissible speed."""
    points = ", ".join(f"{speed_text(s)} ({n})" for s, n in zip(b.at_speeds, b.repetitions))
    speed = b.speed.speed_rpm if b.speed is not None and b.speed.speed_rpm is not None else 0.0
    return (f"{_one(b.regions)}: fewer than {b.needed} assessed repetitions at {points}, at or "
            f"below its permissible speed of {speed_text(speed)}: the speed stands on them, so "
            f"each needs {b.needed}")


def recording_incomplete(b: Blocker) -> str:
    """``recording_incomplete``: the trial and its recording's findings."""
    return f"recording incomplete: {_one(b.files)}: " + "; ".join(map(flag_words, b.flags))


def trials_not_assessed(b: Blocker) -> str:
    """``trial_not_assessed``: the trials (with why each is not assessed)."""
    why = [reason_words(r) if r is not None else "" for r in b.trial_reasons]
    why += [""] * (len(b.files) - len(why))
    named = _first([f"{f} ({n or 'a check could not be made'})"
                    for f, n in zip(b.files, why)], NAMED_FILES, "; ", "; and {} more")
    return (f"trials not assessed: {named}; a trial that demonstrates nothing might have "
            "failed, as a missing one might, so the campaign cannot pass")


def record_conflict(b: Blocker) -> str:
    """``record_conflict``: the trial and how its ``[trials]`` row contradicts its file (the
    reader's message)."""
    return f"{_one(b.files)}: {flag_words(b.flags[0]) if b.flags else ''}"


def implausible(b: Blocker) -> str:
    """``implausible_measurement``: the trial and every plausibility flag."""
    return f"implausible measurement in {_one(b.files)}: " + "; ".join(map(flag_words, b.flags))


def model_mismatch(b: Blocker) -> str:
    """``model_mismatch``: how many trials, the first three, the worst residual."""
    names = ", ".join(b.trials[:3]) + (", ..." if len(b.trials) > 3 else "")
    return (f"model mismatch in {b.count} of {b.of} trials ({names}): in free motion the HOSM "
            f"estimate stays up to {100 * (b.value or 0.0):.0f} % of the impact peaks away from "
            f"zero (threshold {100 * (b.threshold or 0.0):g} %): {MODEL_MISMATCH}; the "
            "campaign's parameters must describe the tested actuator before it can pass")


def model_ratio(b: Blocker) -> str:
    """``force_model_ratio_off``: the mean ratio, its scatter and the accepted range."""
    r = b.ratio
    if r is None:
        return "the measured force does not agree with the actuator's model"
    return (f"the measured force is {r.mean:.3f} times what the actuator's model (Eq. 16, from "
            f"the encoder and the motor torque) gives, on average over {r.n} trials (sd "
            f"{r.std:.3f}); accepted {1.0 - r.tolerance:.2f} to {1.0 + r.tolerance:.2f}: check "
            "the force device's calibration and unit, the lever arm and the actuator "
            "parameters")


#: What each force filter finding says the chosen filter does.
FILTER_WHAT = {
    LOWERS_PEAK: f"lowers peaks by more than {100 * MAX_PEAK_REDUCTION:g} %",
    CUTOFF_TOO_LOW: "has a cut-off below what the impacts' duration needs",
    HIDES_EXCEEDANCE: "brings a recorded peak above the limit under it",
}


#: Trials of a force filter finding named in one sentence at most.
SHOWN_FILES = 5


def shown_files(b: Blocker) -> str:
    """The first :data:`SHOWN_FILES` files of ``b``, then how many more."""
    return _first(b.files, SHOWN_FILES)


def force_filter(b: Blocker) -> str:
    """``force_filter_...``: what the chosen filter does, in how many trials, which."""
    return (f"the force filter chosen in campaign.toml {FILTER_WHAT[b.kind]} in {len(b.files)} "
            f"trial(s) ({shown_files(b)}): a filtered peak under the limit does not show the "
            "contact is; raise force_filter_cutoff_hz or set force_filter = \"none\"")


def uncertainty(b: Blocker) -> str:
    """``measurement_uncertainty_not_stated``: U not stated, or U = 0 without a reason."""
    if b.status == "zero without reason":
        return ("measurement uncertainty stated as U = 0 without a reason: guarded acceptance "
                "then has no guard band; the lab must say why U = 0 (campaign.toml [device] "
                "force_uncertainty_reason) before the campaign can pass")
    return ("measurement uncertainty not stated: guarded acceptance judges each force plus the "
            "device's expanded uncertainty U against its limit, and the campaign gives no U for "
            "the force measuring device (state U, or U = 0 with the reason), so it cannot pass")


def duplicate_recording(b: Blocker) -> str:
    """``duplicate_recording``: how the trials match, and which they are."""
    why = "; ".join(sorted({f"force samples correlating at {r:.7f}"
                            + (" and byte-equal control records" if equal else "")
                            for r, equal in zip(b.correlations, b.byte_equal)}))
    return (f"one recording under {len(b.files)} names ({why}): {_first(b.files, 8)}; "
            "independent repetitions never match so closely, so the campaign cannot pass on "
            "them")


def shared_pressure_map(b: Blocker) -> str:
    """``shared_pressure_map``: the map, the speeds and the trials that use it."""
    speeds = ", ".join(f"{s:.0f}" for s in b.at_speeds)
    return (f"one pressure map ({', '.join(b.files)}) is used by trials at {speeds} "
            f"{speed_axis.unit()} ({', '.join(b.trials)}): a map shows one contact, so the "
            "pressure at the other speeds is not measured")


#: The words of each blocker kind.
WORDS: dict[str, Callable[[Blocker], str]] = {
    "rejected_input": rejected_file,
    "missing_trial": missing_trial,
    "no_operating_speed": no_operating_speed,
    "operating_speed_not_confirmed": not_confirmed,
    "validation_repetitions": region_reason,
    "speed_not_determined": speed_not_determined,
    "pressure_not_assessed": pressure_not_assessed,
    "application_region_not_assessed": application_region,
    "unread_look_alike": unread_look_alike,
    "few_repetitions": few_repetitions,
    "recording_incomplete": recording_incomplete,
    "trial_not_assessed": trials_not_assessed,
    "record_conflict": record_conflict,
    "implausible_measurement": implausible,
    "model_mismatch": model_mismatch,
    "force_model_ratio_off": model_ratio,
    **{kind: force_filter for kind in FILTER_WHAT},
    "measurement_uncertainty_not_stated": uncertainty,
    "duplicate_recording": duplicate_recording,
    "shared_pressure_map": shared_pressure_map,
}


def blocker_words(blocker: Blocker) -> str:
    """The blocker's sentence for the lab (terminal summary, engineering report)."""
    return WORDS[blocker.kind](blocker)
