"""Head contact points (skull, forehead, face): transient contact is not permissible.

ISO/TS 15066 (A.3.2) gives no transient value for the skull, forehead and face and does not
permit transient contact with them (the source paper's 260 N skull value is not the
standard's, erratum 8). So:

- a head contact point with an operating speed is NOT PERMISSIBLE (a failing verdict, exit 1),
  whatever its trials measured, unless campaign.toml ``[application]`` states, with its reason,
  that transient head contact is prevented by design (``head_contact_prevented_by_design``);
- with that statement the head trials are characterisation only, for information: their
  region never sets the campaign's maximum permissible speed and its verdict does not enter
  the campaign's (:attr:`~iso15066_report.assessment.record.RegionResult.information_only`);
- without an operating speed and without the statement the region stays characterised.
"""

from __future__ import annotations

import dataclasses

from ..record import NOT_ASSESSED, NOT_PERMISSIBLE, RegionResult, VerdictReason
from .operating import CHARACTERISED_REGION


def head_contact_rule(region: RegionResult, prevented_by_design: str | None) -> RegionResult:
    """``region`` with the head rule applied (unchanged for a region that is not a head).

    ``prevented_by_design``: the application's statement (None: not stated).
    """
    if not region.transient_contact_advised_against or region.verdict == NOT_ASSESSED:
        return region
    if prevented_by_design:
        return dataclasses.replace(
            region, information_only=True, verdict=CHARACTERISED_REGION,
            verdict_reason=VerdictReason("head_information_only",
                                         statement=prevented_by_design))
    if region.operating_speed_rpm is not None:
        return dataclasses.replace(
            region, verdict=NOT_PERMISSIBLE,
            verdict_reason=VerdictReason("head_not_permissible",
                                         operating_speed_rpm=region.operating_speed_rpm))
    return dataclasses.replace(
        region, verdict_reason=dataclasses.replace(region.verdict_reason, head_transient=True))
