"""Disturbance observers of the source paper: simple DOB (Eq. 18) and HOSM DOB (Eq. 19-20).

(Skeleton laid by the integrator; issue 2 fills in the kernels. ``ObserverParams`` is the shared
contract used by campaign.toml, the twin and the CLI.)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

ObserverName = Literal["simple", "hosm"]
OBSERVERS: tuple[ObserverName, ...] = ("simple", "hosm")


@dataclass(frozen=True)
class ObserverParams:
    """Gains of both observers (defaults: seed Table 2).

    Attributes
    ----------
    lowpass_cutoff : float
        [Hz] cutoff of the first-order low-pass on current and speed, the same for both
        observers (seed Section 5.3).
    luenberger_l1, luenberger_l2 : float
        [1/s], [1/s^2] Luenberger gains l1, l2 (Table 2: 10, 10).
    hosm_gain : float
        [-] N of Eq. 19 (Table 2: 50).
    hosm_alpha1, hosm_alpha2, hosm_alpha3 : float
        [-] alpha_1..3 of Eq. 19 (Table 2: 1.1, 1.5, 2).
    """

    lowpass_cutoff: float = 20.0
    luenberger_l1: float = 10.0
    luenberger_l2: float = 10.0
    hosm_gain: float = 50.0
    hosm_alpha1: float = 1.1
    hosm_alpha2: float = 1.5
    hosm_alpha3: float = 2.0
