"""One reason the campaign is not a plain PASS (:class:`Blocker`): a stable kind and the names
and numbers of what it found, never a sentence of its own (the report words it,
:mod:`iso15066_report.report.blocker_words`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .check_reasons import CheckReason
from .measurement import ForceModelRatio, PlausibilityFlag
from .serialisation import Serialisable
from .region_reasons import VerdictReason
from .validation import ValidationResult
from .verdicts import SpeedBound


#: Each blocker kind, what it means and the fields of :class:`Blocker` it uses (published in
#: metrics.schema.json and docs/metrics-json.md; the sentence of each is in
#: :mod:`iso15066_report.report.blocker_words`). Every kind keeps the campaign from a PASS:
#: ``rejected_input`` and ``missing_trial`` are input errors (exit code 2),
#: ``no_operating_speed`` alone makes it CHARACTERISED (exit code 5), every other kind
#: INCOMPLETE (exit code 4).
BLOCKER_KINDS: dict[str, str] = {
    "rejected_input": "an input file could not be read or used: `files[0]`, the reader's reason "
                      "`details[0]`; its trial might have failed",
    "missing_trial": "a trial listed in campaign.toml [trials] has no file: `files[0]`",
    "no_operating_speed": "no operating speed is given: the regions `regions` are characterised "
                          "(their permissible speeds `speeds`), not validated",
    "operating_speed_not_confirmed": "no trial at or below the operating speed confirms it: "
                                     "region `regions[0]`, why `reason`",
    "speed_not_determined": "an assessed region has no permissible speed: `regions[0]`, its "
                            "speed `speed` (status and reasons)",
    "pressure_not_assessed": "the pressure of the assessed regions `regions` is not assessed",
    "validation_repetitions": "a validation has too few repetitions: region `regions[0]`, its "
                              "`validation`",
    "application_region_not_assessed": "the application gives an operating speed for region "
                                       "`regions[0]`, but no assessed trial covers it",
    "unread_look_alike": "files that look like trials are not read: `files`, the reason each is "
                         "not `details`",
    "few_repetitions": "region `regions[0]` has fewer than `needed` assessed repetitions at the "
                       "tested speeds `at_speeds` (`repetitions` each) at or below its "
                       "permissible speed `speed`",
    "recording_incomplete": "the recording of `files[0]` may miss a contact: its findings "
                            "`flags` (kinds recording_salvaged, recording_short)",
    "trial_not_assessed": "trials `files` could not be assessed (why each: `trial_reasons`, "
                          "null: a check could not be made)",
    "record_conflict": "the [trials] row of `files[0]` contradicts the file's record: "
                       "`flags[0]` (kind record_conflict, the reader's message its detail)",
    "implausible_measurement": "the measurement of `files[0]` is implausible: its flags "
                               "`flags`",
    "model_mismatch": "the free-motion residual of `count` of `of` trials (`trials`) is "
                      "flagged: the largest `value` of the impact peaks, above `threshold`",
    "force_model_ratio_off": "the measured-to-model force ratio `ratio` lies outside its "
                             "tolerance",
    "force_filter_lowers_peak": "the chosen force filter lowers the peaks of trials `files` by "
                                "more than the accepted fraction",
    "force_filter_cutoff_too_low": "the chosen force filter's cut-off is below what the "
                                   "impacts' duration needs in trials `files`",
    "force_filter_hides_exceedance": "the chosen force filter brings a recorded peak above the "
                                     "limit under it in trials `files`",
    "measurement_uncertainty_not_stated": "guarded acceptance without a stated U: `status` "
                                          "\"not stated\" or \"zero without reason\"",
    "duplicate_recording": "trials `files` are one recording: their force samples correlate "
                           "at `correlations` (control records byte-equal: `byte_equal`)",
    "shared_pressure_map": "one pressure map (`files`) is used by trials `trials` at the speeds "
                           "`at_speeds`",
}


@dataclass(frozen=True)
class Blocker(Serialisable):
    """One reason the campaign is not a plain PASS: its kind and what it names (files, body
    regions, speeds, counts, numbers). It holds no sentence: the report words each kind
    (``iso15066_report.report.blocker_words``), so a consumer of metrics.json that needs the
    text renders it with the package (``blocker_words(Blocker.from_dict(...))``); the fields
    a kind does not use keep their empty default.

    Attributes
    ----------
    kind : str
        A stable key, one of :data:`BLOCKER_KINDS` (``"rejected_input"``, ``"missing_trial"``,
        ``"pressure_not_assessed"``, ``"speed_not_determined"``, ``"no_operating_speed"``, ...):
        :func:`iso15066_report.assessment.verdicts.overall.overall_verdict` and the exit code
        depend on it.
    files : tuple of str
        The input files it names: the rejected file (``rejected_input``), the listed trial's
        file (``missing_trial``), the unread look-alikes (``unread_look_alike``), the trials not
        assessed (``trial_not_assessed``), the flagged trial (``recording_incomplete``,
        ``record_conflict``, ``implausible_measurement``), the trials of a force filter finding
        (``force_filter_...``), the trials that are one recording (``duplicate_recording``),
        the pressure map files (``shared_pressure_map``). All of them: the report shortens.
    details : tuple of str
        The findings it collects, each in the words of the check that made it: the reader's
        reason (``rejected_input``), per file of ``files`` the reason it is not read
        (``unread_look_alike``).
    flags : tuple of PlausibilityFlag
        The trial's plausibility flags it stands on, each a kind and its figures
        (:data:`~iso15066_report.assessment.record.measurement.FLAG_KINDS`):
        ``recording_incomplete`` (the recording findings), ``record_conflict`` (the one
        conflict), ``implausible_measurement`` (every other flag of the trial).
    regions : tuple of str
        The printed names of the body regions it concerns.
    trials : tuple of str
        ``model_mismatch``: the flagged trials' ids; ``shared_pressure_map``: the source
        files of the trials using the map.
    speed : SpeedBound or None
        The region's permissible speed: ``speed_not_determined`` (its status and reasons say
        why there is no number), ``few_repetitions`` (the speed the short repetitions stand
        under).
    speeds : tuple of SpeedBound
        ``no_operating_speed``: the permissible speed of each region of ``regions``.
    at_speeds : tuple of float
        Tested speeds in the campaign's speed unit (``Analysis.speed_axis``):
        ``few_repetitions``: those with too few assessed repetitions (``repetitions`` each);
        ``shared_pressure_map``: the speeds of the trials using one map.
    repetitions : tuple of int
        ``few_repetitions``: the assessed repetitions at each of ``at_speeds``.
    needed : int or None
        ``few_repetitions``: the repetitions each speed needs.
    count, of : int or None
        ``model_mismatch``: the trials whose free-motion residual is flagged, of the trials.
    value, threshold : float or None
        ``model_mismatch``: the largest free-motion HOSM estimate as a fraction of the impact
        peaks, and the fraction above which it is flagged.
    ratio : ForceModelRatio or None
        ``force_model_ratio_off``: the campaign's measured-to-model force ratio.
    status : str or None
        ``measurement_uncertainty_not_stated``: ``"not stated"`` or ``"zero without reason"``.
    correlations : tuple of float
        ``duplicate_recording``: the correlation of the force samples of each matching pair
        (distinct values), ``byte_equal`` beside each.
    byte_equal : tuple of bool
        ``duplicate_recording``: whether that pair's control records are byte-equal too.
    reason : VerdictReason or None
        ``operating_speed_not_confirmed``: the region's verdict reason.
    validation : ValidationResult or None
        ``validation_repetitions``: the region's validation (its reason and numbers).
    trial_reasons : tuple of (CheckReason or None)
        ``trial_not_assessed``: per file of ``files`` why its trial is not assessed (the
        trial's ``reason``; None: a check could not be made).
    """

    kind: str
    files: tuple[str, ...] = ()
    details: tuple[str, ...] = ()
    flags: tuple[PlausibilityFlag, ...] = ()
    regions: tuple[str, ...] = ()
    trials: tuple[str, ...] = ()
    speed: SpeedBound | None = None
    speeds: tuple[SpeedBound, ...] = ()
    at_speeds: tuple[float, ...] = ()
    repetitions: tuple[int, ...] = ()
    needed: int | None = None
    count: int | None = None
    of: int | None = None
    value: float | None = None
    threshold: float | None = None
    ratio: ForceModelRatio | None = None
    status: str | None = None
    correlations: tuple[float, ...] = ()
    byte_equal: tuple[bool, ...] = ()
    reason: VerdictReason | None = None
    validation: ValidationResult | None = None
    trial_reasons: tuple[CheckReason | None, ...] = ()
