"""Where to test next: the bound's crossing as a function of the test design.

The permissible speed of a body region is where an upper bound of the force-speed fit reaches
the force limit L. Written for a straight line ``F = b0 + b1 x`` (or ``F = b1 x``) with residual
standard deviation s, the bound at a speed x is

    U(x) = b0 + b1 x + s k(h(x), df),        h(x) = c(x)' (X'X)^-1 c(x),

with c(x) = (1, x) (through the origin c(x) = (x)), X the design matrix of the tested speeds,
df = n - p and k the bound's factor (:func:`bound_factor`). Only h and df depend on where the
trials are; b and s are what the data say. So for a candidate design (the tested speeds plus
planned ones) today's b and s predict the bound's crossing :func:`bound_crossing` after the
planned trials, and the design that maximises it is the one that shrinks the bound at the limit
the most: :func:`optimal_design`. To first order the crossing moves up by
``s dk/dh (h_old - h_new) / U'(x)``: maximising it minimises the leverage h at the crossing,
that is the variance of the inverse prediction (delta method: Var(x_hat) = s^2 h(x) / b1^2),
the c-optimal design for c = c(x_crossing) (Atkinson, Donev & Tobias, *Optimum Experimental
Designs, with SAS*, Oxford 2007, Ch. 17). Points near the crossing lower h there for the
intercept model, points at the top of the range lower it for the line through the origin
(h = x^2 / sum x_i^2), so the design over both models puts points near the crossing and at the
end of the range.

Units: speeds in motor [rpm], forces in [N].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, Sequence

import numpy as np

from ..bounds.tolerance import design_inverse, leverage, tolerance_factor
from ..record import PlanBasis

#: The bound a design is judged by (:data:`~iso15066_report.assessment.record.PlanBasis`).
BasisName = PlanBasis
ModelName = Literal["intercept", "origin"]


@dataclass(frozen=True)
class LineFit:
    """Today's fit of one model, what a design is judged with.

    Attributes
    ----------
    model : {"intercept", "origin"}
    intercept, slope : float
        [N], [N/rpm] b0 (0 through the origin), b1.
    residual_std : float
        [N] s.
    """

    model: ModelName
    intercept: float
    slope: float
    residual_std: float

    @property
    def parameters(self) -> int:
        """p, the number of coefficients."""
        return 2 if self.model == "intercept" else 1

    def mean(self, speed_rpm: float) -> float:
        """[N] the fitted force at ``speed_rpm``."""
        return self.intercept + self.slope * speed_rpm

    def point_speed(self, limit: float) -> float | None:
        """[rpm] where the line reaches ``limit`` (None when it does not rise or starts above)."""
        if self.slope <= 0 or self.intercept >= limit:
            return None
        return (limit - self.intercept) / self.slope


def bound_factor(h: float, df: float, *, alpha: float, coverage: float, confidence: float,
                 basis: BasisName) -> float:
    """k: the bound is the fitted mean plus k s [-].

    - ``"prediction"``: upper end of the two-sided (1 - alpha) prediction band of one future
      test, ``t(1 - alpha/2, df) sqrt(1 + h)`` (statsmodels ``obs_ci_upper``);
    - ``"tolerance"``: the one-sided (p = ``coverage``, ``confidence``) regression tolerance
      bound of :func:`iso15066_report.assessment.bounds.tolerance.tolerance_factor`.

    t(0.95, 10) = 1.8125 and sqrt(1.25) = 1.1180: k = 2.0264.

    >>> round(bound_factor(0.25, 10, alpha=0.1, coverage=0.95, confidence=0.9,
    ...                    basis="prediction"), 4)
    2.0264
    """
    from scipy import stats  # lazy: start-up time

    if basis == "prediction":
        return float(stats.t.ppf(1.0 - alpha / 2.0, df) * math.sqrt(1.0 + h))
    return float(tolerance_factor(h, df, coverage, confidence))


def bound_crossing(fit: LineFit, inverse_information: np.ndarray, df: float, limit: float, *,
                   alpha: float, coverage: float, confidence: float,
                   basis: BasisName) -> float | None:
    """[rpm] the lowest speed where the bound U(x) reaches ``limit``; 0 when U(0) >= limit;
    None when the line does not reach it (slope <= 0) or df < 1.

    Found by Brent's method on [0, point speed]: U exceeds the line by k s > 0, so it reaches L
    before the line does.
    """
    from scipy import optimize  # lazy: start-up time

    top = fit.point_speed(limit)
    if top is None or df < 1:
        return None
    s = fit.residual_std

    def excess(x: float) -> float:
        h = float(leverage(x, inverse_information))
        return fit.mean(x) + s * bound_factor(h, df, alpha=alpha, coverage=coverage,
                                              confidence=confidence, basis=basis) - limit

    if excess(0.0) >= 0.0:
        return 0.0
    if s == 0.0:
        return top
    return float(optimize.brentq(excess, 0.0, top, xtol=0.01))


def design_crossing(fit: LineFit, speeds_rpm: Sequence[float], limit: float, *, alpha: float,
                    coverage: float, confidence: float, basis: BasisName) -> float | None:
    """[rpm] :func:`bound_crossing` for trials at ``speeds_rpm`` (one entry per trial), with
    today's coefficients and residual standard deviation."""
    x = np.asarray(speeds_rpm, dtype=np.float64)
    df = x.size - fit.parameters
    if df < 1 or np.unique(x).size < fit.parameters or not np.any(x):
        return None
    return bound_crossing(fit, design_inverse(x, fit.model), df, limit, alpha=alpha,
                          coverage=coverage, confidence=confidence, basis=basis)


def worst_crossing(fits: Sequence[LineFit], speeds_rpm: Sequence[float], limit: float, *,
                   alpha: float, coverage: float, confidence: float,
                   basis: BasisName) -> float | None:
    """[rpm] the lowest crossing over ``fits`` (None when any model gives none): a design is
    judged by the model that allows the least, as the permissible speed is."""
    values = [design_crossing(f, speeds_rpm, limit, alpha=alpha, coverage=coverage,
                              confidence=confidence, basis=basis) for f in fits]
    if not values or any(v is None for v in values):
        return None
    return min(v for v in values if v is not None)


def optimal_design(
    fits: Sequence[LineFit],
    fixed_speeds_rpm: Sequence[float],
    candidates_rpm: Sequence[float],
    budget: int,
    repetitions: int,
    limit: float,
    *,
    alpha: float,
    coverage: float,
    confidence: float,
    basis: BasisName,
) -> tuple[tuple[tuple[float, int], ...], float | None]:
    """The ``budget`` trials over ``candidates_rpm`` that maximise :func:`worst_crossing`.

    Trials come in points of ``repetitions`` trials at one speed (what a lab runs; the last
    point takes the remainder), chosen greedily one point at a time and then improved by
    exchanging one point for another candidate while that raises the crossing (Fedorov's
    exchange; Atkinson, Donev & Tobias 2007, Ch. 12). ``fixed_speeds_rpm`` are the tested and
    already planned trials. Ties go to the lower speed (the smaller force on the body).

    Returns
    -------
    points : tuple of (speed [rpm], trials)
        Merged by speed, in increasing speed.
    crossing : float or None
        [rpm] the predicted crossing with the design.
    """
    sizes = [repetitions] * (budget // repetitions)
    if budget % repetitions:
        sizes.append(budget % repetitions)
    candidates = sorted(set(float(c) for c in candidates_rpm))
    if not sizes or not candidates:
        return (), worst_crossing(fits, fixed_speeds_rpm, limit, alpha=alpha,
                                  coverage=coverage, confidence=confidence, basis=basis)
    fixed = list(fixed_speeds_rpm)

    def value(chosen: Sequence[float]) -> float:
        trials = fixed + [c for c, n in zip(chosen, sizes) for _ in range(n)]
        v = worst_crossing(fits, trials, limit, alpha=alpha, coverage=coverage,
                           confidence=confidence, basis=basis)
        return -1.0 if v is None else v

    chosen: list[float] = []
    for _ in sizes:
        scores = [value(chosen + [c]) for c in candidates]
        chosen.append(candidates[int(np.argmax(scores))])  # argmax: first (lowest) of ties
    best = value(chosen)
    for _ in range(3 * len(sizes)):
        improved = False
        for k in range(len(chosen)):
            for c in candidates:
                trial = chosen[:k] + [c] + chosen[k + 1:]
                v = value(trial)
                if v > best + 0.01:
                    chosen, best, improved = trial, v, True
        if not improved:
            break
    merged: dict[float, int] = {}
    for c, n in zip(chosen, sizes):
        merged[c] = merged.get(c, 0) + n
    return tuple(sorted(merged.items())), (None if best < 0 else best)


def nice_step(speed_rpm: float) -> float:
    """[rpm] the rounding step of planned speeds: 10 rpm below 1000 rpm, 50 rpm below 5000 rpm,
    100 rpm above (a rig's speed setting, and trial names are whole rpm).

    >>> nice_step(690.0), nice_step(3500.0), nice_step(6000.0)
    (10.0, 50.0, 100.0)
    """
    return 10.0 if speed_rpm < 1000.0 else 50.0 if speed_rpm < 5000.0 else 100.0


def round_down(speed_rpm: float) -> float:
    """[rpm] ``speed_rpm`` rounded down to :func:`nice_step` (never up: a speed to sign).

    >>> round_down(3279.2), round_down(337.97)
    (3250.0, 330.0)
    """
    step = nice_step(speed_rpm)
    return math.floor(speed_rpm / step + 1e-9) * step


def round_up(speed_rpm: float) -> float:
    """[rpm] ``speed_rpm`` rounded up to :func:`nice_step` (a bracket point above a crossing).

    >>> round_up(4033.0), round_up(805.0)
    (4050.0, 810.0)
    """
    step = nice_step(speed_rpm)
    return math.ceil(speed_rpm / step - 1e-9) * step


def round_near(speed_rpm: float) -> float:
    """[rpm] ``speed_rpm`` rounded to the nearest :func:`nice_step`.

    >>> round_near(3279.2), round_near(4127.0)
    (3300.0, 4150.0)
    """
    step = nice_step(speed_rpm)
    return round(speed_rpm / step) * step


def candidate_grid(low_rpm: float, high_rpm: float, points: int = 11) -> tuple[float, ...]:
    """[rpm] ``points`` speeds from ``low_rpm`` to ``high_rpm``, rounded (duplicates dropped).

    >>> candidate_grid(350.0, 1050.0, 8)
    (350.0, 450.0, 550.0, 650.0, 750.0, 850.0, 950.0, 1050.0)
    """
    grid = [round_near(v) for v in np.linspace(low_rpm, high_rpm, points)]
    return tuple(sorted({v for v in grid if v > 0}))
