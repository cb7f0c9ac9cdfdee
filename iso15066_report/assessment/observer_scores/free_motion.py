"""The free-motion residual: on the approach before the first contact the true contact torque
is 0 [N m], so what an observer estimates there is model error (gear ratio, inertia, friction,
gravity, torque constant). The samples that count (:func:`free_motion_mask`), the smoothed RMS
[N m] (:func:`residual_rms`) and the threshold above which the parameters are flagged.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...defaults import NOISE_FACTOR
from ..impacts.metrics import Impact
from .observer_metrics import moving_average


#: [s] moving average of the free-motion residual (about 20 chattering periods at 1 kHz).
FREE_MOTION_SMOOTHING = 0.021
#: [s] free motion ends this long before the first impact's onset.
FREE_MOTION_MARGIN = 0.05
#: [s] the first samples of a log are not free motion (the observers' filters start there).
FREE_MOTION_START = 0.05
#: [-] HOSM free-motion RMS above this fraction of the mean transient peak is flagged. On the
#: sample campaign's 30 trials it is 0.2 to 2.4 % with the right parameters and 8.3 to 76 % when
#: the gear ratio is set to 160 instead of 222.
FREE_MOTION_THRESHOLD = 0.05


def free_motion_mask(t: np.ndarray, force: np.ndarray, impacts: Sequence[Impact], noise: float,
                     *, noise_factor: float = NOISE_FACTOR, margin: float = FREE_MOTION_MARGIN,
                     start: float = FREE_MOTION_START) -> np.ndarray:
    """Samples in free motion: device force [N] at most ``noise_factor x noise``, from ``start``
    after the log's start to ``margin`` before the first impact's onset.

    Only the approach before the first contact counts: it holds the move's acceleration, the
    cruise and gravity, which test the model, while after a contact an estimate may take
    seconds to settle (the HOSM after a violation of Levant's condition keeps an offset of a
    few percent of the peak on a perfectly modelled link), which is not a model error.

    >>> t = np.arange(0.0, 2.0, 0.001)
    >>> f = np.where((t > 1.0) & (t < 1.3), 100.0, 0.0)
    >>> from iso15066_report.assessment.impacts.metrics import segment_impacts
    >>> mask = free_motion_mask(t, f, segment_impacts(t, f, noise_std=0.1), 0.1)
    >>> round(float(t[mask][0]), 3), round(float(t[mask][-1]), 3)   # 0.05 s to onset - 0.05 s
    (0.05, 0.95)
    """
    t = np.asarray(t, dtype=np.float64)
    free = np.asarray(force, dtype=np.float64) <= noise_factor * noise
    if t.size:
        free &= t >= t[0] + start
    if impacts:
        free &= t < min(imp.onset_time for imp in impacts) - margin
    return free


def residual_rms(estimate: np.ndarray, mask: np.ndarray, samples: int) -> float | None:
    """[N m] RMS of the smoothed ``estimate`` over ``mask``; None when the mask is empty."""
    if not np.any(mask):
        return None
    smooth = moving_average(np.asarray(estimate, dtype=np.float64), samples)
    return float(np.sqrt(np.mean(smooth[mask] ** 2)))
