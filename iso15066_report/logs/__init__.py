"""Trial logs: one :class:`Trial` type, readers, writers, validation and clock alignment.

Modules: :mod:`.trial` (the record), :mod:`.campaign` (``campaign.toml``), :mod:`.mapping` and
:mod:`.units` (which field is which signal, conversion to SI), :mod:`.mcap_io` (one pass over
an MCAP file), :mod:`.mcap_ros2` + :mod:`.cdr` (ROS 2 JointState/WrenchStamped),
:mod:`.mcap_json`, :mod:`.csv_format`, :mod:`.metadata` (the ``iso15066`` record),
:mod:`.validate`, :mod:`.align` (device clock offset), :mod:`.reader` (``read_trial``),
:mod:`.writer` (``write_trial``), :mod:`.discover` (campaign folders).

>>> from iso15066_report.logs import CampaignConfig, campaign_toml_text
>>> campaign_toml_text(CampaignConfig()).splitlines()[0]
'[campaign]'
"""

from .align import Alignment, estimate_clock_offset
from .campaign import (
    CAMPAIGN_FILE,
    AnalysisSettings,
    CampaignConfig,
    CampaignInfo,
    TrialEntry,
    ValidationSettings,
    campaign_toml_text,
    load_campaign_config,
)
from .discover import RejectedFile, campaign_config, discover_trial_files, iter_campaign
from .mapping import Columns, Mapping, Units
from .reader import decode_file, read_trial
from .trial import GroundTruth, Trial, TrialMeta
from .writer import FORMATS, TrialFormat, write_trial
from .writer_common import sample_times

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
