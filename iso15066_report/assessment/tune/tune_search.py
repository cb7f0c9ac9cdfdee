"""The gain search of the tuner (:mod:`.tune`) on one set of trials.

- HOSM DOB: a grid (:class:`TuneGrid`, :func:`hosm_candidates`) of N of Eq. 19, a common scaling
  s of alpha_1..3 and the Luenberger gains l1 = l2 = l; :func:`choose_hosm` takes the best
  objective among the candidates that meet the chattering limit and Levant's bound.
- Simple DOB: the low-pass cut-off f_c by a bounded scalar search (:func:`choose_cutoff`).

Scores come from :mod:`.tune_scoring`; which trials a choice stands on (the folds) is
:mod:`.tune`'s.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ...core.observers.estimators import ObserverParams
from ..record import AnalysisSettings
from .tune_scoring import PreparedTrial, TrialScore, accuracy_figures, score_trial


@dataclass(frozen=True)
class TuneGrid:
    """The candidate gains.

    Attributes
    ----------
    hosm_gains : tuple of float
        [rad/s^3] N of Eq. 19.
    alpha_scales : tuple of float
        [-] s: alpha_1..3 = s x (1.1, 1.5, 2).
    luenberger : tuple of float
        [1/s] l1 = l2 = l.
    cutoff_bounds : tuple of float
        [Hz] search interval of the simple DOB's f_c.
    cutoffs : tuple of float
        [Hz] f_c values for the figure.
    """

    hosm_gains: tuple[float, ...] = (25.0, 50.0, 100.0, 200.0, 300.0, 400.0, 600.0, 800.0,
                                     1200.0, 1600.0, 2400.0, 3200.0, 4800.0, 6400.0, 9600.0)
    alpha_scales: tuple[float, ...] = (0.8, 1.0, 1.25, 1.6)
    luenberger: tuple[float, ...] = (5.0, 10.0, 20.0, 40.0)
    cutoff_bounds: tuple[float, float] = (0.5, 50.0)
    cutoffs: tuple[float, ...] = (0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 20.0, 30.0, 50.0)


def hosm_candidates(base: ObserverParams, grid: TuneGrid) -> list[ObserverParams]:
    """Every HOSM gain set of ``grid``: each N with each alpha scale s (alpha_1..3 = s x (1.1,
    1.5, 2), rounded to 9 decimals) and each Luenberger gain l1 = l2 = l, the rest of ``base``
    kept; ordered by N, then s, then l (the curve over N reads them in blocks of one N)."""
    out = []
    for n in grid.hosm_gains:
        for s in grid.alpha_scales:
            for ell in grid.luenberger:
                out.append(dataclasses.replace(
                    base, hosm_gain=float(n), hosm_alpha1=round(1.1 * s, 9),
                    hosm_alpha2=round(1.5 * s, 9), hosm_alpha3=round(2.0 * s, 9),
                    luenberger_l1=float(ell), luenberger_l2=float(ell)))
    return out


def choose_hosm(candidates: Sequence[ObserverParams], table: dict[int, list[TrialScore]],
                members: Sequence[int], prepared: Sequence[PreparedTrial],
                chatter_limit: float) -> tuple[int, float, float | None]:
    """The best HOSM candidate on the trials ``members`` under the module's constraints.

    Parameters
    ----------
    candidates : sequence of ObserverParams
        :func:`hosm_candidates`.
    table : dict of int to list of TrialScore
        Each candidate's score on each prepared trial.
    members : sequence of int
        The trials the choice stands on (indices into ``prepared``).
    prepared : sequence of PreparedTrial
    chatter_limit : float
        [-] chattering RMS at most this fraction of the smallest transient peak of ``members``.

    Returns
    -------
    best : int
        Index of the candidate with the lowest objective (then the lowest N) among the quiet
        ones that meet Levant's bound; the quietest when none meets the chattering limit.
    bound : float
        [rad/s^3] Levant's bound the reachable impacts need (the quietest's N when none is quiet).
    n_max : float or None
        [rad/s^3] the largest chatter-feasible N; None when no candidate is quiet.
    """
    limit = chatter_limit * min(float(prepared[m].peaks.min()) for m in members)
    required = np.concatenate([prepared[m].required_gains for m in members])
    figures = [accuracy_figures([table[c][m] for m in members]) for c in range(len(candidates))]
    quiet = [c for c, f in enumerate(figures) if f.chatter is None or f.chatter <= limit]
    if not quiet:  # nothing meets the chattering limit: the quietest, and say so via figures
        best = min(range(len(candidates)), key=lambda c: figures[c].chatter or math.inf)
        return best, float(candidates[best].hosm_gain), None
    n_max = max(candidates[c].hosm_gain for c in quiet)
    reachable = required[required <= n_max]
    bound = float(reachable.max()) if reachable.size else 0.0
    feasible = [c for c in quiet if candidates[c].hosm_gain >= bound] or quiet
    best = min(feasible, key=lambda c: (figures[c].objective, candidates[c].hosm_gain))
    return best, bound, n_max


def choose_cutoff(prepared: Sequence[PreparedTrial], members: Sequence[int], base: ObserverParams,
                  grid: TuneGrid, settings: AnalysisSettings, chatter_limit: float,
                  counter: list[int]) -> float:
    """[Hz] the simple DOB's cut-off f_c that minimises the objective on the trials ``members``
    (bounded search on log f_c within ``grid.cutoff_bounds``, to 0.01 decade, rounded to
    0.01 Hz); a chattering RMS above ``chatter_limit`` times the smallest transient peak is
    penalised. Each evaluation adds its runs to ``counter[0]``."""
    from scipy.optimize import minimize_scalar  # lazy: start-up time

    limit = chatter_limit * min(float(prepared[m].peaks.min()) for m in members)

    def objective(log_cutoff: float) -> float:
        params = dataclasses.replace(base, lowpass_cutoff=float(10.0 ** log_cutoff))
        counter[0] += len(members)
        f = accuracy_figures([score_trial(prepared[m], "simple", params, settings)
                              for m in members])
        penalty = 0.0 if f.chatter is None or f.chatter <= limit else 10.0 * f.chatter / limit
        return float(f.objective) + penalty  # type: ignore[arg-type]

    lo, hi = (math.log10(b) for b in grid.cutoff_bounds)
    found = minimize_scalar(objective, bounds=(lo, hi), method="bounded",
                            options={"xatol": 0.01})
    return float(round(10.0 ** found.x, 2))
