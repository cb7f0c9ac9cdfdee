"""A pressure map's figures: the peaks, the mean over the contact area, the area and the force.

From a map read by :func:`~iso15066_report.io.recordings.pressure_map.read_pressure_map`
(:func:`pressure_map_figures`):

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
>>> from iso15066_report.io.recordings.pressure_map import PressureMap
>>> m = PressureMap("m.csv", "", 5e-3, np.array([[0, 0, 0], [0, 40e4, 20e4], [0, 20e4, 0]]))
>>> f = pressure_map_figures(m)
>>> f.raw_peak / 1e4, f.smoothed_peak / 1e4, round(f.mean_pressure / 1e4, 3), f.smoothing_area
(40.0, 20.0, 26.667, 0.0001)
"""

from __future__ import annotations

import math

import numpy as np

from ...defaults import PRESSURE_SMOOTHING_AREA
from ...io.recordings.pressure_map import PressureMap
from ..record import PressureHeatMap, PressureMapResult
from ...core.standard.limits import PA_PER_N_PER_CM2

#: Cells per side a heat map keeps at most (block maxima beyond; JSON size).
HEAT_MAP_CELLS = 48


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
