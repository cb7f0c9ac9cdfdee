"""One trial's first impact as the calibration sees it (:class:`FirstImpact`), a candidate rig
(:class:`RigParameters`) and the twin's re-simulation of the impact on it
(:func:`simulate_impact`); the fit is :mod:`.calibrate_fit`, the command's run
:mod:`.calibrate` (its module notes say what is fitted and why)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...io.recordings.trial import Trial
from ...core.observers.estimators import ObserverParams
from ...twin.scenario import TwinScenario
from ...twin.trial import simulate_trial

#: Onset: the first time the force exceeds this fraction of the first impact's peak.
ONSET_FRACTION = 0.10
#: [s] the fitted window starts this long before the onset and ends at most this long after.
WINDOW_BEFORE, WINDOW_AFTER = 0.02, 0.40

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
    from ..impacts.metrics import device_noise_std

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
