"""Trial logs: one :class:`Trial` type, readers, writers, validation and clock alignment.

Modules: :mod:`.trial` (the record), :mod:`.campaign` (``campaign.toml``), :mod:`.mapping` and
:mod:`.units` (which field is which signal, conversion to SI), :mod:`.mcap_io` (one pass over
an MCAP file), :mod:`.mcap_ros2` + :mod:`.cdr` (ROS 2 JointState/WrenchStamped),
:mod:`.mcap_json`, :mod:`.csv_format`, :mod:`.metadata` (the ``iso15066`` record),
:mod:`.validate`, :mod:`.align` (device clock offset), :mod:`.reader` (``read_trial``;
a file's signals by format :mod:`.file_signals`, its parameters :mod:`.trial_params`, its
metadata :mod:`.trial_meta`),
:mod:`.writer` (``write_trial``), :mod:`.discover` (campaign folders),
:mod:`.pressure_map` (a trial's pressure-film or sensor-matrix map: reader, writer),
:mod:`.settings_table` (campaign.toml's settings as the report's table rows).

May import: standard, actuator, observers (the parameters campaign.toml holds),
record (the record types a pressure map and the settings table become); never the twin,
analysis or report.

>>> from iso15066_report.logs import CampaignConfig, campaign_toml_text
>>> campaign_toml_text(CampaignConfig()).splitlines()[0]
'[campaign]'
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

#: Where each public name lives. Imported on first use (PEP 562): ``import
#: iso15066_report.logs.ranges`` (the command line's option checks) must not import the
#: readers, pydantic and numpy first.
_HOMES = {
    "Alignment": "align", "estimate_clock_offset": "align",
    "CAMPAIGN_FILE": "campaign", "CampaignConfig": "campaign", "load_campaign_config": "campaign",
    "AnalysisSettings": "campaign_sections", "CampaignInfo": "campaign_sections",
    "TrialEntry": "campaign_sections", "ValidationSettings": "campaign_sections",
    "campaign_toml_text": "campaign_text",
    "RejectedFile": "discover", "campaign_config": "discover",
    "discover_trial_files": "discover", "iter_campaign": "discover",
    "Columns": "mapping", "Mapping": "mapping", "Units": "mapping",
    "decode_file": "reader", "read_trial": "reader",
    "GroundTruth": "trial", "Trial": "trial", "TrialMeta": "trial",
    "FORMATS": "writer", "TrialFormat": "writer", "write_trial": "writer",
    "sample_times": "writer_common",
}

if TYPE_CHECKING:
    from .align import Alignment, estimate_clock_offset
    from .campaign import CAMPAIGN_FILE, CampaignConfig, load_campaign_config
    from .campaign_text import campaign_toml_text
    from .campaign_sections import AnalysisSettings, CampaignInfo, TrialEntry, ValidationSettings
    from .discover import RejectedFile, campaign_config, discover_trial_files, iter_campaign
    from .mapping import Columns, Mapping, Units
    from .reader import decode_file, read_trial
    from .trial import GroundTruth, Trial, TrialMeta
    from .writer import FORMATS, TrialFormat, write_trial
    from .writer_common import sample_times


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
