"""The findings a lab must see on a body region's page (``RegionResult.flags``), as codes and
the numbers and names they print (:class:`RegionFlag`); the report words them
(:mod:`iso15066_report.report.region_flag_words`). No program logic reads the words: it reads
these codes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .serialisation import Serialisable

#: What a region flag found (:class:`RegionFlag`).
RegionFlagCode = Literal["few_repetitions", "spring_rate_differs", "energy_model_correction",
                         "energy_model_correction_not_applied", "contact_speed_differs"]
#: What each :data:`RegionFlagCode` means and which fields of :class:`RegionFlag` it uses
#: (published in metrics.schema.json and docs/metrics-json.md).
REGION_FLAG_CODES: dict[str, str] = {
    "few_repetitions": "the body region `region` has fewer than `minimum` repetitions at the "
                       "measuring points `speeds` (`counts` trials each); labs make three per "
                       "measuring point",
    "spring_rate_differs": "the device spring rate `rate` [N/m] for `region` is `difference` "
                           "(relative) off the region's K `spring_constant` [N/m] (Table A.3), "
                           "more than `tolerance`: the measured force is not that of this body "
                           "region",
    "energy_model_correction": "the limit checks of `region` take the measured forces x "
                               "sqrt(K / k_device) = x `factor` (the energy-model correction; "
                               "the force-speed fit keeps the measured forces)",
    "energy_model_correction_not_applied": "the energy-model correction is on, but [device] "
                                           "gives no spring rate for `region`: the correction "
                                           "changes nothing",
    "contact_speed_differs": "trial `trial_id`'s encoder speed `measured_rpm` just before "
                             "contact is `difference` (relative) off its commanded "
                             "`commanded_rpm`, more than `tolerance` (the fit takes the lower "
                             "of the two)",
}


@dataclass(frozen=True)
class RegionFlag(Serialisable):
    """One finding a lab must see on a region's page (a code and the numbers and names it
    prints).

    Attributes
    ----------
    code : str
        :data:`RegionFlagCode` (:data:`REGION_FLAG_CODES` gives each code's meaning and the
        fields it uses; the others keep their defaults).
    region : str
        The body region's printed name (ISO/TS 15066 Table A.2); empty for
        ``"contact_speed_differs"`` (a trial's finding).
    trial_id : str or None
        ``"contact_speed_differs"``: the trial.
    speeds : tuple of float
        [rpm, or mm/s on a contact-speed campaign] ``"few_repetitions"``: the measuring points
        with too few trials, ascending.
    counts : tuple of int
        ``"few_repetitions"``: the trials at each of ``speeds``.
    minimum : int or None
        ``"few_repetitions"``: the repetitions per measuring point a lab makes.
    rate, spring_constant : float or None
        [N/m] ``"spring_rate_differs"``: the device's spring rate and the region's K.
    difference : float or None
        [-] ``"spring_rate_differs"``: (rate - K) / K; ``"contact_speed_differs"``:
        (measured - commanded) / commanded.
    tolerance : float or None
        [-] the largest relative ``difference`` not flagged.
    factor : float or None
        [-] ``"energy_model_correction"``: sqrt(K / k_device), the factor on measured forces.
    commanded_rpm, measured_rpm : float or None
        [rpm] ``"contact_speed_differs"``: the commanded motor speed and the encoder's before
        contact.
    """

    code: RegionFlagCode
    region: str = ""
    trial_id: str | None = None
    speeds: tuple[float, ...] = ()
    counts: tuple[int, ...] = ()
    minimum: int | None = None
    rate: float | None = None
    spring_constant: float | None = None
    difference: float | None = None
    tolerance: float | None = None
    factor: float | None = None
    commanded_rpm: float | None = None
    measured_rpm: float | None = None
