"""The least-squares fit of :mod:`.calibrate`: the parameter vector's layout, the cached
impact simulations and :func:`fit_rig` (:func:`scipy.optimize.least_squares`, soft-L1 loss)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ...core.observers.estimators import ObserverParams
from .calibrate_impact import FirstImpact, RigParameters, simulate_impact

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




def _reference(region: str) -> float:
    """[N/m] the region's spring of Table A.3 (K is fitted as log(K / this))."""
    from ...core.standard.iso import body_region

    return body_region(region).spring_constant


@dataclass(frozen=True)
class ParameterLayout:
    """How the parameter vector x maps to a :class:`RigParameters`: every entry of order 1
    around 0 at the nominal rig (K as log(K / Table A.3's), the inertia scale as its log, the
    damping in s/m, the clock offsets in 0.1 s), so one finite-difference step suits them all.

    Attributes
    ----------
    regions : tuple of str
        The body regions fitted, each with its pad stiffness and damping.
    fit_reaction : bool
        Whether the reaction (inertia ratio) is fitted too.
    trials : tuple of str
        The trial ids whose clock offsets are fitted (with ``fit_offsets``).
    fit_offsets : bool
        Whether each trial's clock offset is fitted.
    """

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


class ImpactSimulator:
    """Simulates impacts, each (trial, the parameters it depends on) once (the finite
    differences of one region's parameters re-run only that region's trials).

    Called with a :class:`FirstImpact` and a :class:`RigParameters`, it returns
    :func:`simulate_impact`'s (simulated force at the measured window's times [N], simulated
    first peak [N]).

    Parameters
    ----------
    observer : ObserverParams
        The gains that ran online (the campaign's).

    Attributes
    ----------
    cache : dict
        The simulations done, by (impact, the parameters it depends on).
    runs : int
        How many simulations ran (cache misses).
    """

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


def _residuals(x: np.ndarray, layout: ParameterLayout, impacts: Sequence[FirstImpact],
               simulate: ImpactSimulator) -> np.ndarray:
    rig = layout.rig(x)
    parts = []
    for impact in impacts:
        force, _ = simulate(impact, rig)
        parts.append((force - impact.force) / impact.peak / math.sqrt(impact.force.size))
    return np.concatenate(parts)


def fit_rig(impacts: Sequence[FirstImpact], start: RigParameters, layout: ParameterLayout,
            simulate: ImpactSimulator, max_nfev: int = 30) -> tuple[RigParameters, float]:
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
