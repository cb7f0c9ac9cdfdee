"""``[mapping] force_field``: a dotted path to the number in a message that is the contact force.

A path names fields from the message's top level down, ``.``-separated; an element of an array
or sequence is selected with ``[index]`` (0-based), and a leading ``-`` flips the sign
(compression positive)::

    wrench.force.x            geometry_msgs/msg/WrenchStamped
    vector.z                  geometry_msgs/msg/Vector3Stamped
    data                      std_msgs/msg/Float64
    -data[2]                  std_msgs/msg/Float64MultiArray, third element, sign flipped
    wrench.torque.z           a torque [N m]: needs [mapping] force_lever_arm (see below)

The same path walks the objects of a JSON-encoded MCAP message. It must end on a single
number: a missing field, a string, a bool, a nested message or a whole array is an error
naming the fields that exist where the path stopped (:mod:`.cdr_field` for ROS 2 schemas,
:func:`json_value` for JSON objects).

Torque fields. A path with a segment naming a torque (``torque``, ``moment``, ``effort``)
reads N m, not N: it is accepted only with ``[mapping] force_lever_arm`` l [m], and the force
is ``torque / l``. That is the force component perpendicular to the lever at distance l from
the torque axis; a contact force inclined to the lever, or applied nearer the axis, is larger
than ``torque / l``, so the rule is stated in the report's settings appendix and the reading
keeps being cross-checked against the observers' estimate (a wrong lever arm shows there as a
consistent factor). A force path (a segment naming ``force``) with a lever arm is a
contradiction and an error; any other path with a lever arm is read as a torque, as declared.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

TORQUE_WORDS = ("torque", "moment", "effort")
"""Path segments (case-insensitive substrings) that say the field is a torque [N m]."""

_SEGMENT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)")
_INDEX = re.compile(r"\[(\d+)\]")

MAX_PATH_CHARS = 200


@dataclass(frozen=True)
class FieldPath:
    """A parsed ``force_field``.

    Attributes
    ----------
    text : str
        As written (without the sign).
    parts : tuple of str or int
        Field names and element indices in order: ``"a[1].b"`` -> ``("a", 1, "b")``.
    negate : bool
        A leading ``-``: the force is minus the field's value.
    """

    text: str
    parts: tuple[str | int, ...]
    negate: bool = False

    @property
    def names(self) -> tuple[str, ...]:
        """The field names of the path (indices left out)."""
        return tuple(p for p in self.parts if isinstance(p, str))

    @property
    def is_torque(self) -> bool:
        """A segment names a torque (:data:`TORQUE_WORDS`)."""
        return any(word in name.lower() for name in self.names for word in TORQUE_WORDS)

    @property
    def is_force(self) -> bool:
        """A segment names a force."""
        return any("force" in name.lower() for name in self.names)

    def __str__(self) -> str:
        return ("-" if self.negate else "") + self.text


def parse_field_path(text: str) -> FieldPath:
    """Parse ``"wrench.force.x"``, ``"-data[2]"`` (``ValueError`` naming what is wrong).

    >>> parse_field_path("-a[1].b").parts
    ('a', 1, 'b')
    """
    if not isinstance(text, str) or not text.strip():
        raise ValueError("must be a field path such as 'wrench.force.x'")
    if len(text) > MAX_PATH_CHARS:
        raise ValueError(f"longer than {MAX_PATH_CHARS} characters")
    body = text.strip()
    negate = body.startswith("-")
    if negate:
        body = body[1:]
    parts: list[str | int] = []
    for segment in body.split("."):
        match = _SEGMENT.fullmatch(segment)
        if match is None:
            raise ValueError(
                f"{text!r} is not a field path: segment {segment!r} must be a field name "
                "(letters, digits, '_') optionally followed by [index], e.g. 'wrench.force.x' "
                "or 'data[0]'"
            )
        parts.append(match.group(1))
        parts.extend(int(index) for index in _INDEX.findall(match.group(2)))
    return FieldPath(body, tuple(parts), negate)


def axis_path(axis: str) -> FieldPath:
    """The path ``[mapping] force_axis`` means: ``"-y"`` -> ``-wrench.force.y`` (not ``norm``)."""
    return parse_field_path(f"{'-' if axis.startswith('-') else ''}wrench.force.{axis[-1]}")


def render_parts(parts: tuple[str | int, ...]) -> str:
    """``("a", 1, "b")`` -> ``"a[1].b"`` (the top level: ``"the message"``)."""
    text = ""
    for part in parts:
        text += f"[{part}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text or "the message"


class FieldPathError(ValueError):
    """The path does not lead to one number (the message says where it stopped and why)."""


def _kind(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        return f"an array of {len(value)}"
    if value is None:
        return "null"
    return type(value).__name__


def json_value(obj: Any, path: FieldPath) -> Any:
    """The value at ``path`` in the JSON object ``obj`` (``FieldPathError`` when there is none).

    >>> json_value({"wrench": {"force": {"x": 1.5}}}, parse_field_path("wrench.force.x"))
    1.5
    """
    value = obj
    for depth, part in enumerate(path.parts):
        where = render_parts(path.parts[:depth])
        if isinstance(part, int):
            if not isinstance(value, list):
                raise FieldPathError(f"{where} is {_kind(value)}, not an array: no element [{part}]")
            if part >= len(value):
                raise FieldPathError(f"{where} has {len(value)} elements: no element [{part}]")
            value = value[part]
            continue
        if not isinstance(value, dict):
            raise FieldPathError(f"{where} is {_kind(value)}, not an object: no field '{part}'")
        if part not in value:
            fields = ", ".join(f"{k} ({_kind(v)})" for k, v in value.items()) or "none"
            raise FieldPathError(f"{where} has no field '{part}' (fields there: {fields})")
        value = value[part]
    return value


def check_json_number(value: Any, path: FieldPath) -> None:
    """``FieldPathError`` unless ``value`` (the first message's) is one number (or null)."""
    if value is None or (isinstance(value, (int, float)) and not isinstance(value, bool)):
        return
    hint = ""
    if isinstance(value, dict):
        hint = f"; name one of its fields: {', '.join(value) or 'none'}"
    elif isinstance(value, list):
        hint = f"; name one element, e.g. '{path.text}[0]'"
    raise FieldPathError(f"{path.text} is {_kind(value)}, not a number{hint}")


__all__ = ["FieldPath", "FieldPathError", "TORQUE_WORDS", "axis_path", "check_json_number",
           "json_value", "parse_field_path", "render_parts"]
