"""The MCAP metadata record ``iso15066``: trial metadata and parameters as ``str -> str``.

Keys: the :class:`TrialMeta` fields except ``source_file`` and ``sha256`` (filled by the
reader; ``actuator``, the actuator's name, only when it has one), ``time_origin_ns`` (the log time of ``t = 0``), ``format_version``, and
``actuator.<field>`` / ``controller.<field>`` for the parameter classes. Floats are written
with ``repr`` (exact round trip); ``None`` is the empty string.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ...core.actuator.model import ActuatorParams, ControllerParams
from .trial import TrialMeta

METADATA_NAME = "iso15066"
FORMAT_VERSION = "1"

#: The :class:`TrialMeta` fields an ``iso15066`` record stores, by name (all but the file's
#: name and hash, which describe the file, not the trial).
RECORD_FIELDS = {
    f.name: f for f in dataclasses.fields(TrialMeta) if f.name not in ("source_file", "sha256")
}


def _to_text(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def metadata_record(
    meta: TrialMeta,
    time_origin_ns: int,
    actuator: ActuatorParams | None = None,
    controller: ControllerParams | None = None,
) -> dict[str, str]:
    """The ``iso15066`` metadata of a trial (sorted keys, so the bytes are deterministic)."""
    # an unnamed actuator, an implicit contact point: no key (older files stay byte-equal)
    record = {name: _to_text(getattr(meta, name)) for name in RECORD_FIELDS
              if name not in ("actuator", "contact_point") or getattr(meta, name) is not None}
    record["time_origin_ns"] = str(int(time_origin_ns))
    record["format_version"] = FORMAT_VERSION
    for prefix, params in (("actuator", actuator), ("controller", controller)):
        if params is not None:
            for f in dataclasses.fields(params):
                record[f"{prefix}.{f.name}"] = _to_text(getattr(params, f.name))
    return dict(sorted(record.items()))


def _parse(kind: Any, text: str) -> Any:
    kind_text = str(kind)
    if text == "":
        if "None" in kind_text:
            return None
        raise ValueError("empty value")
    if kind_text.startswith("int | str"):  # a Table A.2 location: its number or its name
        return int(text) if text.strip().isdigit() else text
    if kind_text.startswith("int") or kind is int:
        return int(text)
    if kind_text.startswith("float") or kind is float:
        value = float(text)
        return value
    return text


def meta_from_record(record: dict[str, str], default_trial_id: str) -> TrialMeta:
    """:class:`TrialMeta` from an ``iso15066`` record; raises ``ValueError`` naming the key."""
    values: dict[str, Any] = {}
    for name, f in RECORD_FIELDS.items():
        if name not in record:
            if f.default is dataclasses.MISSING:
                if name == "trial_id":
                    values[name] = default_trial_id
                    continue
                raise ValueError(f"metadata 'iso15066' has no key {name!r}")
            continue
        try:
            values[name] = _parse(f.type, record[name])
        except ValueError as error:
            raise ValueError(f"metadata key {name!r}: bad value {record[name]!r}") from error
    return TrialMeta(**values)


def params_from_record(record: dict[str, str], prefix: str, cls: type) -> Any | None:
    """The parameter object stored under ``prefix.`` in ``record`` (None when absent)."""
    keys = {k[len(prefix) + 1 :]: v for k, v in record.items() if k.startswith(prefix + ".")}
    if not keys:
        return None
    known = {f.name: f for f in dataclasses.fields(cls)}
    values: dict[str, Any] = {}
    for name, text in keys.items():
        if name in known:  # keys of newer parameter versions are ignored
            try:
                values[name] = _parse(known[name].type, text)
            except ValueError as error:
                raise ValueError(
                    f"'{METADATA_NAME}' metadata record: key '{prefix}.{name}': bad value {text!r}"
                ) from error
    return cls(**values)


def time_origin_from_record(record: dict[str, str]) -> int | None:
    """[ns] log time of ``t = 0`` stored by our writer (None for foreign files)."""
    text = record.get("time_origin_ns", "")
    return int(text) if text else None
