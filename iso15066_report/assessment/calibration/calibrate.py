"""Calibrate the virtual twin to a campaign (``iso15066-report calibrate LOGDIR``).

What is fitted, to what:

- the pad's stiffness K and Hunt-Crossley damping lambda of every body region, and the rig's
  effective inertia (the plant's J_M and J_L times ``plant_inertia_scale``; the controller and
  the observers keep the campaign's J_hat); optionally (``fit_reaction``) the controller's
  effective reaction J_hat / J_d of Eq. 21;
- to the measured force time series of every trial's FIRST impact, each trial weighted alike
  (residual = (simulated - measured force) / measured peak, over the impact's window, divided by
  the square root of the window's samples), with :func:`scipy.optimize.least_squares` and a
  robust loss (``soft_l1``, scale 2 % of the peak: a bad trial cannot pull the fit far).

How a trial is re-simulated: the twin's scenario of the trial (region, commanded speed,
online observer) with the move starting at the trial's own recorded start angle and the pad
at the load angle where the recorded contact began; noise, the pad's scatter and the encoder's
counts off (a smooth objective). The simulated and the measured force are aligned at their
onsets (10 % of the first peak, interpolated), so the clock offset between device and
controller enters the fit only through the pad's position (the load angle at the recorded
touch): it is the reader's alignment, or (``fit_offsets``) fitted per trial within
:data:`OFFSET_RANGE` of it, which matters where the approach is short and the controller has
not settled at the pad (a 20 ms offset error moves the pad by 2 degrees at 4000 rpm).

Fixed, and why (identifiability): the friction of Eq. 6 (the contact force hardly depends on
it: the controller compensates it, and it is a few N m against the contact's tens), the
gearbox stiffness (its 160 Hz mode is above the device's resolved band), gravity and the
controller's reaction unless asked (it trades off against the inertia: both set the effective
mass the pad meets; fit it only with trials at several virtual inertias).

Held out: k-fold by trial (:func:`.tune.fold_of_trials`); each fold is fitted on the other
trials (started from the fit on all trials) and predicts its own trials' first-impact peaks;
the force-against-speed slope per region is compared on the pooled held-out predictions.
Confidence intervals: the grouped (delete-a-fold) jackknife of the fold fits, 95 % with
Student's t on k - 1 degrees of freedom; a Jacobian-based interval would treat the thousands
of correlated samples of a force trace as independent and come out far too narrow.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ...defaults import FOLDS
from ...io.recordings.trial import Trial
from ...core.observers.estimators import ObserverParams
from ...twin.calibrated import TwinCalibration
from .calibrate_fit import ImpactSimulator, ParameterLayout, fit_rig
from .calibrate_impact import RigParameters, first_impact


@dataclass(frozen=True)
class FittedValue:
    """One fitted parameter: value, 95 % interval (grouped jackknife over the folds) and unit."""

    name: str
    value: float
    low: float | None
    high: float | None
    unit: str


@dataclass(frozen=True)
class HeldOut:
    """One trial's first-impact peak predicted by the fold that held it out."""

    trial_id: str
    region: str
    speed_rpm: float
    measured_peak: float
    predicted_peak: float

    @property
    def error(self) -> float:
        """[-] (predicted - measured) / measured."""
        return (self.predicted_peak - self.measured_peak) / self.measured_peak


@dataclass(frozen=True)
class SlopeCheck:
    """A region's force-against-speed slope [N/rpm], measured and held-out predicted."""

    region: str
    measured: float
    predicted: float

    @property
    def error(self) -> float:
        return (self.predicted - self.measured) / self.measured


@dataclass(frozen=True)
class CalibrationResult:
    """Everything ``calibrate`` prints and writes (module notes)."""

    calibration: TwinCalibration
    values: tuple[FittedValue, ...]
    fixed: tuple[tuple[str, str], ...]
    held_out: tuple[HeldOut, ...]
    slopes: tuple[SlopeCheck, ...]
    traces: tuple[tuple[str, np.ndarray, np.ndarray, np.ndarray], ...]
    folds: int
    trials: tuple[str, ...]
    skipped: tuple[str, ...]
    runs: int
    seconds: float
    offsets: tuple[tuple[str, float], ...] = ()


#: What is not fitted, and why (module notes).
FIXED = (
    ("friction (Eq. 6)", "the controller compensates it; a few N m against the contact's tens: "
                         "the contact force does not identify it"),
    ("gearbox stiffness", "its mode (about 160 Hz) lies above what the force device resolves"),
)


def _jackknife(full: float, folds: Sequence[float]) -> tuple[float, float]:
    from scipy.stats import t as student

    k = len(folds)
    mean = float(np.mean(folds))
    half = student.ppf(0.975, k - 1) * math.sqrt((k - 1) / k * float(
        np.sum((np.asarray(folds) - mean) ** 2)))
    return full - half, full + half


def _slope(speeds: Sequence[float], peaks: Sequence[float]) -> float | None:
    if len(set(speeds)) < 2:
        return None
    return float(np.polyfit(np.asarray(speeds, float), np.asarray(peaks, float), 1)[0])


def calibrate_trials(trials: Sequence[Trial], observer: ObserverParams, *, folds: int = FOLDS,
                     fit_reaction: bool = False, fit_offsets: bool = False, seed: int = 0,
                     source: str = "", start: RigParameters | None = None) -> CalibrationResult:
    """Fit the rig to ``trials`` (module notes); ``observer``: the gains that ran online;
    ``fit_offsets``: also each trial's clock offset (within :data:`OFFSET_RANGE` of the
    reader's alignment)."""
    from ..tune.tune import fold_of_trials

    started = time.perf_counter()
    impacts, skipped = [], []
    for trial in trials:
        found = first_impact(trial)
        (impacts.append(found) if found is not None else skipped.append(trial.meta.trial_id))
    folds = min(folds, len(impacts))
    if folds < 2:
        raise ValueError(f"calibrate needs at least 2 trials with a contact, got {len(impacts)}")
    regions = tuple(sorted({i.region for i in impacts}))
    layout = ParameterLayout(regions, fit_reaction, fit_offsets=fit_offsets)
    from ...core.standard.iso import body_region

    if start is None:
        start = RigParameters(tuple((r, body_region(r).spring_constant) for r in regions),
                              tuple((r, 0.5) for r in regions), 1.0,
                              impacts[0].trial.controller.inertia_ratio if fit_reaction else None)
    simulate = ImpactSimulator(observer)
    rig, _ = fit_rig(impacts, start, layout, simulate)
    assignment = fold_of_trials([i.trial for i in impacts], folds, seed)
    fold_rigs, held = [], []
    for k in range(folds):
        train = [i for i, a in zip(impacts, assignment) if a != k]
        test = [i for i, a in zip(impacts, assignment) if a == k]
        if not train or not {i.region for i in test} <= {i.region for i in train}:
            raise ValueError(f"fold {k + 1}: a region's trials all lie in one fold; give each "
                             "region at least 2 trials")
        fitted, _ = fit_rig(train, rig, layout, simulate, max_nfev=15)
        fold_rigs.append(layout.vector(dataclasses.replace(fitted, offsets=())))
        unaligned = dataclasses.replace(fitted, offsets=())  # held out: the reader's offset
        for i in test:
            held.append(HeldOut(i.trial.meta.trial_id, i.region, i.trial.meta.speed_rpm,
                                i.peak, simulate(i, unaligned)[1]))
    full = layout.vector(dataclasses.replace(rig, offsets=()))
    values = []
    for j, name in enumerate(layout.names):
        log = name.startswith(("pad_stiffness", "plant_inertia", "reaction"))
        lo, hi = _jackknife(full[j], [v[j] for v in fold_rigs])
        if name.startswith("pad_stiffness"):
            reference = body_region(name.split(".", 1)[1]).spring_constant / 1e3
            show = (lambda v, ref=reference: ref * math.exp(v))  # [N/mm]
        else:
            show = math.exp if log else float
        unit = {"pad_stiffness": "N/mm", "pad_damping": "s/m"}.get(name.split(".")[0], "-")
        values.append(FittedValue(name, show(full[j]), show(lo), show(hi), unit))
    slopes = []
    for r in regions:
        mine = [h for h in held if h.region == r]
        measured = _slope([h.speed_rpm for h in mine], [h.measured_peak for h in mine])
        predicted = _slope([h.speed_rpm for h in mine], [h.predicted_peak for h in mine])
        if measured is not None and predicted is not None:
            slopes.append(SlopeCheck(r, measured, predicted))
    shown = sorted(impacts, key=lambda i: -i.peak)[:4]
    traces = tuple((i.trial.meta.trial_id, i.tau, i.force, simulate(i, rig)[0]) for i in shown)
    calibration = TwinCalibration(rig.stiffness, rig.damping, rig.inertia_scale, rig.reaction,
                                  source)
    return CalibrationResult(calibration, tuple(values), FIXED, tuple(held), tuple(slopes),
                             traces, folds, tuple(i.trial.meta.trial_id for i in impacts),
                             tuple(skipped), simulate.runs, time.perf_counter() - started,
                             rig.offsets)
