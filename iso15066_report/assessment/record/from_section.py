"""A record built from its ``campaign.toml`` section: the fields both name are the same
concept under the same name, so they are copied by name, in one place, and only what the
record resolves, derives or converts is written out by its builder
(:mod:`iso15066_report.assessment.campaign.pipeline`).
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

R = TypeVar("R")


def shared_fields(record_type: type, section: Any) -> tuple[str, ...]:
    """The field names a record dataclass and a campaign.toml section (a pydantic model or
    its type) both have, in the section's order."""
    section_type = section if isinstance(section, type) else type(section)
    names = {f.name for f in dataclasses.fields(record_type)}
    return tuple(name for name in section_type.model_fields if name in names)


def frozen(value: Any) -> Any:
    """A section's value in the record's frozen form: a table as its (key, value) pairs
    sorted by key, a list as a tuple, anything else as it is."""
    if isinstance(value, dict):
        return tuple(sorted(value.items()))
    if isinstance(value, list):
        return tuple(value)
    return value


def from_section(record_type: type[R], section: Any, **resolved: Any) -> R:
    """``record_type`` from a campaign.toml ``section``: every field both name copied
    (:func:`frozen`; a value not given, None, leaves the record's default), then the fields
    the record resolves, derives or converts, given as ``resolved`` (they win).

    Parameters
    ----------
    record_type : type
        The record's frozen dataclass (``AnalysisSettings``, ``DeviceInfo``, ``CampaignInfo``).
    section : pydantic.BaseModel
        The section as read from campaign.toml.
    **resolved
        The record's fields that are not the section's value as written.

    Returns
    -------
    R
        The record.
    """
    copied = {name: frozen(getattr(section, name)) for name in shared_fields(record_type, section)
              if name not in resolved and getattr(section, name) is not None}
    return record_type(**copied, **resolved)
