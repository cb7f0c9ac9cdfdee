"""Pressure maps: reading and writing a pressure-film or sensor-matrix export.

A map is a CSV matrix of pressures in N/cm^2 (or kPa), one row per line, with its cell size in
a comment line before the numbers, as a film scanner or a sensor matrix exports it::

    # pressure map; unit = N/cm^2; cell_size_mm = 1.0
    0,0,0,0
    0,12.5,30,0
    ...

Its figures (peaks, mean, area, force) are computed by
:mod:`iso15066_report.assessment.impacts.pressure_figures`.
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import LogFormatError
from ...input_files import MAX_PRESSURE_MAP, read_regular
from ...core.standard.limits import PA_PER_N_PER_CM2

#: File-name ending of a trial's pressure map beside it (``NAME.pressure.csv``).
PRESSURE_SUFFIX = ".pressure.csv"
#: Units a map may be given in, with their factor to Pa.
UNITS = {"N/cm^2": PA_PER_N_PER_CM2, "N/cm2": PA_PER_N_PER_CM2, "kPa": 1.0e3}
#: [mm] the cell sizes a map may have: 0.05 mm is a pressure film scanned at 500 dpi, 50 mm
#: a coarse sensor matrix (cells of 1 cm^2 and more give a smoothing window of one cell); a
#: cell of 0.0008 mm made a 1 cm^2 window 12,500 cells a side (2 GB from a 5 KB file).
CELL_SIZE_RANGE_MM = (0.05, 50.0)
#: Cells a map may hold at most (a 0.1 mm scan of 20 cm x 20 cm is 2000 x 2000).
MAX_CELLS = 2048 * 2048


class PressureMapError(LogFormatError):
    """A pressure map cannot be read (message: the file, the line, what was expected)."""


@dataclass(frozen=True, eq=False)
class PressureMap:
    """A read pressure map.

    Attributes
    ----------
    file : str
        Name of the file (relative to the campaign folder where known).
    sha256 : str
        SHA-256 of its bytes (hex).
    cell_size : float
        [m] side of one square cell.
    values : ndarray
        [Pa] 2-D, finite, not negative.
    """

    file: str
    sha256: str
    cell_size: float
    values: np.ndarray


def pressure_map_path(trial_file: Path | str) -> Path:
    """The map beside a trial file: ``NAME.pressure.csv`` for ``NAME.csv`` / ``NAME.mcap``."""
    path = Path(trial_file)
    name = path.name
    for suffix in (".force.csv", ".csv", ".mcap"):
        if name.endswith(suffix):
            return path.with_name(name[: -len(suffix)] + PRESSURE_SUFFIX)
    return path.with_name(name + PRESSURE_SUFFIX)


_HEADER = re.compile(r"([A-Za-z_]+)\s*=\s*([^;,]+)")


def read_pressure_map(path: Path | str, name: str | None = None) -> PressureMap:
    """Read a pressure-map CSV (see the module docstring).

    Raises
    ------
    PressureMapError
        Unreadable file, no or bad ``unit`` / ``cell_size_mm``, a non-numeric, negative or
        non-finite cell, rows of different lengths, no rows (the message names file and line).
    """
    path = Path(path)
    label = name or path.name
    raw = read_regular(path, "the pressure map", MAX_PRESSURE_MAP, PressureMapError)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        raise PressureMapError(f"{label}: cannot read pressure map (not UTF-8 text at byte "
                               f"{error.start})") from error
    header: dict[str, str] = {}
    rows: list[list[float]] = []
    cells = 0
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            header.update((k.lower(), v.strip()) for k, v in _HEADER.findall(stripped))
            continue
        if cells + stripped.count(",") + 1 > MAX_CELLS:  # before a huge row becomes floats
            raise PressureMapError(f"{label}: more than {MAX_CELLS} cells (2048 x 2048), the "
                                   "most a pressure map may have")
        try:
            row = [float(cell) for cell in stripped.split(",")]
        except ValueError:
            raise PressureMapError(f"{label}: line {number}: expected comma-separated "
                                   "pressures (numbers)") from None
        if not all(math.isfinite(v) and v >= 0 for v in row):
            raise PressureMapError(f"{label}: line {number}: pressures must be finite and not "
                                   "negative")
        if rows and len(row) != len(rows[0]):
            raise PressureMapError(f"{label}: line {number}: {len(row)} cells, the first row "
                                   f"has {len(rows[0])}")
        rows.append(row)
        cells += len(row)
    unit = header.get("unit")
    if unit not in UNITS:
        raise PressureMapError(f"{label}: the header must name the unit (# unit = N/cm^2; "
                               f"known: {', '.join(UNITS)})")
    try:
        cell_mm = float(header.get("cell_size_mm", "nan"))
    except ValueError:
        cell_mm = math.nan
    if not (math.isfinite(cell_mm) and cell_mm > 0):
        raise PressureMapError(f"{label}: the header must give the cell size as a positive "
                               "number (# cell_size_mm = 1.0)")
    low, high = CELL_SIZE_RANGE_MM
    if not low <= cell_mm <= high:
        raise PressureMapError(f"{label}: cell_size_mm = {cell_mm:g} is outside {low:g} to "
                               f"{high:g} mm, the cell sizes of pressure films and sensor "
                               "matrices")
    if not rows:
        raise PressureMapError(f"{label}: no pressure rows")
    values = np.asarray(rows, dtype=np.float64) * UNITS[unit]
    return PressureMap(label, hashlib.sha256(raw).hexdigest(), cell_mm * 1e-3, values)


def pressure_map_text(values_n_per_cm2: np.ndarray, cell_size_mm: float, note: str = "") -> str:
    """The CSV text of a map (what :func:`read_pressure_map` reads back), values in N/cm^2
    with 3 decimals."""
    head = f"# pressure map; unit = N/cm^2; cell_size_mm = {cell_size_mm:g}"
    lines = [head + (f"; {note}" if note else "")]
    lines += [",".join(f"{v:.3f}" for v in row) for row in values_n_per_cm2]
    return "\n".join(lines) + "\n"
