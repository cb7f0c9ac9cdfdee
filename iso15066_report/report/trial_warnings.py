"""What the report lists under a trial's warnings and on a region's page beside its flags,
composed from the typed findings (:mod:`.finding_words`, :mod:`.check_words` word each): the
analysis keeps only the reader's warnings in ``TrialResult.warnings``.
"""

from __future__ import annotations

from ..assessment.record import Analysis, RegionFlag, RegionResult, TrialResult
from .check_words import reason_words
from .finding_words import filter_finding_words, flag_words, free_motion_words
from .region_flag_words import region_flag_words


def reimpact_words(trial: TrialResult) -> str:
    """A re-impact above the first impact (the fit takes the first; the re-impact is checked
    against the limits and said in words)."""
    return (f"re-impact of {trial.reimpact_force or 0.0:.1f} N above the first impact's "
            f"{trial.first_impact_force or 0.0:.1f} N: the controller drives into the body again")


def trial_warnings(trial: TrialResult) -> tuple[str, ...]:
    """What the report lists under a trial's warnings, in this order: the reader's warnings,
    each impact outside the control record, the force filter findings, a re-impact above the
    first impact, why no impact was found, a flagged model fit, the plausibility flags, the
    Python warnings."""
    out = list(trial.warnings)
    out += [f"impact {i.index} at {i.outside_control_onset:.3f} s (device clock) lies outside "
            "the control record: no observer metrics"
            for i in trial.impacts if i.outside_control_onset is not None]
    out += [filter_finding_words(f) for f in trial.force_filter_findings]
    if trial.reimpact_above_first:
        out.append(reimpact_words(trial))
    if not trial.impacts and trial.reason is not None:
        out.append(reason_words(trial.reason))
    if trial.free_motion is not None and trial.free_motion.flagged:
        out.append(f"model fit: {free_motion_words(trial.free_motion)}")
    out += [flag_words(f) for f in trial.flags]
    return (*out, *trial.python_warnings)


def is_speed_axis_flag(flag: RegionFlag) -> bool:
    """Whether a region flag is a trial's commanded and measured contact speed apart (the
    certificate says those once, for the region)."""
    return flag.code == "contact_speed_differs"


def region_flags(analysis: Analysis, region: RegionResult,
                 contact_speed: bool = True) -> tuple[str, ...]:
    """The findings a lab must see on a region's page: its flags in words, with the force
    filter findings of its trials (``trial_id: finding``) before the contact speed flags
    (left out with ``contact_speed=False``: the certificate says those once)."""
    trials = analysis.trials_in(region)
    by_file = {t.source_file: t for t in reversed(trials)}
    filtered = [f"{by_file[name].trial_id}: {filter_finding_words(f)}"
                for name in region.force_filter_trials if name in by_file
                for f in by_file[name].force_filter_findings]
    at = next((k for k, flag in enumerate(region.flags) if is_speed_axis_flag(flag)),
              len(region.flags))
    speed = [f for f in region.flags[at:] if contact_speed or not is_speed_axis_flag(f)]
    return (*map(region_flag_words, region.flags[:at]), *filtered,
            *map(region_flag_words, speed))
