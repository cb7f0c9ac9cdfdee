"""Where each observer gain and cut-off of an analysis comes from (metrics.json
``parameters.observer_sources``, the report's observer section).

A value is from the command line (``--observer-*``) when it differs from campaign.toml's,
else from campaign.toml ``[observer]`` when the file states it (from ``tune`` when that
section says ``from_tune = true``: the gains were pasted from tune's observer.toml), else the
package's default: seed Table 2 for the gains; the low-pass cut-off is not in the paper (it
gives no value), so its default is the package's own.
"""

from __future__ import annotations

import dataclasses

from ...io.campaign.campaign import CampaignConfig
from ...core.observers.estimators import ObserverParams
from ..record import ObserverSetting

#: The paper's Table 2 (every gain; the cut-off is not in it).
TABLE_2 = ObserverParams()
#: Fields Table 2 gives.
IN_TABLE_2 = frozenset(f.name for f in dataclasses.fields(ObserverParams)) - {"lowpass_cutoff"}

#: Source codes.
TABLE_2_SOURCE, CAMPAIGN, TUNE, COMMAND_LINE, PACKAGE_DEFAULT = (
    "table_2", "campaign", "tune", "command_line", "package_default")


def observer_sources(used: ObserverParams, config: CampaignConfig) -> tuple[ObserverSetting, ...]:
    """One :class:`~iso15066_report.assessment.record.ObserverSetting` per observer field, in field order.

    >>> [s.source for s in observer_sources(ObserverParams(hosm_gain=400.0), CampaignConfig())][:4]
    ['package_default', 'table_2', 'table_2', 'command_line']
    """
    out = []
    for f in dataclasses.fields(ObserverParams):
        value = float(getattr(used, f.name))
        if value != float(getattr(config.observer, f.name)):
            source = COMMAND_LINE
        elif f.name in config.observer_keys:
            source = TUNE if config.observer_from_tune else CAMPAIGN
        else:
            source = TABLE_2_SOURCE if f.name in IN_TABLE_2 else PACKAGE_DEFAULT
        equals = value == float(getattr(TABLE_2, f.name)) if f.name in IN_TABLE_2 else None
        out.append(ObserverSetting(f.name, value, source, equals))
    return tuple(out)
