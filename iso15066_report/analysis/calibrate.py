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

from ..logs.trial import Trial
from ..observers.estimators import ObserverParams
from ..twin.calibrated import TwinCalibration
from ..twin.trial import TwinScenario, simulate_trial

#: Onset: the first time the force exceeds this fraction of the first impact's peak.
ONSET_FRACTION = 0.10
#: [s] the fitted window starts this long before the onset and ends at most this long after.
WINDOW_BEFORE, WINDOW_AFTER = 0.02, 0.40
#: Finite-difference step of the Jacobian: 2 % in K and the inertia, 0.02 s/m, 2 ms. The
#: objective is smooth on that scale but not below it: the online HOSM's sign function and
#: the 1 kHz controller make it ripple by about 1e-3 (a step of 1e-4 gets the slope's sign
#: wrong).
DIFF_STEP = 0.02
#: soft_l1 scale of the relative residual.
LOSS_SCALE = 0.02
#: [s] each trial's clock offset is fitted within this of the reader's alignment.
OFFSET_RANGE = 0.04
#: [s] a clock offset enters x in this unit (the Jacobian's step is then 2 ms).
OFFSET_UNIT = 0.1
#: Bounds of the fitted values: K [N/m], lambda [s/m], inertia scale, reaction.
BOUNDS = {"stiffness": (500.0, 1.0e6), "damping": (0.0, 20.0), "inertia": (0.3, 3.0),
          "reaction": (0.8, 6.0)}


@dataclass(frozen=True)
class FirstImpact:
    """What the fit needs of one trial (everything on the control clock).

    Attributes
    ----------
    trial : Trial
    tau : ndarray
        [s] times of the window relative to the measured onset.
    force : ndarray
        [N] measured force at those times.
    peak : float
        [N] measured peak of the first impact.
    start_angle_deg : float
        The recorded start of the move.
    touch : float
        [s] the contact's first sample above the noise floor, on the control clock with the
        reader's clock offset.
    """

    trial: Trial
    tau: np.ndarray
    force: np.ndarray
    peak: float
    start_angle_deg: float
    touch: float

    def pad_angle_deg(self, offset_change: float = 0.0) -> float:
        """[deg] the load angle at the touch, the clock offset changed by ``offset_change``
        [s] (the pad's position follows the clock: an offset 20 ms off moves it by the link's
        travel in 20 ms)."""
        i = self.trial.actuator.gear_ratio
        return math.degrees(float(np.interp(self.touch + offset_change, self.trial.t,
                                            self.trial.motor_position)) / i)

    @property
    def region(self) -> str:
        return self.trial.meta.body_region


def _first_contact(t: np.ndarray, force: np.ndarray, floor: float) -> tuple[float, float, int] | None:
    """(onset time, peak, index of the peak) of the first contact of ``force`` above ``floor``:
    from the first sample above it to the first sample back at or under it."""
    above = np.flatnonzero(force > floor)
    if above.size == 0:
        return None
    start = int(above[0])
    below = np.flatnonzero(force[start:] <= floor)
    stop = start + (int(below[0]) if below.size else force.size - start)
    k = start + int(np.argmax(force[start:stop]))
    peak = float(force[k])
    level = ONSET_FRACTION * peak
    j = start + int(np.flatnonzero(force[start:k + 1] >= level)[0])
    if j == 0:
        return float(t[0]), peak, k
    f0, f1 = force[j - 1], force[j]
    onset = t[j - 1] + (level - f0) / (f1 - f0) * (t[j] - t[j - 1]) if f1 > f0 else t[j]
    return float(onset), peak, k


def first_impact(trial: Trial) -> FirstImpact | None:
    """The fit's view of a trial; None without a contact."""
    from .metrics import device_noise_std

    t = trial.t
    force = np.asarray(trial.force_on_control_clock, dtype=np.float64)
    floor = max(5.0 * device_noise_std(trial.force), 0.02 * float(np.max(force)))
    found = _first_contact(t, force, floor)
    if found is None:
        return None
    onset, peak, k = found
    # the window: from just before the onset to the first contact's end (+ 20 ms), capped
    below = np.flatnonzero(force[k:] <= floor)
    end = t[k + int(below[0])] if below.size else t[-1]
    keep = (t >= onset - WINDOW_BEFORE) & (t <= min(end + 0.02, onset + WINDOW_AFTER))
    i = trial.actuator.gear_ratio
    touch = float(t[int(np.flatnonzero(force > floor)[0])])
    return FirstImpact(trial, t[keep] - onset, force[keep], peak,
                       math.degrees(float(trial.motor_position[0]) / i), touch)


@dataclass(frozen=True)
class RigParameters:
    """One candidate of the fitted rig (per region K [N/m] and lambda [s/m], inertia scale,
    the controller's reaction J_hat / J_d or None for the campaign's)."""

    stiffness: tuple[tuple[str, float], ...]
    damping: tuple[tuple[str, float], ...]
    inertia_scale: float = 1.0
    reaction: float | None = None
    #: (trial id, [s]) change of each trial's clock offset from the reader's alignment
    offsets: tuple[tuple[str, float], ...] = ()


def simulate_impact(impact: FirstImpact, rig: RigParameters,
                    observer: ObserverParams) -> tuple[np.ndarray, float]:
    """(simulated force at the measured window's times [N], simulated first peak [N]);
    ``observer`` holds the gains that ran online (the campaign's)."""
    trial = impact.trial
    meta = trial.meta
    region = meta.body_region
    scenario = TwinScenario(
        region, meta.speed_rpm, 1, meta.online_observer or "hosm", seed=0,
        start_angle_deg=impact.start_angle_deg,
        pad_angle_deg=impact.pad_angle_deg(dict(rig.offsets).get(meta.trial_id, 0.0)),
        rest_before_move=0.05, record_after_contact=WINDOW_AFTER + 0.05,
        max_record_after_contact=WINDOW_AFTER + 0.05, pad_stiffness=dict(rig.stiffness)[region],
        pad_damping=dict(rig.damping)[region], pad_stiffness_scatter=0.0,
        plant_inertia_scale=rig.inertia_scale, current_noise=0.0, force_noise=0.0,
        encoder_counts_per_rev=0, clock_offset=0.0, force_decimals=6)
    controller = trial.controller
    if rig.reaction is not None:
        controller = dataclasses.replace(controller, inertia_ratio=rig.reaction)
    sim = simulate_trial(scenario, trial.actuator, controller, observer)
    assert sim.truth is not None
    force = sim.truth.contact_torque / trial.actuator.lever_arm
    found = _first_contact(sim.t, force, 1e-6 * max(float(force.max()), 1e-9))
    if found is None:
        return np.zeros_like(impact.tau), 0.0
    onset, peak, _ = found
    return np.interp(onset + impact.tau, sim.t, force, left=0.0, right=0.0), peak


# --------------------------------------------------------------------------- the fit


def _reference(region: str) -> float:
    """[N/m] the region's spring of Table A.3 (K is fitted as log(K / this))."""
    from ..standard.iso import body_region

    return body_region(region).spring_constant


@dataclass(frozen=True)
class _Layout:
    """How the parameter vector x maps to a :class:`RigParameters`: every entry of order 1
    around 0 at the nominal rig (K as log(K / Table A.3's), the inertia scale as its log, the
    damping in s/m, the clock offsets in 0.1 s), so one finite-difference step suits them all."""

    regions: tuple[str, ...]
    fit_reaction: bool
    trials: tuple[str, ...] = ()
    fit_offsets: bool = False

    @property
    def shared(self) -> int:
        """Entries of x before the per-trial clock offsets."""
        return 2 * len(self.regions) + 1 + int(self.fit_reaction)

    @property
    def names(self) -> tuple[str, ...]:
        return (*(f"pad_stiffness.{r}" for r in self.regions),
                *(f"pad_damping.{r}" for r in self.regions), "plant_inertia_scale",
                *(("reaction",) if self.fit_reaction else ()))

    def rig(self, x: np.ndarray) -> RigParameters:
        n = len(self.regions)
        return RigParameters(
            tuple((r, _reference(r) * float(np.exp(x[k]))) for k, r in enumerate(self.regions)),
            tuple((r, float(x[n + k])) for k, r in enumerate(self.regions)),
            float(np.exp(x[2 * n])), float(np.exp(x[2 * n + 1])) if self.fit_reaction else None,
            tuple((name, OFFSET_UNIT * float(x[self.shared + j]))
                  for j, name in enumerate(self.trials)))

    def vector(self, rig: RigParameters) -> np.ndarray:
        k, d, o = dict(rig.stiffness), dict(rig.damping), dict(rig.offsets)
        x = [*(math.log(k[r] / _reference(r)) for r in self.regions), *(d[r] for r in self.regions),
             math.log(rig.inertia_scale)]
        if self.fit_reaction:
            x.append(math.log(rig.reaction or 2.0))
        x += [o.get(name, 0.0) / OFFSET_UNIT for name in self.trials]
        return np.array(x)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        lo = [math.log(BOUNDS["stiffness"][0] / _reference(r)) for r in self.regions] + [
            BOUNDS["damping"][0]] * len(self.regions) + [math.log(BOUNDS["inertia"][0])]
        hi = [math.log(BOUNDS["stiffness"][1] / _reference(r)) for r in self.regions] + [
            BOUNDS["damping"][1]] * len(self.regions) + [math.log(BOUNDS["inertia"][1])]
        if self.fit_reaction:
            lo.append(math.log(BOUNDS["reaction"][0]))
            hi.append(math.log(BOUNDS["reaction"][1]))
        lo += [-OFFSET_RANGE / OFFSET_UNIT] * len(self.trials)
        hi += [OFFSET_RANGE / OFFSET_UNIT] * len(self.trials)
        return np.array(lo), np.array(hi)


class _Simulator:
    """Simulates impacts, each (trial, the parameters it depends on) once (the finite
    differences of one region's parameters re-run only that region's trials)."""

    def __init__(self, observer: ObserverParams) -> None:
        self.observer = observer
        self.cache: dict[tuple, tuple[np.ndarray, float]] = {}
        self.runs = 0

    def __call__(self, impact: FirstImpact, rig: RigParameters) -> tuple[np.ndarray, float]:
        r = impact.region
        key = (id(impact), dict(rig.stiffness)[r], dict(rig.damping)[r], rig.inertia_scale,
               rig.reaction, dict(rig.offsets).get(impact.trial.meta.trial_id, 0.0))
        if key not in self.cache:
            self.runs += 1
            self.cache[key] = simulate_impact(impact, rig, self.observer)
        return self.cache[key]


def _residuals(x: np.ndarray, layout: _Layout, impacts: Sequence[FirstImpact],
               simulate: _Simulator) -> np.ndarray:
    rig = layout.rig(x)
    parts = []
    for impact in impacts:
        force, _ = simulate(impact, rig)
        parts.append((force - impact.force) / impact.peak / math.sqrt(impact.force.size))
    return np.concatenate(parts)


def fit_rig(impacts: Sequence[FirstImpact], start: RigParameters, layout: _Layout,
            simulate: _Simulator, max_nfev: int = 30) -> tuple[RigParameters, float]:
    """Least squares (soft_l1) from ``start``; (fitted rig, robust cost)."""
    from scipy.optimize import least_squares  # lazy: start-up time

    if layout.fit_offsets:
        layout = dataclasses.replace(layout, trials=tuple(i.trial.meta.trial_id for i in impacts))
    lo, hi = layout.bounds()
    x0 = np.clip(layout.vector(start), lo + 1e-9, hi - 1e-9)
    found = least_squares(_residuals, x0, bounds=(lo, hi), loss="soft_l1",
                          f_scale=LOSS_SCALE, diff_step=DIFF_STEP, x_scale=1.0,
                          max_nfev=max_nfev, args=(layout, impacts, simulate))
    return layout.rig(found.x), float(found.cost)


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


def calibrate_trials(trials: Sequence[Trial], observer: ObserverParams, *, folds: int = 5,
                     fit_reaction: bool = False, fit_offsets: bool = False, seed: int = 0,
                     source: str = "", start: RigParameters | None = None) -> CalibrationResult:
    """Fit the rig to ``trials`` (module notes); ``observer``: the gains that ran online;
    ``fit_offsets``: also each trial's clock offset (within :data:`OFFSET_RANGE` of the
    reader's alignment)."""
    from .tune import fold_of_trials

    started = time.perf_counter()
    impacts, skipped = [], []
    for trial in trials:
        found = first_impact(trial)
        (impacts.append(found) if found is not None else skipped.append(trial.meta.trial_id))
    folds = min(folds, len(impacts))
    if folds < 2:
        raise ValueError(f"calibrate needs at least 2 trials with a contact, got {len(impacts)}")
    regions = tuple(sorted({i.region for i in impacts}))
    layout = _Layout(regions, fit_reaction, fit_offsets=fit_offsets)
    from ..standard.iso import body_region

    if start is None:
        start = RigParameters(tuple((r, body_region(r).spring_constant) for r in regions),
                              tuple((r, 0.5) for r in regions), 1.0,
                              impacts[0].trial.controller.inertia_ratio if fit_reaction else None)
    simulate = _Simulator(observer)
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
            reference = _reference(name.split(".", 1)[1]) / 1e3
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
