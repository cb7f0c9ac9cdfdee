"""The ``campaign.toml`` reference, generated from the models that validate the file.

Every key of every section is listed with its type, unit, default, allowed range and meaning,
read from the code itself: the pydantic models of :mod:`..logs.campaign_sections`,
:mod:`..logs.application` and :mod:`..logs.mapping`, the parameter dataclasses (actuator,
controller, observer) and the physical ranges of :mod:`..logs.ranges` with their reasons. The
meaning of a key is its ``#:`` comment in the class body or its entry in the class docstring's
``Attributes`` section (the convention Sphinx autodoc reads). ``python3 -m iso15066_report.docs``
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

from ..logs.ranges import RANGES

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


def _attribute_comments(cls: type) -> dict[str, str]:
    """``#:`` comments directly above each ``name: type`` line of ``cls`` and its bases."""
    out: dict[str, str] = {}
    for klass in reversed(cls.__mro__):
        if klass.__module__ in ("builtins", "pydantic.main") or klass is BaseModel:
            continue
        try:
            lines = inspect.getsource(klass).splitlines()
        except (OSError, TypeError):
            continue
        pending: list[str] = []
        for line in lines:
            text = line.strip()
            if text.startswith("#:"):
                pending.append(text[2:].strip())
                continue
            match = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)\s*:", text)
            if match and pending:
                out[match.group(1)] = " ".join(pending)
            pending = []
    return out


def _docstring_attributes(cls: type) -> dict[str, str]:
    """The numpy-style ``Attributes`` section of ``cls``'s docstring: name -> text."""
    doc = inspect.getdoc(cls) or ""
    if "Attributes\n" not in doc:
        return {}
    body = doc.split("Attributes\n", 1)[1].split("\n", 1)[1]  # skip the ---- line
    out: dict[str, str] = {}
    names: list[str] = []
    for line in body.splitlines():
        if line and not line.startswith(" "):
            if re.match(r"^[A-Z][a-z]+\n?$", line) or line.startswith("---"):
                break
            names = [n.strip() for n in line.split(":", 1)[0].split(",")]
            for name in names:
                out[name] = ""
        elif line.strip() and names:
            for name in names:
                out[name] = (out[name] + " " + line.strip()).strip()
    return out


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


def section_keys(section: str, cls: type) -> list[KeyDoc]:
    """Every key of ``[section]`` validated by ``cls``, documented."""
    comments = {**_docstring_attributes(cls), **_attribute_comments(cls)}
    range_section = section.split(".")[0].replace("actuators", "actuator")
    out = []
    for name, annotation, default, metadata in _fields(cls):
        if name.startswith("_"):
            continue
        meaning = comments.get(name, "")
        unit = ""
        found = _UNIT.match(meaning)
        if found:
            unit, meaning = found.group(1), meaning[found.end():]
        allowed = _constraint_text(metadata)
        limit = RANGES.get(f"{range_section}.{name}")
        if limit is not None:
            allowed = limit.text()
            unit = unit or ("" if limit.unit == "-" else limit.unit)
            meaning = f"{meaning} Range: {limit.reason}." if meaning else f"Range: {limit.reason}."
        if unit == "-":
            unit = ""
        default_text = default if default == "(required)" else _default_text(default)
        out.append(KeyDoc(name, _kind(annotation), unit, default_text, allowed,
                          meaning.strip()))
    return out


def _sections() -> list[tuple[str, type, str]]:
    """(header, model, what the section is for), in the order of a campaign.toml."""
    from ..actuator.model import ActuatorParams, ControllerParams
    from ..logs import application, campaign_sections as cs, mapping
    from ..observers.estimators import ObserverParams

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
        ("actuator", ActuatorParams, "One actuator's parameters, SI units (defaults: the "
         "source paper's Table 2). With several actuators, one `[actuators.NAME]` table each, "
         "the same keys."),
        ("controller", ControllerParams, "The impedance controller (source paper Eq. 21)."),
        ("observer", ObserverParams, "The two observers' gains and low-pass, re-run offline."),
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


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def reference_markdown() -> str:
    """The whole reference page as Markdown (deterministic)."""
    lines = [
        "# campaign.toml reference",
        "",
        "Generated from the code by `python3 -m iso15066_report.docs`; do not edit by hand "
        "(a test fails when this page is stale). Every section is optional; an unknown key "
        "is an error naming the key. Numbers must be finite TOML numbers inside the range "
        "shown (a bracket includes the bound, a parenthesis excludes it). Units: SI inside "
        "the analysis; a key whose unit is not SI says it in its name (`speed_rpm`, "
        "`force_uncertainty_N`, `cell_size_mm`).",
        "",
    ]
    for header, cls, purpose in _sections():
        lines += [f"## [{header}]", "", purpose, "",
                  "| key | type | unit | default | allowed | meaning |",
                  "|---|---|---|---|---|---|"]
        for key in section_keys(header, cls):
            lines.append("| " + " | ".join(_cell(v) for v in (
                f"`{key.key}`", key.kind, key.unit, key.default, key.allowed,
                key.meaning)) + " |")
        lines.append("")
    return "\n".join(lines)
