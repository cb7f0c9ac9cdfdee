"""Pressure maps: reading a pressure-film or sensor-matrix export and its three figures.

A map is a CSV matrix of pressures in N/cm^2 (or kPa), one row per line, with its cell size in
a comment line before the numbers, as a film scanner or a sensor matrix exports it::

    # pressure map; unit = N/cm^2; cell_size_mm = 1.0
    0,0,0,0
    0,12.5,30,0
    ...

From it (:func:`pressure_map_figures`):

- raw peak: the highest single cell [Pa];
- smoothed peak: the highest mean over a square window of about 1 cm^2 (``n`` cells per side,
  ``n = round(1 cm / cell)``, at least 1), sliding over every position; ISO/TS 15066's
  pressure limits come from a 1.4 cm x 1.4 cm flat probe, so a single small cell is not what
  they describe, and the smoothed peak is what the verdict compares (the raw peak is printed
  beside it);
- mean pressure over the contact area (cells above zero) and the contact area itself;
- the force the map holds, sum of pressure x cell area (compare the device's peak force).

A map records the highest pressure each cell saw during the whole contact (a film does), so
the same peak is compared with the quasi-static limit when the contact lasted beyond 0.5 s:
the conservative reading, said so in the report.

>>> import numpy as np
>>> m = PressureMap("m.csv", "", 5e-3, np.array([[0, 0, 0], [0, 40e4, 20e4], [0, 20e4, 0]]))
>>> f = pressure_map_figures(m)
>>> f.raw_peak / 1e4, f.smoothed_peak / 1e4, round(f.mean_pressure / 1e4, 3), f.smoothing_area
(40.0, 20.0, 26.667, 0.0001)
"""

from __future__ import annotations

import hashlib
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..record import PressureHeatMap, PressureMapResult
from ..defaults import PRESSURE_SMOOTHING_AREA
from ..errors import LogFormatError
from ..input_files import MAX_PRESSURE_MAP, read_regular
from ..standard.limits import PA_PER_N_PER_CM2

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
#: Cells per side a heat map keeps at most (block maxima beyond; JSON size).
HEAT_MAP_CELLS = 48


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


def window_cells(cell_size: float, area: float = PRESSURE_SMOOTHING_AREA) -> int:
    """Cells per side of the square smoothing window closest to ``area`` [m^2] (at least 1).

    >>> window_cells(1e-3), window_cells(5e-3), window_cells(2.54e-3), window_cells(20e-3)
    (10, 2, 4, 1)
    """
    return max(1, round(math.sqrt(area) / cell_size))


def smoothed_peak(values: np.ndarray, n: int) -> float:
    """Highest mean over every ``n`` x ``n`` window (the map padded with zeros when smaller:
    no pressure outside it), by a summed-area table.

    >>> smoothed_peak(np.array([[1.0, 2.0], [3.0, 4.0]]), 2), smoothed_peak(np.eye(2), 3)
    (2.5, 0.2222222222222222)
    """
    rows, cols = values.shape
    padded = np.zeros((max(rows, n), max(cols, n)))
    padded[:rows, :cols] = values
    table = np.zeros((padded.shape[0] + 1, padded.shape[1] + 1))
    table[1:, 1:] = padded.cumsum(axis=0).cumsum(axis=1)
    sums = table[n:, n:] - table[:-n, n:] - table[n:, :-n] + table[:-n, :-n]
    return float(sums.max() / (n * n))


def pressure_map_figures(pressure_map: PressureMap,
                         smoothing_area: float = PRESSURE_SMOOTHING_AREA) -> PressureMapResult:
    """Raw peak, smoothed peak, mean over the contact area, contact area and force of a map."""
    values = pressure_map.values
    cell = pressure_map.cell_size
    n = window_cells(cell, smoothing_area)
    contact = values > 0.0
    cells = int(contact.sum())
    return PressureMapResult(
        file=pressure_map.file, sha256=pressure_map.sha256, cell_size=cell,
        shape=tuple(int(v) for v in values.shape),
        raw_peak=float(values.max()),
        smoothed_peak=smoothed_peak(values, n),
        smoothing_area=(n * cell) ** 2,
        mean_pressure=float(values[contact].mean()) if cells else 0.0,
        contact_area=cells * cell * cell,
        force=float(values.sum()) * cell * cell,
    )


def heat_map(trial_id: str, pressure_map: PressureMap,
             max_cells: int = HEAT_MAP_CELLS) -> PressureHeatMap:
    """The map in N/cm^2 for the region page, block maxima when larger than ``max_cells``."""
    values = pressure_map.values / PA_PER_N_PER_CM2
    step = max(1, math.ceil(max(values.shape) / max_cells))
    if step > 1:
        rows = math.ceil(values.shape[0] / step) * step
        cols = math.ceil(values.shape[1] / step) * step
        padded = np.zeros((rows, cols))
        padded[: values.shape[0], : values.shape[1]] = values
        values = padded.reshape(rows // step, step, cols // step, step).max(axis=(1, 3))
    return PressureHeatMap(trial_id, pressure_map.cell_size * step,
                           tuple(tuple(float(v) for v in row) for row in values), step)


def pressure_map_text(values_n_per_cm2: np.ndarray, cell_size_mm: float, note: str = "") -> str:
    """The CSV text of a map (what :func:`read_pressure_map` reads back), values in N/cm^2
    with 3 decimals."""
    head = f"# pressure map; unit = N/cm^2; cell_size_mm = {cell_size_mm:g}"
    lines = [head + (f"; {note}" if note else "")]
    lines += [",".join(f"{v:.3f}" for v in row) for row in values_n_per_cm2]
    return "\n".join(lines) + "\n"
