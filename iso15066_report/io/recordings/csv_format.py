"""CSV pairs: ``NAME.csv`` (control loop) and ``NAME.force.csv`` (measurement device).

One header row; column names from ``[mapping.columns]``, units from ``[mapping.units]``;
``mapping.delimiter`` (``,``, ``;`` or tab) and ``mapping.decimal`` (``.`` or ``,``). Trial
metadata comes from the ``[trials]`` table of ``campaign.toml`` (CSV has no metadata record);
our writer writes no metadata. Floats are written with ``repr`` so they read back exactly.
"""

from __future__ import annotations

import io
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ...errors import LogFormatError
from .decoded import optional_signal
from .mapping import Mapping
from .trial import Trial
from .units import to_si
from .writer_common import signal_columns

if TYPE_CHECKING:
    import pandas as pd

FORCE_SUFFIX = ".force.csv"
_OPTIONAL = ("motor_velocity", "load_position", "online_estimate")


def force_csv_path(control_csv: Path) -> Path:
    """``NAME.force.csv`` next to ``NAME.csv``."""
    control_csv = Path(control_csv)
    return control_csv.with_name(control_csv.name[: -len(".csv")] + FORCE_SUFFIX)


def _text(header: list[str], columns: list[np.ndarray], mapping: Mapping) -> str:
    rows = zip(*[np.asarray(c, dtype=np.float64).tolist() for c in columns])
    lines = [mapping.delimiter.join(header)]
    for row in rows:
        cells = [repr(v) for v in row]
        if mapping.decimal == ",":
            cells = [c.replace(".", ",") for c in cells]
        lines.append(mapping.delimiter.join(cells))
    return "\n".join(lines) + "\n"


def write_csv_pair(trial: Trial, folder: Path, name: str, mapping: Mapping) -> list[Path]:
    """Write ``NAME.csv`` and ``NAME.force.csv`` (deterministic) and return both paths."""
    if mapping.units.time != "s":
        raise ValueError("the CSV writer writes times in s; use a mapping with units.time = 's'")
    values = signal_columns(trial, mapping)
    c = mapping.columns
    header = [c.time, c.motor_position, c.motor_torque]
    columns = [trial.t, values["motor_position"], values["motor_torque"]]
    for key in _OPTIONAL:
        if values[key] is not None:
            header.append(getattr(c, key))
            columns.append(values[key])
    control = Path(folder) / f"{name}.csv"
    force = Path(folder) / f"{name}{FORCE_SUFFIX}"
    control.write_text(_text(header, columns, mapping), encoding="utf-8", newline="")
    force.write_text(
        _text([c.force_time, c.force], [trial.force_t, values["force"]], mapping),
        encoding="utf-8",
        newline="",
    )
    return [control, force]


def _check_complete(path: Path, data: bytes) -> None:
    """A complete CSV ends its last row with a line end: a file cut while it was written ends
    inside a row ("0.4905,2" of "0.4905,2.731" read as 2 N passed a truncated record)."""
    if not data.strip():
        raise LogFormatError(f"{path}: empty file")
    if not data.endswith((b"\n", b"\r")):
        raise LogFormatError(
            f"{path}: the last row has no line end: the file is cut inside a row "
            "(truncated); a complete CSV ends every row with a line end"
        )


def _read_table(path: Path, data: bytes, mapping: Mapping) -> pd.DataFrame:
    import pandas as pd  # only a CSV campaign needs it (0.3 s import)

    _check_complete(path, data)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a pandas warning (mixed types, ...) rejects the file
            table = pd.read_csv(
                io.BytesIO(data),
                sep=mapping.delimiter,
                decimal=mapping.decimal,
                encoding="utf-8-sig",  # spreadsheet exports often start with a byte-order mark
                skipinitialspace=True,
            )
    except (ValueError, pd.errors.ParserError, UnicodeDecodeError, Warning) as error:
        detail = " ".join(str(error).split())  # pandas' messages span lines: one line here
        raise LogFormatError(f"{path}: not a readable CSV table ({detail})") from error
    _unique_header(path, data, mapping)
    table.columns = [str(name).strip() for name in table.columns]
    return table


def _unique_header(path: Path, data: bytes, mapping: Mapping) -> None:
    """Each column name once: pandas renames a second ``force`` to ``force.1`` and the first
    is read, whichever of the two the device meant."""
    import csv

    first = data.split(b"\n", 1)[0].decode("utf-8-sig", "replace").rstrip("\r")
    names = [name.strip() for name in next(csv.reader([first], delimiter=mapping.delimiter))]
    known = set(mapping.columns.model_dump().values())  # campaign.toml's names, not the file's
    seen: dict[str, int] = {}
    for number, name in enumerate(names, start=1):
        if name in seen:
            which = f"'{name}'" if name in known else "a name"
            raise LogFormatError(f"{path}: column {number} repeats {which} of column "
                                 f"{seen[name]} (duplicate column name): each column needs its "
                                 "own name, or the wrong one may be read")
        seen[name] = number


def _header_words(columns: Any) -> str:
    """The header for a message: names that are plain words (at most 12), the rest counted;
    a message never repeats arbitrary file content (a header row may be anything)."""
    names = [str(c) for c in columns]
    plain = [c for c in names if c.isidentifier() and len(c) <= 40][:12]
    rest = len(names) - len(plain)
    shown = ", ".join(plain) or "none"
    return f"columns: {shown}" + (f" and {rest} other" if rest else "")


def _column(path: Path, table: pd.DataFrame, name: str, required: bool) -> np.ndarray | None:
    import pandas as pd

    if name not in table.columns:
        if required:
            raise LogFormatError(f"{path}: no column '{name}' ({_header_words(table.columns)})")
        return None
    series = table[name]
    numeric = pd.to_numeric(series, errors="coerce")
    bad = numeric.isna() & series.notna()
    if bool(bad.any()):
        row = int(np.flatnonzero(bad.to_numpy())[0])
        raise LogFormatError(
            f"{path}: column '{name}' row {row + 1}: not a number"
        )
    if series.dtype.kind in "iu":
        return series.to_numpy(dtype=np.int64)
    return numeric.to_numpy(dtype=np.float64)


def decode_force_csv(force_path: Path, force_data: bytes, mapping: Mapping) -> dict[str, Any]:
    """Signals (SI) and raw times of a device-only trial: ``NAME.force.csv`` without its
    control file (the device's clock is the trial's only clock; no motor signals)."""
    c, u = mapping.columns, mapping.units
    force = _read_table(force_path, force_data, mapping)
    time = _column(force_path, force, c.force_time, True)
    return {"control_time": time, "force_time": time,
            "force": to_si(_column(force_path, force, c.force, True), u.force),
            **device_only_placeholders(time.size)}


def device_only_placeholders(n: int) -> dict[str, Any]:
    """The motor signals of a device-only trial: zeros nothing reads (``motor_signals``)."""
    return {"motor_position": np.zeros(n), "motor_torque": np.zeros(n),
            **{key: None for key in _OPTIONAL}}


def decode_csv(
    control_path: Path, control_data: bytes, force_path: Path, force_data: bytes,
    mapping: Mapping, torque_constant: float,
) -> dict[str, Any]:
    """Signals (SI) and raw times (``control_time``/``force_time``) of a CSV pair."""
    c, u = mapping.columns, mapping.units
    control = _read_table(control_path, control_data, mapping)
    force = _read_table(force_path, force_data, mapping)
    out: dict[str, Any] = {
        "control_time": _column(control_path, control, c.time, True),
        "force_time": _column(force_path, force, c.force_time, True),
        "motor_position": to_si(_column(control_path, control, c.motor_position, True), u.motor_position),
        "motor_torque": to_si(
            _column(control_path, control, c.motor_torque, True), u.motor_torque, torque_constant
        ),
        "force": to_si(_column(force_path, force, c.force, True), u.force),
    }
    for key in _OPTIONAL:
        values = _column(control_path, control, getattr(c, key), False)
        out[key] = optional_signal(None if values is None else to_si(values, getattr(u, key)))
    return out
