"""The ``campaign.toml`` reference, generated from the models that validate the file.

Every key of every section is listed with its type, unit, default, allowed range and meaning,
read from the code itself: the pydantic models of :mod:`iso15066_report.io.campaign.campaign_sections`,
:mod:`iso15066_report.io.campaign.application` and :mod:`iso15066_report.io.recordings.mapping`, the parameter dataclasses (actuator,
controller, observer) and the physical ranges of :mod:`iso15066_report.io.ranges` with their reasons. The
meaning of a key is its ``#:`` comment in the class body or its entry in the class docstring's
``Attributes`` section (the convention Sphinx autodoc reads). ``python3 -m iso15066_report.report.docs``
writes ``docs/campaign-toml.md``; a test fails when the committed file is stale.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import types
import typing
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from ...io.ranges import RANGES
from .docstrings import docstring_attributes, markdown_cell

#: A unit in brackets at the start of a description: ``[kg m^2] J_hat ...``.
_UNIT = re.compile(r"^\[([^\]]+)\]\s*")


@dataclass(frozen=True)
class KeyDoc:
    """One key of one section, as the reference prints it."""

    key: str
    kind: str
    unit: str
    default: str
    allowed: str
    meaning: str
    #: The unit the key's description states (``[N]``), its name (``_N``), or "".
    stated_unit: str = ""
    #: The unit of its physical range in :mod:`iso15066_report.io.ranges`, or "".
    range_unit: str = ""


#: Units a key's name ends with (``force_uncertainty_N``, ``cell_size_mm``, ...).
NAME_UNITS = {"_N_per_cm2": "N/cm^2", "_N_per_mm": "N/mm", "_mm_s": "mm/s", "_percent": "%",
              "_N": "N",
              "_hz": "Hz", "_mm": "mm", "_cm2": "cm^2", "_rpm": "rpm", "_ns": "ns"}

#: The quantity each unit measures: the reference lists, per quantity, which keys use which
#: unit (where campaign.toml mixes units, a reader sees it in one table).
QUANTITIES = {
    "N": "force", "N/cm^2": "pressure", "m^2": "area", "cm^2": "area", "m": "length",
    "mm": "length", "rpm": "speed (motor)", "m/s": "speed (contact point)",
    "mm/s": "speed (contact point)", "Hz": "frequency", "s": "duration", "ns": "point in time",
    "kg m^2": "moment of inertia", "N m": "torque", "N m/A": "torque constant",
    "N m s/rad": "rotational damping", "N m/rad": "rotational stiffness",
    "N/mm": "spring rate", "1/s": "Luenberger gain l1", "1/s^2": "Luenberger gain l2",
    "rad/s^3": "HOSM gain", "%": "fraction of the reading", "kg": "mass", "deg": "angle",
}


def _attribute_comments(cls: type) -> tuple[dict[str, str], dict[str, str]]:
    """``#:`` comments of ``cls`` and its bases: (directly above a ``name: type`` line, and
    shared: a comment above a block of fields, consecutive lines without a blank one between,
    also describes the block's later fields, e.g. ``tested_by``, ``tested_date``, ...)."""
    direct: dict[str, str] = {}
    shared: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if klass.__module__ in ("builtins", "pydantic.main") or klass is BaseModel:
            continue
        try:
            lines = inspect.getsource(klass).splitlines()
        except (OSError, TypeError):
            continue
        pending: list[str] = []
        group = ""
        for line in lines:
            text = line.strip()
            if text.startswith("#:"):
                pending.append(text[2:].strip())
                continue
            match = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)\s*:", text)
            if match and pending:
                group = direct[match.group(1)] = " ".join(pending)
            elif match and group:
                shared[match.group(1)] = group
            elif not text:
                group = ""
            pending = []
    return direct, shared


def _kind(annotation: Any) -> str:
    """A reader's name of a type annotation: ``number``, ``one of "a", "b"``, ..."""
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is Literal:
        return "one of " + ", ".join(f'"{a}"' if isinstance(a, str) else str(a) for a in args)
    if origin in (typing.Union, types.UnionType):
        parts = [_kind(a) for a in args if a is not type(None)]
        return " or ".join(parts) + (" (optional)" if type(None) in args else "")
    if origin is dict:
        return f"table of {_kind(args[1])}"
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "table"
    return {float: "number", int: "integer", str: "string", bool: "true/false"}.get(
        annotation, str(annotation))


def _default_text(value: Any) -> str:
    if value is None:
        return "(none)"
    if isinstance(value, BaseModel):
        return "(table)"
    if isinstance(value, dict):
        return "{}" if not value else str(value)
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def _constraint_text(metadata: list[Any]) -> str:
    """``> 0``, ``<= 100``, ``at most 200 characters`` from pydantic's field metadata."""
    parts = []
    for item in metadata:
        for attr, sign in (("gt", ">"), ("ge", ">="), ("lt", "<"), ("le", "<=")):
            value = getattr(item, attr, None)
            if value is not None:
                parts.append(f"{sign} {value:g}")
        length = getattr(item, "max_length", None)
        if length is not None:
            parts.append(f"at most {length} characters")
    return ", ".join(parts)


def _fields(cls: type) -> list[tuple[str, Any, Any, list[Any]]]:
    """(name, annotation, default, metadata) of a pydantic model or a dataclass."""
    if isinstance(cls, type) and issubclass(cls, BaseModel):
        out = []
        for name, info in cls.model_fields.items():
            default = info.default
            if default is PydanticUndefined:
                default = info.default_factory() if info.default_factory else "(required)"
            out.append((name, info.annotation, default, list(info.metadata)))
        return out
    hints = typing.get_type_hints(cls)
    return [(f.name, hints[f.name], f.default, []) for f in dataclasses.fields(cls)]


def _stated_unit(name: str, text: str) -> tuple[str, str]:
    """(unit, meaning) from a description ``[unit] text`` or, failing that, the key's name.
    ``[rad/s^3, load side] text``: the unit, then a qualifier kept in the meaning."""
    found = _UNIT.match(text)
    if found:
        unit, meaning = found.group(1), text[found.end():]
        if ", " in unit:
            unit, qualifier = unit.split(", ", 1)
            meaning = f"({qualifier}) {meaning}"
        return ("" if unit == "-" else unit), meaning
    for suffix, unit in NAME_UNITS.items():
        if name.endswith(suffix):
            return unit, text
    return "", text


def _loader_key_comments() -> dict[str, str]:
    """Keys the loader accepts beyond a parameter dataclass's fields, documented where
    :mod:`iso15066_report.io.campaign.campaign_params` names them: a ``#:`` comment above ``NAME = "key"``."""
    from ...io.campaign import campaign_params as loader

    out: dict[str, str] = {}
    pending: list[str] = []
    for line in inspect.getsource(loader).splitlines():
        if line.startswith("#:"):
            pending.append(line[2:].strip())
            continue
        match = re.match(r'^[A-Z_]+ = "([a-z_]+)"$', line)
        if match and pending:
            out[match.group(1)] = " ".join(pending)
        pending = []
    return out


def param_section(section: str, params: type) -> type:
    """The model the loader validates ``[section]`` with (``actuator``, ``controller``,
    ``observer``: built from ``params``, possibly with keys of its own), else ``params``."""
    from ...io.campaign import campaign_params as loader

    return getattr(loader, "_PARAM_SECTIONS", {}).get(section, params)


def _params_of(section: str, cls: type) -> type | None:
    """The parameter dataclass a loader model of ``[section]`` is built from (None: ``cls``
    is documented by itself)."""
    from ...core.actuator.model import ActuatorParams, ControllerParams
    from ...core.observers.estimators import ObserverParams

    params = {"actuator": ActuatorParams, "controller": ControllerParams,
              "observer": ObserverParams}.get(section.split(".")[0])
    return params if params is not None and params is not cls else None


def section_keys(section: str, cls: type, described_by: type | None = None) -> list[KeyDoc]:
    """Every key of ``[section]`` validated by ``cls``, documented (by ``cls`` and
    ``described_by``, the dataclass a loader model is built from). The unit column is the
    range's unit where :mod:`iso15066_report.io.ranges` bounds the key (what the loader enforces), else
    the one the description or the name states."""
    described_by = described_by or _params_of(section, cls)
    documented: dict[str, str] = {}
    classes = [*reversed(cls.__mro__), *((described_by,) if described_by else ())]
    for klass in classes:  # a base's Attributes, then the class's own
        if klass.__module__ not in ("builtins", "pydantic.main") and klass is not BaseModel:
            documented.update({k: v for k, v in docstring_attributes(klass).items() if v})
    direct, shared = _attribute_comments(described_by or cls)
    comments = {**_loader_key_comments(), **shared, **documented, **direct}
    range_section = section.split(".")[0].replace("actuators", "actuator")
    out = []
    for name, annotation, default, metadata in _fields(cls):
        if name.startswith("_"):
            continue
        stated, meaning = _stated_unit(name, comments.get(name, ""))
        allowed = _constraint_text(metadata)
        limit = RANGES.get(f"{range_section}.{name}")
        range_unit = ""
        if limit is not None:
            allowed = limit.text()
            range_unit = "" if limit.unit == "-" else limit.unit
            meaning = f"{meaning} Range: {limit.reason}." if meaning else f"Range: {limit.reason}."
        default_text = default if default == "(required)" else _default_text(default)
        out.append(KeyDoc(name, _kind(annotation), range_unit or stated, default_text, allowed,
                          meaning.strip(), stated, range_unit))
    return out


def units_by_quantity() -> dict[str, dict[str, list[str]]]:
    """quantity -> unit -> the keys (``[section] key``) given in it, over the whole file."""
    out: dict[str, dict[str, list[str]]] = {}
    for header, cls, _ in reference_sections():
        for key in section_keys(header, cls):
            if key.unit:
                quantity = QUANTITIES.get(key.unit, f"unclassified unit {key.unit}")
                out.setdefault(quantity, {}).setdefault(key.unit, []).append(
                    f"[{header}] {key.key}")
    return dict(sorted(out.items()))


def _units_table() -> list[str]:
    lines = ["## Units", "",
             "The unit of every quantity in this file, and the keys given in it. Where a "
             "quantity has more than one unit, the key's name or its row above says which "
             "(the file mixes them today; the keys are kept so existing campaigns still load).",
             "", "| quantity | unit | keys |", "|---|---|---|"]
    for quantity, units in units_by_quantity().items():
        mixed = " (mixed)" if len(units) > 1 else ""
        for unit, keys in units.items():
            lines.append(f"| {quantity}{mixed} | {unit} | " + ", ".join(
                f"`{k}`" for k in keys) + " |")
    return lines + [""]


def reference_sections() -> list[tuple[str, type, str]]:
    """The sections the reference documents, in the order of a campaign.toml.

    Returns
    -------
    list of (str, type, str)
        (header, the model or dataclass that validates it, what the section is for); nested
        tables (``application.*``, ``mapping.*``) after their section, then every other
        section :class:`~iso15066_report.io.campaign.campaign.CampaignConfig` holds.
    """
    from ...core.actuator.model import ActuatorParams, ControllerParams
    from ...io.campaign import application, campaign_sections as cs
    from ...io.recordings import mapping
    from ...core.observers.estimators import ObserverParams

    out: list[tuple[str, type, str]] = [
        ("campaign", cs.CampaignInfo, "Who ran the campaign, where, when; printed on the "
         "certificate."),
        ("device", cs.DeviceSection, "The force and pressure measuring device, its "
         "calibration and its expanded measurement uncertainty U (k = 2)."),
        ("application", application.ApplicationSection, "What the verdict is about: the "
         "application's operating speed."),
    ]
    nested = _nested_models(application.ApplicationSection, "application")
    out += nested
    out += [
        ("actuator", param_section("actuator", ActuatorParams), "One actuator's parameters, SI units (defaults: the "
         "source paper's Table 2). With several actuators, one `[actuators.NAME]` table each, "
         "the same keys."),
        ("controller", param_section("controller", ControllerParams), "The impedance controller (source paper Eq. 21)."),
        ("observer", param_section("observer", ObserverParams), "The two observers' gains and low-pass, re-run offline."),
        ("analysis", cs.AnalysisSettings, "Settings of the analysis and of the verdict."),
        ("validation", cs.ValidationSettings, "Limits used when a trial file is validated and "
         "its two clocks aligned."),
        ("contact", cs.ContactGeometry, "The impactor's contact geometry (the virtual twin's "
         "pressure maps)."),
        ("mapping", mapping.Mapping, "Where each signal is in the recordings and in which "
         "unit."),
    ]
    out += _nested_models(mapping.Mapping, "mapping")
    out.append(('trials."FILE"', cs.TrialEntry, "One table per trial file (or bag folder) "
                "that carries no metadata record of its own."))
    return out + _other_sections({h.split(".")[0].split('"')[0] for h, _, _ in out})


def _other_sections(listed: set[str]) -> list[tuple[str, type, str]]:
    """Sections :class:`~iso15066_report.io.campaign.campaign.CampaignConfig` holds that the list above does not
    name yet (a section added to the loader is documented at once), with their sub-tables."""
    from ...io.campaign.campaign import CampaignConfig

    out: list[tuple[str, type, str]] = []
    for name, hint in typing.get_type_hints(CampaignConfig).items():
        model = next((a for a in (hint, *typing.get_args(hint)) if isinstance(a, type)
                      and issubclass(a, BaseModel)), None)
        if name in listed or model is None:
            continue
        purpose = (inspect.getdoc(model) or "").split("\n\n")[0].replace("\n", " ")
        out.append((name, model, purpose))
        out += _nested_models(model, name)
    return out


def _nested_models(cls: type[BaseModel], section: str) -> list[tuple[str, type, str]]:
    """Sub-tables of ``cls``: a field that is a model, or a table of models."""
    out = []
    for name, info in cls.model_fields.items():
        annotation = info.annotation
        args = typing.get_args(annotation)
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            out.append((f"{section}.{name}", annotation, (inspect.getdoc(annotation) or "")
                        .split("\n\n")[0].replace("\n", " ")))
        elif typing.get_origin(annotation) is dict and isinstance(args[1], type) \
                and issubclass(args[1], BaseModel):
            out.append((f"{section}.{name}.NAME", args[1], (inspect.getdoc(args[1]) or "")
                        .split("\n\n")[0].replace("\n", " ")))
    return out


def reference_markdown() -> str:
    """The whole reference page as Markdown (deterministic)."""
    lines = [
        "# campaign.toml reference",
        "",
        "Generated from the code by `python3 -m iso15066_report.report.docs`; do not edit by hand "
        "(a test fails when this page is stale). Every section is optional; an unknown key "
        "is an error naming the key. Numbers must be finite TOML numbers inside the range "
        "shown (a bracket includes the bound, a parenthesis excludes it). Each key's unit is "
        "in its row; the [Units](#units) table at the end lists every quantity with its unit "
        "and shows where the file mixes units (pressure in N/cm^2 but `contact_area` in m^2, "
        "`[contact]` areas in cm^2).",
        "",
    ]
    for header, cls, purpose in reference_sections():
        lines += [f"## [{header}]", "", purpose, "",
                  "| key | type | unit | default | allowed | meaning |",
                  "|---|---|---|---|---|---|"]
        for key in section_keys(header, cls):
            lines.append("| " + " | ".join(markdown_cell(v) for v in (
                f"`{key.key}`", key.kind, key.unit, key.default, key.allowed,
                key.meaning)) + " |")
        lines.append("")
    lines += _units_table()
    return "\n".join(lines).rstrip("\n")
