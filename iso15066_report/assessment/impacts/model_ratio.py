"""The measured force against the model's: a quieter sensor or a wrong lever arm never passes
unseen.

Per trial, :func:`~.plausibility.model_factor` gives k, the least-squares factor of measured
contact torque (force x lever arm) over the contact torque of the rigid model (Eq. 16, from the
encoder and the motor torque alone) on the largest impact (``TrialResult.model_force_ratio``).
One trial outside 1/1.5 to 1.5 is flagged there (a wrong unit). A force read a few tens of per
cent low passes that test on every trial and lifts every speed: force x 0.8 lifted the sample
to 811 rpm, x 0.9 to 719 rpm, a torque read over a 38 % too long lever arm (x 0.72) to 897 rpm.
Over a campaign the scatter of k averages out and its mean shows the bias:
:func:`campaign_ratio`; a mean further than
:data:`~iso15066_report.defaults.FORCE_MODEL_TOLERANCE` from 1 (``[analysis]
force_model_tolerance``) is the blocker ``force_model_ratio_off``.

Why 8 %. On a rig that measures right, k differs from 1 by what the model leaves out (friction
and efficiency errors, compliance). The seed paper's twin, the Eq. 16 model with the rig's
Table 2 parameters, reproduces the real rig's measured impact amplitudes within 8 % (Section
5.4); the twin itself gives k = 1.001, sd 0.002 over the sample's 36 trials (1.000, sd 0.002
over the CSV campaign's 30), so the mean's own uncertainty (sd / sqrt(n) = 0.0004) is far
below it. A mean outside 0.92 to 1.08 is a measurement or parameter error, not model error:
force x 0.9 (mean 0.90) and x 0.8 are caught, as is a lever arm 38 % too long (0.72). A force
read 5 % low (x 0.95) is within what the real rig's model error allows and is not caught here:
it is the calibration's (the device's U) to bound.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ...defaults import FORCE_MODEL_TOLERANCE
from ..record import Blocker, ForceModelRatio, TrialResult

FORCE_MODEL_RATIO_OFF = "force_model_ratio_off"


def campaign_ratio(trials: Sequence[TrialResult], tolerance: float = FORCE_MODEL_TOLERANCE
                   ) -> ForceModelRatio | None:
    """The mean, scatter and range of the trials' measured-to-model force ratios, and whether
    the mean lies within ``tolerance`` of 1; None when no trial has one.

    >>> from types import SimpleNamespace as T
    >>> r = campaign_ratio([T(model_force_ratio=k) for k in (0.80, 0.81, 0.79, None)])
    >>> round(r.mean, 3), round(r.std, 3), r.n, r.within
    (0.8, 0.01, 3, False)
    """
    ratios = np.array([t.model_force_ratio for t in trials if t.model_force_ratio is not None])
    if ratios.size == 0:
        return None
    mean = float(np.mean(ratios))
    return ForceModelRatio(
        n=int(ratios.size), mean=mean,
        std=float(np.std(ratios, ddof=1)) if ratios.size > 1 else 0.0,
        minimum=float(np.min(ratios)), maximum=float(np.max(ratios)), tolerance=tolerance,
        within=bool(abs(mean - 1.0) <= tolerance))


def ratio_blockers(ratio: ForceModelRatio | None) -> tuple[Blocker, ...]:
    """The ``force_model_ratio_off`` blocker when the campaign's mean ratio is outside its
    tolerance (empty otherwise)."""
    if ratio is None or ratio.within:
        return ()
    return (Blocker(FORCE_MODEL_RATIO_OFF, ratio=ratio),)
