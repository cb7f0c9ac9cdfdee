"""The biomechanical limits table: body regions, their locations and limits, from a data file.

The package ships ISO/TS 15066:2016 Annex A as ``data/iso_ts_15066_2016.toml`` (Table A.2:
29 body locations with quasi-static force and pressure; Table A.3: effective spring constant K
and effective mass m_H of the 12 body regions; the transient multiplier), every row citing the
table and row it reproduces. A lab passes its own table in the same format (``--limits FILE``,
``[analysis] limits``) for a newer edition or a stricter company rule; :func:`load_limits`
validates it (every region present, the units named, positive finite values, unknown keys
rejected) and a bad file is a :class:`LimitsFileError` naming the file and the row.

Inside, everything is SI (N, N/m, kg, Pa); the file keeps the standard's units (N, N/cm^2,
N/mm, kg), named in its keys and in its ``[edition]`` table.

Examples
--------
>>> table = default_limits()
>>> table.edition, len(table.regions), sum(len(r.areas) for r in table.regions)
('ISO/TS 15066:2016', 12, 29)
>>> chest = table.region("chest")
>>> chest.most_conservative_area().name, chest.most_conservative_area().quasi_static_pressure_limit
('Sternum', 1200000.0)
"""

from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import ReportError, UnknownBodyRegionError
from ..input_files import MAX_TEXT_FILE, read_regular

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
_UNITS = {"force_unit": "N", "pressure_unit": "N/cm^2", "spring_constant_unit": "N/mm",
          "mass_unit": "kg"}
_EDITION_KEYS = {"name", "title", "transient_multiplier", "transient_multiplier_source",
                 *_UNITS}
_REGION_KEYS = {"key", "name", "spring_constant_N_per_mm", "effective_mass_kg",
                "transient_contact_advised_against", "source", "checked"}
_LOCATION_KEYS = {"number", "region", "name", "quasi_static_force_N",
                  "quasi_static_pressure_N_per_cm2", "source", "checked"}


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
        """The region with canonical ``key`` (see :func:`iso15066_report.standard.iso.region_key`)."""
        for region in self.regions:
            if region.key == key:
                return region
        raise UnknownBodyRegionError(
            f"unknown body region {key!r}; known regions: {', '.join(REGION_KEYS)}")


def _positive(value: Any, where: str, key: str, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value <= 0:
        raise LimitsFileError(f"{path}: {where}: {key!r} must be a positive number, got {value!r}")
    return float(value)


def _text(value: Any, where: str, key: str, path: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise LimitsFileError(f"{path}: {where}: {key!r} must be a non-empty string, got {value!r}")
    return value


def _keys(row: Any, allowed: set[str], required: set[str], where: str, path: str) -> None:
    if not isinstance(row, dict):
        raise LimitsFileError(f"{path}: {where} must be a table")
    unknown = sorted(set(row) - allowed)
    if unknown:
        raise LimitsFileError(f"{path}: {where}: unknown key {', '.join(map(repr, unknown))}; "
                              f"known: {', '.join(sorted(allowed))}")
    missing = sorted(required - set(row))
    if missing:
        raise LimitsFileError(f"{path}: {where}: missing key {', '.join(map(repr, missing))}")


def limits_from_dict(data: dict[str, Any], *, file: str, sha256: str) -> LimitsTable:
    """Validate a parsed limits file into a :class:`LimitsTable` (see the module docstring).

    Rows are named in errors as ``region 5 ('chest')`` and ``location 12 ('Deltoid muscle')``
    (1-based position in the file, then what the row says it is).
    """
    path = file
    unknown = sorted(set(data) - {"edition", "region", "location"})
    if unknown:
        raise LimitsFileError(f"{path}: unknown table {', '.join(map(repr, unknown))}; "
                              "known: edition, region, location")
    edition = data.get("edition")
    _keys(edition, _EDITION_KEYS, {"name", "transient_multiplier", *_UNITS}, "[edition]", path)
    assert isinstance(edition, dict)
    for key, unit in _UNITS.items():
        if edition[key] != unit:
            raise LimitsFileError(f"{path}: [edition]: {key!r} must be {unit!r} (the unit the "
                                  f"keys are named for), got {edition[key]!r}")
    multiplier = _positive(edition["transient_multiplier"], "[edition]", "transient_multiplier",
                           path)
    low, high = TRANSIENT_MULTIPLIER_RANGE
    if multiplier < low:
        raise LimitsFileError(f"{path}: [edition]: 'transient_multiplier' must be at least "
                              f"{low:g} (a transient limit below the quasi-static one), got "
                              f"{multiplier}")
    if multiplier > high:
        raise LimitsFileError(f"{path}: [edition]: 'transient_multiplier' must be at most "
                              f"{high:g} (ISO/TS 15066:2016 Table A.2: transient = 2 x "
                              f"quasi-static; a larger one passes contacts the standard does "
                              f"not allow), got {multiplier}")
    regions_raw = data.get("region")
    locations_raw = data.get("location")
    if not isinstance(regions_raw, list) or not isinstance(locations_raw, list):
        raise LimitsFileError(f"{path}: needs [[region]] and [[location]] rows")
    regions: dict[str, dict[str, Any]] = {}
    for position, row in enumerate(regions_raw, start=1):
        where = f"region {position}"
        if isinstance(row, dict) and "key" in row:
            where += f" ({row['key']!r})"
        _keys(row, _REGION_KEYS, {"key", "name", "spring_constant_N_per_mm",
                                  "effective_mass_kg"}, where, path)
        key = _text(row["key"], where, "key", path)
        if key not in REGION_KEYS:
            raise LimitsFileError(f"{path}: {where}: unknown body region {key!r}; known: "
                                  f"{', '.join(REGION_KEYS)}")
        if key in regions:
            raise LimitsFileError(f"{path}: {where}: region {key!r} given twice")
        # A row without the key takes the standard's word (true for the head regions): a lab
        # table that leaves it out would otherwise judge skull and face at twice their limit.
        advised = row.get("transient_contact_advised_against", key in HEAD_REGION_KEYS)
        if not isinstance(advised, bool):
            raise LimitsFileError(f"{path}: {where}: 'transient_contact_advised_against' must "
                                  f"be true or false, got {advised!r}")
        if key in HEAD_REGION_KEYS and not advised:
            raise LimitsFileError(
                f"{path}: {where}: 'transient_contact_advised_against' must be true for "
                f"{key!r} (ISO/TS 15066:2016 does not permit transient contact with skull, "
                "forehead and face, and Table A.2 gives no transient value there); to judge "
                "this region at the transient limit deliberately, set campaign.toml [analysis] "
                "head_transient_limit = \"transient\" (the report then says so)")
        regions[key] = {
            "name": _text(row["name"], where, "name", path),
            "k": _positive(row["spring_constant_N_per_mm"], where, "spring_constant_N_per_mm",
                           path),
            "m": _positive(row["effective_mass_kg"], where, "effective_mass_kg", path),
            "advised": advised, "source": str(row.get("source", "")), "areas": [],
        }
    missing = [k for k in REGION_KEYS if k not in regions]
    if missing:
        raise LimitsFileError(f"{path}: no [[region]] row for {', '.join(missing)} (every body "
                              "region of ISO/TS 15066 Annex A is needed)")
    numbers: set[int] = set()
    for position, row in enumerate(locations_raw, start=1):
        where = f"location {position}"
        if isinstance(row, dict) and "name" in row:
            where += f" ({row['name']!r})"
        _keys(row, _LOCATION_KEYS, {"number", "region", "name", "quasi_static_force_N",
                                    "quasi_static_pressure_N_per_cm2"}, where, path)
        number = row["number"]
        if isinstance(number, bool) or not isinstance(number, int) or number < 1:
            raise LimitsFileError(f"{path}: {where}: 'number' must be a positive integer, "
                                  f"got {number!r}")
        if number in numbers:
            raise LimitsFileError(f"{path}: {where}: location number {number} given twice")
        numbers.add(number)
        region_key = row["region"]
        if region_key not in regions:
            raise LimitsFileError(f"{path}: {where}: unknown body region {region_key!r}; known: "
                                  f"{', '.join(REGION_KEYS)}")
        force = _positive(row["quasi_static_force_N"], where, "quasi_static_force_N", path)
        pressure = _positive(row["quasi_static_pressure_N_per_cm2"], where,
                             "quasi_static_pressure_N_per_cm2", path) * PA_PER_N_PER_CM2
        regions[region_key]["areas"].append(BodyArea(
            number=number, name=_text(row["name"], where, "name", path),
            quasi_static_pressure_limit=pressure,
            transient_pressure_limit=multiplier * pressure,
            quasi_static_force_limit=force, transient_force_limit=multiplier * force,
            source=str(row.get("source", "")),
        ))
    built = []
    for key in REGION_KEYS:
        r = regions[key]
        if not r["areas"]:
            raise LimitsFileError(f"{path}: region {key!r} has no [[location]] row")
        force = min(a.quasi_static_force_limit for a in r["areas"])
        built.append(BodyRegion(
            key=key, name=r["name"], quasi_static_force_limit=force,
            transient_force_limit=multiplier * force,
            spring_constant=r["k"] * N_PER_M_PER_N_PER_MM, human_mass=r["m"],
            transient_contact_advised_against=r["advised"],
            areas=tuple(sorted(r["areas"], key=lambda a: a.number)), source=r["source"],
        ))
    return LimitsTable(edition=_text(edition["name"], "[edition]", "name", path),
                       title=str(edition.get("title", "")), file=file, sha256=sha256,
                       transient_multiplier=multiplier, regions=tuple(built))


def load_limits(path: Path | str) -> LimitsTable:
    """Read and validate a limits table file (TOML, the format of the package's own).

    Raises
    ------
    LimitsFileError
        The file cannot be read, is not TOML, or a row is bad (named in the message). A lab's
        table is read by :func:`~.limits_compare.load_lab_limits`, which also refuses one that
        names the package's edition with other values.
    """
    path = Path(path)
    raw = read_regular(path, "limits file", MAX_TEXT_FILE, LimitsFileError)
    try:
        data = tomllib.loads(raw.decode("utf-8"))
        table = limits_from_dict(data, file=str(path), sha256=hashlib.sha256(raw).hexdigest())
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise LimitsFileError(f"{path}: not a TOML limits file ({error})") from error
    except RecursionError as error:  # tomllib recurses per level of nesting
        raise LimitsFileError(f"{path}: a value is nested too deeply (arrays or tables "
                              "inside each other hundreds of levels deep)") from error
    _every_location_of_the_standard(table, str(path))
    return table


def _every_location_of_the_standard(table: LimitsTable, path: str) -> None:
    """Every body location of ISO/TS 15066 Table A.2 has its row, in its region: a table
    without the sternum row would judge the chest by the pectoral muscle's pressure alone."""
    given = {(r.key, a.number) for r in table.regions for a in r.areas}
    missing = [f"{a.number} ({a.name}, {r.name})" for r in default_limits().regions
               for a in r.areas if (r.key, a.number) not in given]
    if missing:
        raise LimitsFileError(
            f"{path}: no [[location]] row for location {', '.join(missing)}: every body "
            "location of ISO/TS 15066 Table A.2 is needed, with its number, in its region")


@lru_cache(maxsize=1)
def default_limits() -> LimitsTable:
    """The package's ISO/TS 15066:2016 table (``data/iso_ts_15066_2016.toml``)."""
    data_file = resources.files("iso15066_report.standard") / "data" / DEFAULT_LIMITS_FILE
    raw = data_file.read_bytes()
    return limits_from_dict(tomllib.loads(raw.decode("utf-8")), file=DEFAULT_LIMITS_FILE,
                            sha256=hashlib.sha256(raw).hexdigest())
