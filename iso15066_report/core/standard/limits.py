"""The biomechanical limits table: body regions, their locations and limits, from a data file.

The package ships ISO/TS 15066:2016 Annex A as ``data/iso_ts_15066_2016.toml`` (Table A.2:
29 body locations with quasi-static force and pressure; Table A.3: effective spring constant K
and effective mass m_H of the 12 body regions; the transient multiplier), every row citing the
table and row it reproduces. A lab passes its own table in the same format (``--limits FILE``,
``[analysis] limits``) for a newer edition or a stricter company rule;
:func:`~.limits_file.load_limits` validates it (every region present, the units named, positive
finite values, unknown keys rejected) and a bad file is a :class:`LimitsFileError` naming the
file and the row. This module holds the table's types and the standard's fixed keys;
:mod:`.limits_file` reads and validates a file into them.

Inside, everything is SI (N, N/m, kg, Pa); the file keeps the standard's units (N, N/cm^2,
N/mm, kg), named in its keys and in its ``[edition]`` table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...errors import ReportError, UnknownBodyRegionError

#: Pa per N/cm^2
PA_PER_N_PER_CM2 = 1.0e4
#: N/m per N/mm
N_PER_M_PER_N_PER_MM = 1.0e3
#: The package's own table (inside the package, so it ships in the wheel).
DEFAULT_LIMITS_FILE = "iso_ts_15066_2016.toml"
#: [-] the range a limits file's transient multiplier may take. 1: no transient allowance (a
#: stricter rule); 2: ISO/TS 15066:2016 Table A.2's transient columns (P_T = F_T = 2 x the
#: quasi-static value), the largest the standard's biomechanical data support. A larger one
#: would pass transient contacts the standard does not allow, which neither a stricter company
#: rule nor the later edition (ISO 10218-2:2025, which took in these values) does, so it is
#: far more likely a typing error (20 for 2.0) than a rule.
TRANSIENT_MULTIPLIER_RANGE = (1.0, 2.0)

#: The 12 body regions of ISO/TS 15066 Annex A (canonical keys, head to feet): a limits file
#: must give every one of them.
REGION_KEYS = (
    "skull_and_forehead", "face", "neck", "back_and_shoulders", "chest", "abdomen", "pelvis",
    "upper_arms_and_elbow_joints", "lower_arms_and_wrist_joints", "hands_and_fingers",
    "thighs_and_knees", "lower_legs",
)
#: The regions where ISO/TS 15066 does not permit transient contact (skull and forehead,
#: face): ``transient_contact_advised_against`` is true for them in every limits file.
HEAD_REGION_KEYS = ("skull_and_forehead", "face")
class LimitsFileError(ReportError, ValueError):
    """A limits table file is unreadable, not TOML, or has a missing, unknown or bad value
    (the message names the file and the row)."""


@dataclass(frozen=True)
class BodyArea:
    """One body location of ISO/TS 15066 Table A.2 with its limits.

    Attributes
    ----------
    number : int
        The location's number in ISO/TS 15066 Figure A.1 / Table A.2 (1 to 29).
    name : str
        The location's name in the standard (``"Sternum"``).
    quasi_static_pressure_limit : float
        [Pa] maximum permissible pressure for quasi-static contact.
    transient_pressure_limit : float
        [Pa] maximum permissible pressure for transient contact (transient multiplier x).
    quasi_static_force_limit : float
        [N] maximum permissible force for quasi-static contact (Table A.2 gives it per region).
    transient_force_limit : float
        [N] transient multiplier x the quasi-static force.
    source : str
        Table and row the values reproduce.
    """

    #: Unknown keys are errors when a record carrying it is read back from JSON.
    __pydantic_config__ = {"extra": "forbid"}

    number: int
    name: str
    quasi_static_pressure_limit: float
    transient_pressure_limit: float
    quasi_static_force_limit: float = math.inf
    transient_force_limit: float = math.inf
    source: str = ""

    @property
    def quasi_static_pressure_n_per_cm2(self) -> float:
        """[N/cm^2] the quasi-static pressure limit in the standard's unit."""
        return self.quasi_static_pressure_limit / PA_PER_N_PER_CM2


@dataclass(frozen=True)
class BodyRegion:
    """One body region of ISO/TS 15066 Annex A.

    Attributes
    ----------
    key : str
        Canonical key, snake case (``"abdomen"``); what logs and ``campaign.toml`` store.
    name : str
        Name as printed in the standard (``"Abdomen"``).
    quasi_static_force_limit : float
        [N] maximum permissible force for quasi-static contact (Table A.2): the lowest of the
        region's locations.
    transient_force_limit : float
        [N] the transient multiplier times the quasi-static limit (seed Table 1).
    spring_constant : float
        [N/m] effective spring constant K of the region (Table A.3); the PRMS spring.
    human_mass : float
        [kg] effective mass of the human body region m_H (Table A.3).
    transient_contact_advised_against : bool
        True where the standard does not permit transient contact at all (skull, forehead and
        face; Table A.2 gives no transient value there): the report says so, and the
        permissible speed is judged against the quasi-static limit by default.
    areas : tuple of BodyArea
        The region's locations with their limits (Table A.2).
    source : str
        Table and row the region's values reproduce.
    """

    #: Unknown keys are errors when a record carrying it is read back from JSON.
    __pydantic_config__ = {"extra": "forbid"}

    key: str
    name: str
    quasi_static_force_limit: float
    transient_force_limit: float
    spring_constant: float
    human_mass: float
    transient_contact_advised_against: bool
    areas: tuple[BodyArea, ...]
    source: str = ""

    @property
    def spring_constant_n_per_mm(self) -> float:
        """[N/mm] the spring constant in the standard's unit."""
        return self.spring_constant / N_PER_M_PER_N_PER_MM

    def area(self, name_or_number: str | int) -> BodyArea:
        """The location by its Table A.2 number (int or digits) or (case-insensitive) name."""
        wanted = name_or_number
        if isinstance(wanted, str) and wanted.strip().isdigit():
            wanted = int(wanted.strip())
        for candidate in self.areas:
            if candidate.number == wanted or (
                isinstance(wanted, str) and candidate.name.lower() == wanted.strip().lower()
            ):
                return candidate
        known = ", ".join(f"{a.number} {a.name}" for a in self.areas) or "none"
        raise UnknownBodyRegionError(
            f"body region {self.key!r} has no location {name_or_number!r}; its locations: {known}"
        )

    def most_conservative_area(self) -> BodyArea:
        """The location with the lowest quasi-static pressure limit (then the lowest force,
        then the lowest number): the one a trial that names no location is judged against."""
        return min(self.areas, key=lambda a: (a.quasi_static_pressure_limit,
                                              a.quasi_static_force_limit, a.number))


@dataclass(frozen=True)
class LimitsTable:
    """A validated limits table (picklable, so it travels to worker processes).

    Attributes
    ----------
    edition : str
        The edition the values come from (``"ISO/TS 15066:2016"``), printed in the report.
    title : str
        Free text describing the table.
    file : str
        The file's name (the package's own, or the lab's as given).
    sha256 : str
        SHA-256 of the file's bytes (hex), printed in the report.
    transient_multiplier : float
        [-] transient limit / quasi-static limit, forces and pressures.
    regions : tuple of BodyRegion
        The 12 regions, head to feet.
    """

    edition: str
    title: str
    file: str
    sha256: str
    transient_multiplier: float
    regions: tuple[BodyRegion, ...]

    def region(self, key: str) -> BodyRegion:
        """The region with canonical ``key`` (see :func:`iso15066_report.core.standard.iso.region_key`)."""
        for region in self.regions:
            if region.key == key:
                return region
        raise UnknownBodyRegionError(
            f"unknown body region {key!r}; known regions: {', '.join(REGION_KEYS)}")
