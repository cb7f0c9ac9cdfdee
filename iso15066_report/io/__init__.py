"""Files in and out, lowest first: :mod:`.ranges` (every ``campaign.toml`` key's range),
:mod:`.recordings` (one :class:`Trial` type; the file formats: MCAP, rosbag2 and CSV readers and
writers, which field is which signal, the device clock's alignment, pressure maps) and
:mod:`.campaign` (``campaign.toml``, the application's contact points, the campaign folder and
its trials read as campaign.toml says).

May import: :mod:`iso15066_report.core` (the parameters campaign.toml holds) and the shared
modules; never the twin, the assessment or the report.

>>> from iso15066_report.io import CampaignConfig, campaign_toml_text
>>> campaign_toml_text(CampaignConfig()).splitlines()[0]
'[campaign]'
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

#: Where each public name lives. Imported on first use (PEP 562): ``import
#: iso15066_report.io.ranges`` (the command line's option checks) must not import the
#: readers, pydantic and numpy first.
_HOMES = {
    "Alignment": "recordings.align", "estimate_clock_offset": "recordings.align",
    "CAMPAIGN_FILE": "campaign.campaign", "CampaignConfig": "campaign.campaign",
    "load_campaign_config": "campaign.campaign",
    "AnalysisSettings": "campaign.campaign_sections", "CampaignInfo": "campaign.campaign_sections",
    "TrialEntry": "campaign.campaign_sections", "ValidationSettings": "campaign.campaign_sections",
    "campaign_toml_text": "campaign.campaign_text",
    "RejectedFile": "campaign.discover", "campaign_config": "campaign.discover",
    "discover_trial_files": "campaign.discover", "iter_campaign": "campaign.discover",
    "Columns": "recordings.mapping", "Mapping": "recordings.mapping", "Units": "recordings.mapping",
    "decode_file": "campaign.reader", "read_trial": "campaign.reader",
    "GroundTruth": "recordings.trial", "Trial": "recordings.trial", "TrialMeta": "recordings.trial",
    "FORMATS": "recordings.writer", "TrialFormat": "recordings.writer", "write_trial": "recordings.writer",
    "sample_times": "recordings.writer_common",
}

if TYPE_CHECKING:
    from .recordings.align import Alignment, estimate_clock_offset
    from .campaign.campaign import CAMPAIGN_FILE, CampaignConfig, load_campaign_config
    from .campaign.campaign_text import campaign_toml_text
    from .campaign.campaign_sections import (AnalysisSettings, CampaignInfo, TrialEntry,
                                             ValidationSettings)
    from .campaign.discover import (RejectedFile, campaign_config, discover_trial_files,
                                    iter_campaign)
    from .recordings.mapping import Columns, Mapping, Units
    from .campaign.reader import decode_file, read_trial
    from .recordings.trial import GroundTruth, Trial, TrialMeta
    from .recordings.writer import FORMATS, TrialFormat, write_trial
    from .recordings.writer_common import sample_times


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{home}", __name__), name)
    globals()[name] = value
    return value


__all__ = [
    "CAMPAIGN_FILE",
    "FORMATS",
    "Alignment",
    "AnalysisSettings",
    "CampaignConfig",
    "CampaignInfo",
    "Columns",
    "GroundTruth",
    "Mapping",
    "RejectedFile",
    "Trial",
    "TrialEntry",
    "TrialFormat",
    "TrialMeta",
    "Units",
    "ValidationSettings",
    "campaign_config",
    "campaign_toml_text",
    "decode_file",
    "discover_trial_files",
    "estimate_clock_offset",
    "iter_campaign",
    "load_campaign_config",
    "read_trial",
    "sample_times",
    "write_trial",
]
