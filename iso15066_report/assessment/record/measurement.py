"""What a trial's measurement itself shows, beside its impacts: plausibility flags (the figure
that shows the measurement is not what it claims), the pressure map's figures [Pa, m^2, N] and
its heat map, and the rules a chosen force filter breaks (:class:`FilterFinding`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .serialisation import Serialisable


#: Each plausibility flag kind, what it means and the fields of :class:`PlausibilityFlag` it
#: uses (published in metrics.schema.json and docs/metrics-json.md; the sentence of each is in
#: :mod:`iso15066_report.report.finding_words`). Times are the control clock's unless named.
FLAG_KINDS: dict[str, str] = {
    "record_conflict": "the campaign.toml [trials] row contradicts the file's own record: the "
                       "reader's message `detail` names both values",
    "actuator_mismatch": "the file's record names another actuator, or other actuator "
                         "parameters, than the trial is analysed with: the reader's message "
                         "`detail`",
    "saturated": "`value` consecutive samples (accepted: fewer than `limit`) at the record's "
                 "maximum `force` [N] from `time` [s, device clock]: a flat top, clipped",
    "weak_alignment": "the force and the model contact torque correlate at only `value`, "
                      "below `limit`: the force file may be another trial's",
    "force_record_short": "the force record starts late (`at_start`) or ends early by `value` "
                          "[s] against the control record, more than `limit` [s]: only the "
                          "quasi-static checks are not assessed",
    "device_too_slow": "`value` device samples from onset to peak (`limit` needed) of the "
                       "impact at `time` [s, device clock]: a rise of `duration` [s] at "
                       "`rate` [Hz]",
    "tare_offset": "the force before contact is `value` [N], more than `limit` [N] from zero "
                   "(the impact's peak `force` [N]); `at_start`: the record starts above the "
                   "impact threshold `limit` [N], its first samples' median `value` [N]",
    "force_model_mismatch": "measured force x lever arm is `value` times the model contact "
                            "torque (Eq. 16) over the impact at `time` [s], accepted 1/`limit` "
                            "to `limit`",
    "speed_not_measured": "the speed at the impact at `time` [s] cannot be measured (too few "
                          "control samples before it; `limit` the accepted deviation)",
    "speed_mismatch": "the encoder speed before contact `value` and the commanded speed "
                      "`limit` (rpm, or the campaign's speed unit) are more than the accepted "
                      "fraction apart",
    "pressure_map_mismatch": "the pressure map's force `value` [N] is below `limit` [N], the "
                             "accepted fraction of the trial's peak force `force` [N]: only the "
                             "pressure checks are not assessed",
    "recording_salvaged": "the file is truncated and only its intact part was read",
    "recording_short": "the recording ends `value` [s] after the first contact's onset at "
                       "`time` [s], less than `limit` [s]",
}


@dataclass(frozen=True)
class PlausibilityFlag(Serialisable):
    """One implausible-measurement finding on a trial: its kind and the figures that show it
    (no sentence: the report words each kind, :mod:`iso15066_report.report.finding_words`).

    Attributes
    ----------
    kind : str
        One of :data:`FLAG_KINDS` (``"saturated"``, ``"force_model_mismatch"``,
        ``"tare_offset"``, ``"weak_alignment"``, ``"speed_mismatch"``, ``"speed_not_measured"``,
        ``"device_too_slow"``, ``"force_record_short"``, ``"pressure_map_mismatch"``,
        ``"actuator_mismatch"``, ``"record_conflict"``, ``"recording_salvaged"``,
        ``"recording_short"``), which also gives the fields each kind uses.
    value, limit : float or None
        The figure and the tolerance it was held against, in the kind's units
        (:data:`FLAG_KINDS`).
    time : float or None
        [s] when: the impact's onset (``device_too_slow`` on the device clock,
        ``force_model_mismatch``, ``speed_not_measured`` and ``recording_short`` on the control
        clock), the flat top's first sample (``saturated``, device clock).
    force : float or None
        [N] ``saturated``: the record's maximum; ``tare_offset``: the impact's peak;
        ``pressure_map_mismatch``: the trial's peak force.
    duration : float or None
        [s] ``device_too_slow``: the rise from onset to peak.
    rate : float or None
        [Hz] ``device_too_slow``: the force device's sampling rate.
    at_start : bool
        ``tare_offset``: the record starts above the impact threshold (no contact-free part);
        ``force_record_short``: the force record starts late (else it ends early).
    detail : str
        ``record_conflict``, ``actuator_mismatch``: the reader's message about the file
        (an io message naming what differs, kept as the reader wrote it); empty otherwise.
    """

    kind: str
    value: float | None
    limit: float | None
    time: float | None = None
    force: float | None = None
    duration: float | None = None
    rate: float | None = None
    at_start: bool = False
    detail: str = ""


@dataclass(frozen=True)
class PressureMapResult(Serialisable):
    """The figures of one pressure map (a CSV matrix of N/cm^2, :mod:`iso15066_report.io.recordings.pressure_map`).

    Attributes
    ----------
    file : str
        The map's file, relative to the campaign folder.
    sha256 : str
        Its SHA-256 (hex).
    cell_size : float
        [m] side of one square cell.
    shape : tuple of int
        (rows, columns).
    raw_peak : float
        [Pa] highest single cell.
    smoothed_peak : float
        [Pa] highest mean over a square window of about 1 cm^2 (``smoothing_area``).
    smoothing_area : float
        [m^2] area of that window (a whole number of cells per side).
    mean_pressure : float
        [Pa] mean over the contact area (cells above zero).
    contact_area : float
        [m^2] cells above zero times the cell area.
    force : float
        [N] sum of pressure x cell area (compare the device's peak force).
    """

    file: str
    sha256: str
    cell_size: float
    shape: tuple[int, ...]
    raw_peak: float
    smoothed_peak: float
    smoothing_area: float
    mean_pressure: float
    contact_area: float
    force: float


@dataclass(frozen=True)
class PressureHeatMap(Serialisable):
    """The map a region page draws (the region's trial with the highest smoothed peak).

    Attributes
    ----------
    trial_id : str
    cell_size : float
        [m] side of one cell of ``values`` (the map's own, times ``decimation``).
    values : tuple of tuple of float
        [N/cm^2] rows of the map (block maxima when decimated, so the peak stays visible).
    decimation : int
        Cells of the map per cell of ``values`` along each side.
    """

    trial_id: str
    cell_size: float
    values: tuple[tuple[float, ...], ...]
    decimation: int = 1


#: Each force filter finding kind (the blocker kind it raises), what it means and the fields
#: of :class:`FilterFinding` it uses (the sentence of each is in
#: :mod:`iso15066_report.report.finding_words`).
FILTER_FINDING_KINDS: dict[str, str] = {
    "force_filter_hides_exceedance": "the recorded peak `raw_peak` [N] exceeds the `limit` [N], "
                                     "the filtered peak `filtered_peak` [N] does not",
    "force_filter_lowers_peak": "the filter lowers the peak from `raw_peak` to `filtered_peak` "
                                "[N], by more than the accepted fraction",
    "force_filter_cutoff_too_low": "the impact's half-width `half_width` [s] needs a cut-off "
                                   "of at least `needed_cutoff` [Hz]: the chosen `cutoff` [Hz] "
                                   "is below it, or (`nyquist` given) no low-pass keeps the "
                                   "peak below the device's Nyquist frequency `nyquist` [Hz]",
}


@dataclass(frozen=True)
class FilterFinding(Serialisable):
    """A rule a chosen force filter breaks on one impact (:mod:`iso15066_report.assessment.impacts.force_filter`):
    its kind and figures (no sentence: the report words it,
    :mod:`iso15066_report.report.finding_words`).

    Attributes
    ----------
    kind : str
        One of :data:`FILTER_FINDING_KINDS`: ``"force_filter_lowers_peak"``,
        ``"force_filter_cutoff_too_low"`` or ``"force_filter_hides_exceedance"`` (the
        blocker kind).
    impact : int
        The impact's index (``ImpactResult.index``).
    time : float
        [s] the impact's onset on the device clock.
    raw_peak, filtered_peak : float
        [N] its peak in the samples as recorded and after the filter.
    limit : float or None
        [N] the force limit the impact is judged against (``force_filter_hides_exceedance``).
    half_width : float
        [s] the recorded contact's full width at half maximum.
    needed_cutoff : float or None
        [Hz] the lowest cut-off that keeps a half-sine of that width within 0.7 %
        (``HALF_WIDTH_CYCLES / half_width``; None for a zero width: no cut-off would).
    cutoff : float
        [Hz] the chosen cut-off.
    nyquist : float or None
        [Hz] ``force_filter_cutoff_too_low``: the device's Nyquist frequency when
        ``needed_cutoff`` is not below it (then no low-pass can keep the peak at that sampling
        rate); None otherwise.
    """

    kind: str
    impact: int
    time: float
    raw_peak: float
    filtered_peak: float
    limit: float | None
    half_width: float
    needed_cutoff: float | None
    cutoff: float
    nyquist: float | None = None


@dataclass(frozen=True)
class ForceModelRatio(Serialisable):
    """The campaign's measured-to-model force ratio
    (:mod:`iso15066_report.assessment.impacts.model_ratio`).

    Attributes
    ----------
    n : int
        Trials with a ratio (an impact and a model torque).
    mean, std, minimum, maximum : float
        [-] mean, sample standard deviation (0 for one trial) and range of the trials'
        ``TrialResult.model_force_ratio``.
    tolerance : float
        [-] the mean may differ from 1 by at most this much (``[analysis]
        force_model_tolerance``).
    within : bool
        ``|mean - 1| <= tolerance``; False keeps the campaign from a PASS.
    """

    n: int
    mean: float
    std: float
    minimum: float
    maximum: float
    tolerance: float
    within: bool
