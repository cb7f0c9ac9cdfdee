"""The virtual twin's pressure map: what a pressure film under the impactor would show.

A flat square impactor face of area ``A`` with a rounded edge of radius ``r`` pressed into the
pad with the trial's peak contact force ``F``. The film records, per cell, the highest pressure
of the contact; the twin models its shape (not a contact-mechanics solution, a plausible
film image with the right total):

- inside the face, a uniform pressure with a concentration towards the edge, the factor
  ``1 + EDGE_CONCENTRATION exp(-d / r)`` at distance ``d`` inside the edge (a rigid flat punch
  loads its rim most);
- across the rounded edge (``0 < -d < r`` outside the flat), falling linearly to zero;
- scaled so that the map holds the force: ``sum(p) x cell area = F``.

``d`` is the signed distance to the nearer side of the square (positive inside). With
``r = 0`` the edge is sharp (no rounded band) and the concentration acts over one cell.

>>> from iso15066_report.io.campaign.campaign_sections import ContactGeometry
>>> m = contact_pressure_map(100.0, ContactGeometry(face_area_cm2=4.0, edge_radius_mm=2.0,
...                                                 cell_size_mm=1.0))
>>> round(float(m.sum()) * 0.01, 9)  # N/cm^2 x (0.1 cm)^2 per cell = the 100 N force
100.0
>>> m.shape
(28, 28)
"""

from __future__ import annotations

import math

import numpy as np

from ..io.campaign.campaign_sections import ContactGeometry

#: [-] extra pressure at the rim of the flat face relative to its centre region.
EDGE_CONCENTRATION = 0.6
#: Empty cells kept around the contact on every side.
MARGIN_CELLS = 2


def contact_pressure_map(peak_force: float, geometry: ContactGeometry) -> np.ndarray:
    """[N/cm^2] the map of a contact with ``peak_force`` [N] (see the module docstring)."""
    if not (math.isfinite(peak_force) and peak_force >= 0):
        raise ValueError(f"peak force must be finite and not negative, got {peak_force}")
    cell = geometry.cell_size_mm
    half = 5.0 * math.sqrt(geometry.face_area_cm2)  # [mm] half side of the flat face
    radius = geometry.edge_radius_mm
    cells = 2 * (math.ceil((half + radius) / cell) + MARGIN_CELLS)
    centres = (np.arange(cells) - (cells - 1) / 2.0) * cell
    inside = half - np.abs(centres)
    d = np.minimum.outer(inside, inside)  # [mm] signed distance to the nearer side
    decay = max(radius, cell)
    shape = np.where(d >= 0.0, 1.0 + EDGE_CONCENTRATION * np.exp(-d / decay), 0.0)
    if radius > 0:
        band = (d < 0.0) & (-d < radius)
        shape = np.where(band, (1.0 + EDGE_CONCENTRATION) * (1.0 + d / radius), shape)
    cell_area_cm2 = (cell / 10.0) ** 2
    total = float(shape.sum()) * cell_area_cm2
    return shape * (peak_force / total) if total > 0 else shape
