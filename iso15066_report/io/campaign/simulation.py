"""``campaign.toml [simulation]``: how the virtual twin made a simulated campaign.

The twin writes it (:mod:`iso15066_report.twin.campaign`) so that the planner can extend the
campaign on the twin with the same seed, file format and start of the move: the tested
trials then come out identical (each trial's seed is derived from the campaign seed and its
name)::

    [simulation]
    seed = 15066
    format = "ros2-mcap"
    start_angle_deg = 210.0

The comment at the top of a simulated campaign.toml shows the command that made it, for a
reader; nothing parses it (a comment is never a command line). A campaign of a real
rig has no ``[simulation]``.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from ..recordings.mapping import StrictModel


class SimulationSection(StrictModel):
    """The twin's own settings of a simulated campaign (see the module docstring)."""

    #: The campaign seed the twin ran with (each trial's seed derives from it and its name).
    seed: int = Field(0, ge=-(2**63), lt=2**63)
    #: The trial file format the twin wrote (ROS 2 MCAP, JSON MCAP or CSV pairs).
    format: Literal["ros2-mcap", "json-mcap", "csv"] = "ros2-mcap"
    #: [deg] where the LSPB move starts (the pad is at 225 deg); None: the twin's 180.
    start_angle_deg: float | None = Field(None, ge=-360.0, le=360.0, allow_inf_nan=False)
