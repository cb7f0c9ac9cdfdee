"""campaign.toml's parameter sections: ``[actuator]`` (or ``[actuators.NAME]``), ``[controller]``
and ``[observer]``, each a strict pydantic model of its frozen parameter dataclass (same fields
and defaults, every number finite and inside its physical range, :data:`.ranges.RANGES`), and the
cross-field rules of the actuator. The same checks pass the parameters a trial file embeds
(:func:`check_params`).
"""

from __future__ import annotations

import dataclasses
import typing
from typing import Any

from pydantic import BaseModel, ValidationError, create_model

from ...core.actuator.model import ActuatorParams, ControllerParams
from ...errors import CampaignConfigError
from ...core.observers.estimators import ObserverParams
from .campaign_sections import ranged_field
from .config_messages import format_validation_error
from ..recordings.mapping import StrictModel
from ..ranges import MAX_ACTUATOR_NAME


def _section_model(cls: type, section: str) -> type[BaseModel]:
    """A strict pydantic model mirroring the frozen dataclass ``cls`` (same fields, defaults),
    each number finite and inside its physical range (:data:`.ranges.RANGES`)."""
    kinds = typing.get_type_hints(cls)  # the annotations resolved in the dataclass's module
    fields: dict[str, Any] = {f.name: (kinds[f.name], ranged_field(section, f.name, f.default))
                              for f in dataclasses.fields(cls)}
    return create_model(f"{cls.__name__}Section", __base__=StrictModel, **fields)


#: campaign.toml ``[actuator]`` (and each ``[actuators.NAME]``): the fields of
#: :class:`ActuatorParams`, each inside its physical range.
ActuatorSection = _section_model(ActuatorParams, "actuator")
#: campaign.toml ``[controller]``: the fields of :class:`ControllerParams`, in range.
ControllerSection = _section_model(ControllerParams, "controller")
#: campaign.toml ``[observer] from_tune = true``: the gains were pasted from ``tune``'s
#: observer.toml (the report then names tune as their source). Not an observer parameter.
FROM_TUNE = "from_tune"
#: campaign.toml ``[observer]``: the fields of :class:`ObserverParams`, in range, and
#: :data:`FROM_TUNE`.
ObserverSection = create_model("ObserverParamsSection",
                               __base__=_section_model(ObserverParams, "observer"),
                               **{FROM_TUNE: (bool, False)})


_PARAM_SECTIONS: dict[str, type[BaseModel]] = {
    "actuator": ActuatorSection, "controller": ControllerSection, "observer": ObserverSection,
}


def params_in_range(section: str, params: Any, source: str) -> Any:
    """``params`` (returned unchanged) once the actuator's cross-field rules hold: the load
    inertia below the reflected one, Coulomb friction below the motor's peak torque."""
    if section == "actuator" and not params.load_inertia < params.reflected_inertia:
        raise CampaignConfigError(
            f"{source}: 'actuator.load_inertia' ({params.load_inertia}) must be below "
            f"'actuator.reflected_inertia' ({params.reflected_inertia})"
        )
    if section == "actuator" and not params.coulomb_friction < params.max_motor_torque:
        raise CampaignConfigError(
            f"{source}: 'actuator.coulomb_friction' ({params.coulomb_friction} N m) must be "
            f"below 'actuator.max_motor_torque' ({params.max_motor_torque} N m): friction "
            "that the motor cannot overcome holds the joint still"
        )
    return params


def check_params(section: str, params: Any, source: str) -> Any:
    """``params`` (the ``[actuator]``, ``[controller]`` or ``[observer]`` dataclass) checked
    against the same finite values and physical ranges as ``campaign.toml``, so parameters
    embedded in a trial file pass the checks of the campaign file (returned unchanged).

    Raises
    ------
    CampaignConfigError
        ``source`` and the key: ``'actuator.gear_ratio': Input should be ...``.
    """
    try:
        _PARAM_SECTIONS[section].model_validate(dataclasses.asdict(params))
    except ValidationError as error:
        raise CampaignConfigError(format_validation_error(source, section, error,
                                                        _PARAM_SECTIONS[section])) from error
    return params_in_range(section, params, source)


def named_actuators(data: dict[str, Any], source: str) -> dict[str, ActuatorParams]:
    """The ``[actuators.NAME]`` tables, each checked like ``[actuator]``."""
    raw = data.get("actuators", {})
    if not isinstance(raw, dict):
        raise CampaignConfigError(f"{source}: [actuators] must hold [actuators.NAME] tables")
    if raw and "actuator" in data:
        raise CampaignConfigError(
            f"{source}: give one unnamed [actuator] or named [actuators.NAME] tables "
            f"({', '.join(sorted(raw))}), not both")
    out: dict[str, ActuatorParams] = {}
    for name, table in raw.items():
        if not isinstance(table, dict):
            raise CampaignConfigError(f"{source}: [actuators.{name}] must be a table of "
                                      "[actuator] keys")
        if not name.strip() or len(name) > MAX_ACTUATOR_NAME or not name.isprintable():
            raise CampaignConfigError(f"{source}: actuator name {name[:60]!r} must be 1 to "
                                      f"{MAX_ACTUATOR_NAME} printable characters")
        try:
            parsed = ActuatorSection.model_validate(table)
        except ValidationError as error:
            raise CampaignConfigError(
                format_validation_error(source, f"actuators.{name}", error,
                                        ActuatorSection)) from error
        out[name] = params_in_range("actuator", ActuatorParams(**parsed.model_dump()),
                                    f"{source}: [actuators.{name}]")
    return out
