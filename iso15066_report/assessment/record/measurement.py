"""What a trial's measurement itself shows, beside its impacts: plausibility flags (the figure
that shows the measurement is not what it claims), the pressure map's figures [Pa, m^2, N] and
its heat map, and the rules a chosen force filter breaks (:class:`FilterFinding`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .serialisation import Serialisable


@dataclass(frozen=True)
class PlausibilityFlag(Serialisable):
    """One implausible-measurement finding on a trial, with the figure that shows it.

    Attributes
    ----------
    kind : str
        ``"saturated"``, ``"force_model_mismatch"``, ``"tare_offset"``, ``"weak_alignment"``,
        ``"speed_mismatch"``, ``"speed_not_measured"``, ``"device_too_slow"`` or
        ``"force_record_short"``.
    message : str
        One sentence naming the figure, the tolerance and what to check.
    value, limit : float or None
        The figure and the tolerance it was held against (units in ``message``).
    """

    kind: str
    message: str
    value: float | None
    limit: float | None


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


@dataclass(frozen=True)
class FilterFinding(Serialisable):
    """A rule a chosen force filter breaks on one impact (:mod:`iso15066_report.assessment.impacts.force_filter`).

    Attributes
    ----------
    kind : str
        ``"force_filter_lowers_peak"``, ``"force_filter_cutoff_too_low"`` or
        ``"force_filter_hides_exceedance"`` (the blocker kind).
    message : str
        One sentence naming the impact, the figures and the rule.
    """

    kind: str
    message: str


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
