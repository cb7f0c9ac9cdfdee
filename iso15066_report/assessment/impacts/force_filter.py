"""The measured force's optional zero-phase low-pass (``campaign.toml [analysis] force_filter``).

By default (``force_filter = "none"``) the device's samples are used as recorded: the highest
sample of an impact is its peak, the most conservative reading. A lab may choose a Butterworth
low-pass of order N (1 to 8) and cut-off f_c [Hz], applied forward and backward
(``scipy.signal.sosfiltfilt``): zero phase, so the peak stays at its time and the clock
alignment, the 0.5 s quasi-static rule and the observers' lags are unchanged; the magnitude is
``|H(f)|^2 = 1 / (1 + (f / f_c)^(2N))`` (-6 dB at f_c, twice the order's roll-off). Order 2
applied forward and backward is the structure of the channel frequency class (CFC) filters of
SAE J211/1 and ISO 6487 for impact tests (a 2-pole Butterworth passed forward and backward: a
4-pole phaseless filter); the package's default order when a Butterworth is chosen.

The filtered force replaces the measured one for everything that follows: impact segmentation,
peaks, the quasi-static force, the force-speed fit and the observers' comparison (one measured
force throughout; with zero phase the observers' lag figures keep their meaning). The raw peak
of every impact is kept and printed beside the filtered one.

A low-pass lowers a transient peak, which is the non-conservative side of a PASS. So a chosen
filter is checked on every impact a trial's verdict and fit stand on (:func:`trial_findings`:
the first impact, which is fitted, and the highest, which sets the transient check; the other
impacts are lower and judged against the same limit), and a finding keeps the campaign from a
PASS (blocker kinds :data:`LOWERS_PEAK`, :data:`CUTOFF_TOO_LOW` and :data:`HIDES_EXCEEDANCE`):

- **cut-off against the impact's duration**: a half-sine contact of full width at half maximum
  w keeps its peak within 0.7 % through a zero-phase Butterworth of any order 1 to 8 when
  ``f_c >= HALF_WIDTH_CYCLES / w`` (4 / w; order 1 is the binding one, orders 2 to 8 lose
  under 0.03 %; computed, tests/assessment/test_force_filter.py). A lower cut-off cuts the contact's own
  peak. When 4 / w is not below the device's Nyquist frequency (w spans 8 samples or fewer),
  no admissible low-pass exists for that impact on that device;
- **the peak reduction itself**: a filter lowering any impact's peak by more than
  :data:`MAX_PEAK_REDUCTION` (2 %) removed more than noise. The cut-off rule leaves the contact's
  own peak within 0.7 %; removing white device noise lowers a peak by about its largest
  excursion, a few standard deviations (0.3 N in the virtual twin's device: about 1 N, under
  2 % of any peak near a limit, the lowest of which is 65 N); a larger reduction is the filter
  cutting a spike or ringing that the measured peak is made of, and the standard's limits are
  about the peak load.

- **the limit itself**: a verdict-setting impact whose recorded peak exceeds the limit it is
  judged against while its filtered peak does not (:data:`HIDES_EXCEEDANCE`). Within the 2 %
  the filter may well have removed only noise, but the measured samples exceed the limit, and
  which of the two the contact did is the question the test exists to answer: the campaign
  cannot PASS on the filter's word (conservative; under guarded acceptance the device's
  uncertainty usually makes such a trial "not proven" anyway, under simple acceptance it
  would PASS).

A cut-off at or above the Nyquist frequency of a trial's force device (half its sampling rate)
does not describe a low-pass at all: the trial is rejected with a one-line error naming
campaign.toml (:func:`check_cutoff`).

What ISO/PAS 5672:2023 (the measuring method for ISO/TS 15066 contact tests) says about
filtering the measured force could not be read for this package (the text is not public); the
report says so rather than cite it.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..record import Blocker, FilterFinding, TrialResult
from ...errors import CampaignConfigError

#: ``force_filter`` values: the device's samples as recorded, or a Butterworth low-pass.
NONE, BUTTERWORTH = "none", "butterworth"
#: Orders a chosen Butterworth may have (higher ones ring and add nothing for a contact).
MIN_ORDER, MAX_ORDER = 1, 8
#: [-] largest fraction a chosen filter may lower an impact's peak by without a finding.
MAX_PEAK_REDUCTION = 0.02
#: [-] f_c w at or above which a half-sine keeps its peak within 0.7 % (orders 1 to 8).
HALF_WIDTH_CYCLES = 4.0

#: Blocker kinds of a chosen filter that lowers a peak too much / has a cut-off too low.
LOWERS_PEAK = "force_filter_lowers_peak"
CUTOFF_TOO_LOW = "force_filter_cutoff_too_low"
#: Blocker kind of a chosen filter that brings a recorded peak above the limit under it.
HIDES_EXCEEDANCE = "force_filter_hides_exceedance"


def describe(kind: str, order: int | None, cutoff: float | None) -> str:
    """The filter in the report's words.

    >>> describe("none", None, None)
    "none: the device's samples as recorded (no low-pass)"
    >>> describe("butterworth", 2, 300.0)
    'Butterworth low-pass, order 2, cut-off 300 Hz, zero phase (forward and backward, scipy.signal.sosfiltfilt: effective order 4, -6 dB at 300 Hz)'
    """
    if kind == NONE:
        return "none: the device's samples as recorded (no low-pass)"
    return (f"Butterworth low-pass, order {order}, cut-off {cutoff:g} Hz, zero phase (forward "
            f"and backward, scipy.signal.sosfiltfilt: effective order {2 * (order or 0)}, "
            f"-6 dB at {cutoff:g} Hz)")


def check_cutoff(cutoff: float, sample_rate: float, source_file: str) -> None:
    """Raise :class:`CampaignConfigError` when ``cutoff`` [Hz] is not below the Nyquist
    frequency of a force device sampled at ``sample_rate`` [Hz] (a one-line message naming
    campaign.toml and the trial file)."""
    nyquist = 0.5 * sample_rate
    if not cutoff < nyquist:
        raise CampaignConfigError(
            f"campaign.toml: [analysis] force_filter_cutoff_hz = {cutoff:g} Hz is not below "
            f"the Nyquist frequency {nyquist:g} Hz of the force device of {source_file} "
            f"(sampled at {sample_rate:g} Hz): choose a cut-off below {nyquist:g} Hz")


def lowpass(force: np.ndarray, sample_rate: float, order: int, cutoff: float) -> np.ndarray:
    """[N] ``force`` through a zero-phase Butterworth low-pass (order ``order``, cut-off
    ``cutoff`` [Hz], samples at ``sample_rate`` [Hz]): ``scipy.signal.sosfiltfilt``.

    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> f = np.where((t > 0.4) & (t < 0.5), 100 * np.sin(np.pi * (t - 0.4) / 0.1), 0.0)
    >>> y = lowpass(f, 1000.0, 2, 100.0)
    >>> round(float(y.max()), 2), int(np.argmax(y)) == int(np.argmax(f))
    (100.0, True)
    """
    from scipy.signal import butter, sosfiltfilt

    x = np.asarray(force, dtype=np.float64)
    sos = butter(order, cutoff, btype="low", fs=sample_rate, output="sos")
    # Odd extension at both ends (the default), shortened for a record shorter than it.
    pad = min(3 * (2 * len(sos) + 1), max(x.size - 1, 0))
    return np.asarray(sosfiltfilt(sos, x, padlen=pad), dtype=np.float64)


def half_width(force: np.ndarray, sample_rate: float, onset: int, end: int) -> float:
    """[s] full width at half maximum of the impact ``force[onset : end + 1]``: first to last
    sample at or above half its peak, plus one sample period (a half-sine of duration T gives
    2 T / 3).

    >>> t = np.arange(0.0, 1.0, 1e-4)
    >>> f = np.where((t > 0.2) & (t < 0.5), np.sin(np.pi * (t - 0.2) / 0.3), 0.0)
    >>> round(half_width(f, 1e4, 2001, 4999), 4)
    0.2
    """
    span = np.asarray(force[onset : end + 1], dtype=np.float64)
    if span.size == 0:
        return 0.0
    above = np.flatnonzero(span >= 0.5 * float(span.max()))
    return float(above[-1] - above[0] + 1) / sample_rate


def recorded_half_width(force: np.ndarray, sample_rate: float, onset: int, end: int,
                        recorded: Sequence[tuple[int, int]]) -> float:
    """[s] the narrowest :func:`half_width` of the recorded contacts ``recorded`` ((onset,
    end) indices of the impacts found in the device's own samples ``force``) that overlap the
    filtered impact ``onset`` .. ``end``; the filtered impact's span when none overlaps.

    A low-pass widens a contact and can merge two recorded contacts into one filtered impact:
    the half-width over that span is the two contacts' together, so a cut-off far too low for
    either would meet ``HALF_WIDTH_CYCLES / w``. The cut-off rule is about the recorded
    contact's own peak, so it takes the narrowest one.

    >>> t = np.arange(0.0, 1.0, 1e-3)
    >>> f = np.where((t > 0.2) & (t < 0.3), 1.0, 0.0) + np.where((t > 0.5) & (t < 0.54), 1.0, 0.0)
    >>> round(half_width(f, 1e3, 200, 540), 3), round(recorded_half_width(f, 1e3, 200, 540,
    ...     [(201, 299), (501, 539)]), 3)
    (0.339, 0.039)
    """
    widths = [half_width(force, sample_rate, a, b) for a, b in recorded
              if a <= end and b >= onset]
    return min(widths) if widths else half_width(force, sample_rate, onset, end)


def impact_findings(raw_peak: float, filtered_peak: float, width: float, cutoff: float,
                    sample_rate: float, impact: int, time: float, limit: float | None = None
                    ) -> tuple[FilterFinding, ...]:
    """A :class:`FilterFinding` (blocker kind, figures) for each rule a chosen filter breaks
    on impact number ``impact`` (onset ``time`` [s] on the device clock; see the module
    docstring; ``limit`` [N]: the force limit the impact is judged against, None: not
    checked); empty when it breaks none.

    >>> impact_findings(200.0, 199.0, 0.02, 300.0, 2000.0, 0, 1.0, 220.0)
    ()
    >>> [f.kind for f in impact_findings(200.0, 180.0, 0.02, 100.0, 2000.0, 0, 1.0)]
    ['force_filter_lowers_peak', 'force_filter_cutoff_too_low']
    >>> [f.kind for f in impact_findings(221.0, 219.0, 0.02, 300.0, 2000.0, 0, 1.0, 220.0)]
    ['force_filter_hides_exceedance']
    """
    needed = HALF_WIDTH_CYCLES / width if width > 0 else float("inf")
    nyquist = 0.5 * sample_rate

    def finding(kind: str, beyond_nyquist: bool = False) -> FilterFinding:
        return FilterFinding(kind, impact, time, raw_peak, filtered_peak, limit, width,
                             needed if width > 0 else None, cutoff,
                             nyquist if beyond_nyquist else None)

    findings: list[FilterFinding] = []
    if limit is not None and raw_peak > limit >= filtered_peak:
        findings.append(finding(HIDES_EXCEEDANCE))
    reduction = (raw_peak - filtered_peak) / raw_peak if raw_peak > 0 else 0.0
    if reduction > MAX_PEAK_REDUCTION:
        findings.append(finding(LOWERS_PEAK))
    if needed >= nyquist:
        findings.append(finding(CUTOFF_TOO_LOW, beyond_nyquist=True))
    elif cutoff < needed:
        findings.append(finding(CUTOFF_TOO_LOW))
    return tuple(findings)


def verdict_impacts(peaks: list[tuple[float, float]] | tuple[tuple[float, float], ...]
                    ) -> tuple[int, ...]:
    """Indices of the impacts a trial's verdict and fit stand on, from (raw, filtered) peaks:
    the first (the fitted one, at the commanded speed) and the highest, raw or filtered (it
    sets the trial's transient check and margin). Every other impact is lower and judged
    against the same limit, so its filtered peak cannot change a verdict.

    >>> verdict_impacts([(200.0, 198.0), (48.0, 47.0), (230.0, 226.0)])
    (0, 2)
    """
    if not peaks:
        return ()
    raw = max(range(len(peaks)), key=lambda k: peaks[k][0])
    filtered = max(range(len(peaks)), key=lambda k: peaks[k][1])
    return tuple(sorted({0, raw, filtered}))


def trial_findings(peaks: list[tuple[float, float]], widths: list[float],
                   impacts: list[tuple[int, float]], cutoff: float, sample_rate: float,
                   limit: float | None = None) -> tuple[FilterFinding, ...]:
    """:func:`impact_findings` over the impacts of :func:`verdict_impacts` (``peaks``: (raw,
    filtered) [N], ``widths``: half-widths [s], ``impacts``: each impact's index and onset [s]
    on the device clock, ``limit``: [N] the transient limit the peaks are judged against)."""
    return tuple(f for k in verdict_impacts(peaks)
                 for f in impact_findings(peaks[k][0], peaks[k][1], widths[k], cutoff,
                                          sample_rate, impacts[k][0], impacts[k][1], limit))


def filter_blockers(trials: list[TrialResult] | tuple[TrialResult, ...]) -> tuple[Blocker, ...]:
    """One blocker per kind of finding over the campaign's trials (INCOMPLETE, exit 4): the
    verdicts stand on filtered peaks the chosen filter may have lowered."""
    out = []
    for kind in (LOWERS_PEAK, CUTOFF_TOO_LOW, HIDES_EXCEEDANCE):
        files = tuple(t.source_file for t in trials
                      if any(f.kind == kind for f in t.force_filter_findings))
        if files:
            out.append(Blocker(kind, files=files))
    return tuple(out)
