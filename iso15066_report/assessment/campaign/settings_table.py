"""Every ``[analysis]``, ``[validation]`` and ``[mapping]`` setting of a campaign, as printed in
the report's appendix: value, unit, default, and whether it differs from the default (a
changed setting can change what a check means, so a reader must see it)."""

from __future__ import annotations

from typing import Any, Iterator

from pydantic import BaseModel

from ..record import SettingRow
from ...io.campaign.campaign import CampaignConfig
from ...io.ranges import range_of

SECTIONS = ("analysis", "validation", "mapping")


def _text(value: Any) -> str:
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    return repr(value) if isinstance(value, str) else str(value)


def _walk(section: str, model: BaseModel) -> Iterator[tuple[str, str, Any, Any]]:
    """(dotted section, key, value, default) of every leaf field of ``model``."""
    for key, info in type(model).model_fields.items():
        value = getattr(model, key)
        if isinstance(value, BaseModel):
            yield from _walk(f"{section}.{key}", value)
            continue
        yield section, key, value, info.get_default(call_default_factory=True)


def settings_rows(config: CampaignConfig) -> tuple[SettingRow, ...]:
    """One row per setting of :data:`SECTIONS`, in the order of their models' fields."""
    rows = []
    for section in SECTIONS:
        model = getattr(config, section, None)
        if not isinstance(model, BaseModel):
            continue
        for where, key, value, default in _walk(section, model):
            bound = range_of(where, key)
            unit = "" if bound is None or bound.unit == "-" else bound.unit
            rows.append(SettingRow(f"{where}.{key}", _text(value), unit, _text(default),
                                   value != default))
    return tuple(rows)
