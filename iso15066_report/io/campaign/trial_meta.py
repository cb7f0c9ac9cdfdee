"""A trial's :class:`TrialMeta`: from its file's ``iso15066`` record (checked as a ``[trials]``
row is) or its campaign.toml ``[trials]`` row, the row's contradictions of the record, and its
contact point.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from pydantic import ValidationError

from ...errors import LogFormatError
from ...core.standard.speed_axis import CONTACT_SPEED_MM_S
from ..campaign.campaign import CampaignConfig, trial_stem
from ..campaign.campaign_sections import TrialEntry
from ..recordings.metadata import METADATA_NAME, meta_from_record
from ..recordings.trial import TrialMeta


#: The ``[trials]`` fields a file's ``iso15066`` record also holds, compared when both give
#: them (``actuator`` assigns a trial to an actuator and is compared by :func:`_choose_params`).
COMPARED_WITH_RECORD = ("body_region", "speed_rpm", "repetition", "online_observer",
                        "trial_id", "start_time_ns", "contact_area", "location", "peak_pressure",
                        "pressure_map", "contact_point")


def row_conflicts(recorded: TrialMeta, row: TrialEntry | None) -> str:
    """The sentence naming every field a file's ``[trials]`` row sets to another value than
    the file's own record states (empty when they agree, the record states none, or there is
    no row): the trial is flagged,
    never PASS, because which of the two is right is the lab's to say."""
    if row is None:
        return ""
    listed = row.to_meta(recorded.trial_id)
    differ = [f"{name.replace('_', ' ')}: [trials] row {getattr(listed, name)!r}, the file's "
              f"record {getattr(recorded, name)!r}"
              for name in COMPARED_WITH_RECORD
              if name in row.model_fields_set or name in ("body_region", "speed_rpm")
              # a value the record does not state, the row assigns (a contact point, ...)
              if getattr(recorded, name) is not None
              and getattr(listed, name) != getattr(recorded, name)]
    if not differ:
        return ""
    return ("the campaign.toml [trials] row contradicts the file's own record ("
            + "; ".join(differ) + "): which one describes the trial?")


def assign_contact_point(path: Path, meta: TrialMeta, config: CampaignConfig) -> TrialMeta:
    """``meta`` with its contact point (the ``[trials]`` row's, else the file record's, else
    the region's only one) and the contact point's Table A.2 location when the trial names
    none.

    Raises
    ------
    LogFormatError
        An unknown contact point, one on another body region, or a trial of a region with
        several contact points that names none (naming the known ones).
    """
    application = config.application
    points = {} if application is None else application.contact_points
    if not points:
        return meta
    row = config.trial_entry(path.name)
    name = row.contact_point if row is not None and row.contact_point else meta.contact_point
    on_region = [n for n, p in points.items() if p.body_region == meta.body_region]
    known = ", ".join(on_region) or "none"
    if name is None:
        if not on_region:
            return meta  # a region without contact points: its implicit one
        if len(on_region) > 1:
            raise LogFormatError(
                f"{path}: names no contact point, and its body region {meta.body_region} has "
                f"several ({known}): give [trials.\"{path.name}\"] contact_point = \"NAME\"")
        name = on_region[0]
    if name not in points:
        raise LogFormatError(f"{path}: names contact point {name!r}, not in campaign.toml "
                             f"[application.contact_points] (on {meta.body_region}: {known})")
    point = points[name]
    if point.body_region != meta.body_region:
        raise LogFormatError(
            f"{path}: a {meta.body_region} trial names contact point {name!r}, which is on "
            f"{point.body_region} (on {meta.body_region}: {known})")
    location = meta.location if meta.location is not None else point.location
    return dataclasses.replace(meta, contact_point=name, location=location)


def trial_meta(path: Path, record: dict[str, str] | None, config: CampaignConfig) -> TrialMeta:
    """The trial's metadata: its file's record, else its ``[trials]`` row.

    Raises
    ------
    LogFormatError
        A record on a contact-speed campaign, a bad record, or neither record nor row.
    """
    if record is not None and config.speed_axis == CONTACT_SPEED_MM_S:
        raise LogFormatError(
            f"{path}: its '{METADATA_NAME}' record states a commanded motor speed "
            f"({record.get('speed_rpm', '?')} rpm), but the campaign's [trials] rows give "
            "contact speeds (speed_mm_s): a file recorded on an actuator rig does not belong "
            "to a contact-speed campaign (no actuator converts one speed to the other)")
    if record is not None:
        try:
            meta = meta_from_record(record, trial_stem(path.name))
        except (ValueError, TypeError) as error:
            raise LogFormatError(f"{path}: bad '{METADATA_NAME}' metadata record: {error}") from error
        try:  # the same checks as a [trials] row: known body region, speed > 0, ...
            entry = TrialEntry.from_meta(meta)
        except ValidationError as error:
            problems = "; ".join(
                f"{'.'.join(str(p) for p in item['loc'])}: {item['msg']}" for item in error.errors()
            )
            raise LogFormatError(f"{path}: bad '{METADATA_NAME}' metadata record: {problems}") from error
        return dataclasses.replace(meta, body_region=entry.body_region)
    entry = config.trial_entry(path.name)
    if entry is None:
        raise LogFormatError(
            f"{path}: no trial metadata: neither an MCAP metadata record '{METADATA_NAME}' nor a "
            f"[trials.\"{path.name}\"] entry in campaign.toml (body_region, speed_rpm or "
            "speed_mm_s, repetition)"
        )
    return entry.to_meta(trial_stem(path.name))
