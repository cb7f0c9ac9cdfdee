"""``campaign.toml`` written from a :class:`~.campaign.CampaignConfig`: deterministic text that
loads back to an equal config, every section in full.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import tomli_w

from ...errors import CampaignConfigError
from ...core.standard.speed_axis import CONTACT_SPEED_MM_S
from .campaign import CampaignConfig
from .campaign_params import FROM_TUNE
from .campaign_sections import DeviceSection


def _finite_or_none(value: Any) -> Any:
    """``value``, refused when it is a non-finite float (TOML would write ``inf`` or ``nan``)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise CampaignConfigError(f"cannot write the non-finite value {value!r} to campaign.toml")
    return value


def _drop_none(data: dict[str, Any]) -> dict[str, Any]:
    """``data`` without its None values, nested tables too (TOML has no null)."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        if value is None:
            continue
        out[key] = _drop_none(value) if isinstance(value, dict) else _finite_or_none(value)
    return out


def campaign_toml_text(config: CampaignConfig) -> str:
    """The ``campaign.toml`` text of ``config`` (deterministic; loads back to an equal config).

    Every section is written in full, so the written file is explicit about all parameters
    (but ``[actuator]`` on a contact-speed campaign, which has none).
    """
    data: dict[str, Any] = {
        "campaign": config.campaign.model_dump(),
        **({"actuators": {name: dataclasses.asdict(params)
                          for name, params in config.actuators.items()}}
           if config.actuators else
           # a contact-speed campaign has no actuator (an [actuator] there is an error)
           {} if config.speed_axis == CONTACT_SPEED_MM_S else
           {"actuator": dataclasses.asdict(config.actuator)}),
        "controller": dataclasses.asdict(config.controller),
        "observer": {**dataclasses.asdict(config.observer),
                     **({FROM_TUNE: True} if config.observer_from_tune else {})},
        # Unset, the force filter stays the package's default (the report names the source).
        # (the validation rule likewise: the sample's campaign.toml stays byte for byte)
        "analysis": config.analysis.model_dump(
            exclude={name for name in ("force_filter", "validation_rule")
                     if name not in config.analysis.model_fields_set} or None),
        "validation": config.validation.model_dump(),
        **({"device": config.device.model_dump()} if config.device != DeviceSection() else {}),
        **({"contact": config.contact.model_dump()} if config.contact is not None else {}),
        **({"application": config.application.model_dump(
            exclude=None if config.application.contact_points else {"contact_points"})}
           if config.application is not None else {}),
        **({"simulation": config.simulation.model_dump()}
           if config.simulation is not None else {}),
        # force_field replaces force_axis (giving both is an error)
        "mapping": config.mapping.model_dump(
            exclude={"force_axis"} if config.mapping.force_field is not None else None),
        "trials": {
            name: entry.model_dump() for name, entry in sorted(config.trials.items())
        },
    }
    return tomli_w.dumps(_drop_none(data))
