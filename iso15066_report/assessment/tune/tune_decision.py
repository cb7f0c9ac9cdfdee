"""Whether ``tune`` recommends its tuned gains or says to keep the configured ones
(:func:`decide`): never a recommendation that does worse on held-out trials.

The tuned gains of an observer are recommended only where, held out (the pooled held-out
impacts of every fold, the configured gains scored on the same impacts), their objective is
lower than the configured gains' by more than the fold-to-fold spread of that difference
(its sample standard deviation over the folds), their mean |nu| is not higher and, for the
HOSM, they violate Levant's bound on no more impacts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .tune_scoring import Figures


#: Why a tuned gain set is or is not recommended (:class:`Decision` ``reason``).
BETTER, NOT_BETTER, WITHIN_SPREAD, NU_WORSE, LEVANT_WORSE = (
    "better_beyond_spread", "not_better_held_out", "within_fold_spread",
    "mean_abs_nu_higher_held_out", "more_levant_violations_held_out")


@dataclass(frozen=True)
class Decision:
    """Whether one observer's tuned gains are recommended over the configured ones.

    Attributes
    ----------
    recommend : bool
    reason : str
        One of :data:`BETTER`, :data:`NOT_BETTER`, :data:`WITHIN_SPREAD`, :data:`NU_WORSE`,
        :data:`LEVANT_WORSE`.
    improvement : float or None
        [-] configured minus tuned objective, pooled over the held-out impacts (> 0: tuned
        better).
    spread : float or None
        [-] sample standard deviation over the folds of the per-fold improvement.
    fold_improvements : tuple of float
        [-] the per-fold improvements it stands on.
    """

    recommend: bool
    reason: str
    improvement: float | None
    spread: float | None
    fold_improvements: tuple[float, ...] = ()


def decide(configured: Figures, tuned: Figures, per_fold: Sequence[tuple[Figures, Figures]],
           levant: bool = False) -> Decision:
    """Recommend ``tuned`` over ``configured`` (pooled held-out figures on the same impacts)
    only when it is better by more than the fold-to-fold spread (module notes).

    ``per_fold`` holds (configured, tuned) figures on each fold's held-out impacts.

    >>> f = lambda objective, nu: Figures(10, nu, 0.0, objective, None)
    >>> decide(f(0.30, 0.2), f(0.10, 0.08), [(f(0.3, 0.2), f(0.1, 0.1))] * 2
    ...        + [(f(0.3, 0.2), f(0.12, 0.1))]).reason
    'better_beyond_spread'
    >>> decide(f(0.075, 0.075), f(0.083, 0.083), [(f(0.075, 0.07), f(0.083, 0.08))] * 3).reason
    'not_better_held_out'
    """
    improvements = tuple(float(c.objective) - float(t.objective) for c, t in per_fold
                         if c.objective is not None and t.objective is not None)
    if configured.objective is None or tuned.objective is None:
        return Decision(False, NOT_BETTER, None, None, improvements)
    improvement = float(configured.objective) - float(tuned.objective)
    spread = float(np.std(improvements, ddof=1)) if len(improvements) >= 2 else math.inf
    reason = BETTER
    if not improvement > 0.0:
        reason = NOT_BETTER
    elif not improvement > spread:
        reason = WITHIN_SPREAD
    elif (tuned.mean_abs_nu or 0.0) > (configured.mean_abs_nu or 0.0):
        reason = NU_WORSE
    elif levant and tuned.levant_violations > configured.levant_violations:
        reason = LEVANT_WORSE
    return Decision(reason == BETTER, reason, improvement,
                    None if math.isinf(spread) else spread, improvements)


