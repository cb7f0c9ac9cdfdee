"""campaign.toml's validation errors as one line: each problem named by its key (``'section.key'``),
an unknown key with the closest known one and the keys its table accepts, a bad value with what
was given and the reason of its physical range (:mod:`.ranges`).
"""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from ..ranges import reason_suffix


def _known_keys(model: type[BaseModel] | None, loc: tuple[Any, ...]) -> list[str]:
    """The keys a table at ``loc`` (the unknown key's location within ``model``, its last
    part the unknown key) accepts: the fields of the (nested) model it belongs to."""
    for part in loc[:-1]:
        if model is None:
            return []
        info = model.model_fields.get(str(part))
        kind = None if info is None else info.annotation
        model = kind if isinstance(kind, type) and issubclass(kind, BaseModel) else None
    return [] if model is None else list(model.model_fields)


def unknown_key_message(key: str, unknown: str, known: list[str]) -> str:
    """``unknown key 'mapping.laod_joint' (did you mean 'load_joint'?; known keys: ...)``.

    >>> unknown_key_message("mapping.laod_joint", "laod_joint", ["load_joint", "motor_joint"])
    "unknown key 'mapping.laod_joint' (did you mean 'load_joint'?; known keys: load_joint, motor_joint)"
    """
    if not known:
        return f"unknown key '{key}'"
    close = difflib.get_close_matches(unknown, known, n=1, cutoff=0.6)
    hint = f"did you mean '{close[0]}'?; " if close else ""
    return f"unknown key '{key}' ({hint}known keys: {', '.join(known)})"


def format_validation_error(path: Path | str, section: str, error: ValidationError,
                            model: type[BaseModel] | None = None) -> str:
    """One line naming every problem of ``error`` by its campaign.toml key: an unknown key with
    the keys ``model`` accepts there (and the closest), a bad value with what was given and
    the reason of its range."""
    problems = []
    for item in error.errors():
        where = ".".join(str(part) for part in item["loc"])
        key = f"{section}.{where}" if where else section
        if item["type"] == "extra_forbidden":
            problems.append(unknown_key_message(key, str(item["loc"][-1]),
                                                _known_keys(model, tuple(item["loc"]))))
        else:
            got = item.get("input")
            shown = repr(got) if len(repr(got)) <= 80 else repr(got)[:77] + "..."
            where_section, _, field_name = key.rpartition(".")
            problems.append(f"'{key}': {item['msg']} (got {shown})"
                            + reason_suffix(where_section, field_name))
    return f"{path}: " + "; ".join(problems)
