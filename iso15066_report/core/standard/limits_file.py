"""A limits table file read and validated into a :class:`~.limits.LimitsTable`: the package's
own ISO/TS 15066:2016 table (:func:`default_limits`) or a lab's in the same format
(:func:`load_limits`).

Validated: every region present, the units named, positive finite values, unknown keys
rejected, every body location of Table A.2 in its region; a bad file is a
:class:`~.limits.LimitsFileError` naming the file and the row. The file keeps the standard's
units (N, N/cm^2, N/mm, kg), named in its keys and in its ``[edition]`` table; the table is SI.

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
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

from ...input_files import MAX_TEXT_FILE, read_regular
from .limits import (DEFAULT_LIMITS_FILE, HEAD_REGION_KEYS, N_PER_M_PER_N_PER_MM,
                     PA_PER_N_PER_CM2, REGION_KEYS, TRANSIENT_MULTIPLIER_RANGE, BodyArea,
                     BodyRegion, LimitsFileError, LimitsTable)

_UNITS = {"force_unit": "N", "pressure_unit": "N/cm^2", "spring_constant_unit": "N/mm",
          "mass_unit": "kg"}
_EDITION_KEYS = {"name", "title", "transient_multiplier", "transient_multiplier_source",
                 *_UNITS}
_REGION_KEYS = {"key", "name", "spring_constant_N_per_mm", "effective_mass_kg",
                "transient_contact_advised_against", "source", "checked"}
_LOCATION_KEYS = {"number", "region", "name", "quasi_static_force_N",
                  "quasi_static_pressure_N_per_cm2", "source", "checked"}


def _positive(value: Any, where: str, key: str, path: str) -> float:
    """``value`` as a float, refused unless a positive finite number (not a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value <= 0:
        raise LimitsFileError(f"{path}: {where}: {key!r} must be a positive number, got {value!r}")
    return float(value)


def _text(value: Any, where: str, key: str, path: str) -> str:
    """``value``, refused unless a non-empty string."""
    if not isinstance(value, str) or not value.strip():
        raise LimitsFileError(f"{path}: {where}: {key!r} must be a non-empty string, got {value!r}")
    return value


def _keys(row: Any, allowed: set[str], required: set[str], where: str, path: str) -> None:
    """``row`` is a table with only ``allowed`` keys and every ``required`` one."""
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
    multiplier = _transient_multiplier(edition, path)
    assert isinstance(edition, dict)
    regions_raw = data.get("region")
    locations_raw = data.get("location")
    if not isinstance(regions_raw, list) or not isinstance(locations_raw, list):
        raise LimitsFileError(f"{path}: needs [[region]] and [[location]] rows")
    regions = _region_rows(regions_raw, path)
    _add_locations(regions, locations_raw, multiplier, path)
    return LimitsTable(edition=_text(edition["name"], "[edition]", "name", path),
                       title=str(edition.get("title", "")), file=file, sha256=sha256,
                       transient_multiplier=multiplier,
                       regions=_built_regions(regions, multiplier, path))


def _transient_multiplier(edition: Any, path: str) -> float:
    """The ``[edition]`` table's transient multiplier [-] (transient limit / quasi-static
    limit), once the table has its keys and names the units the keys are named for.

    Raises
    ------
    LimitsFileError
        A missing, unknown or bad key, another unit, or a multiplier outside
        :data:`TRANSIENT_MULTIPLIER_RANGE`.
    """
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
    return multiplier


def _region_rows(regions_raw: list[Any], path: str) -> dict[str, dict[str, Any]]:
    """The ``[[region]]`` rows by region key: name, spring constant K [N/mm], effective mass
    m_H [kg], whether transient contact is advised against, source, and an empty list of
    areas; every body region of Annex A once.

    Raises
    ------
    LimitsFileError
        A bad row (named by its position and key), a region given twice, or one missing.
    """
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
        advised = _transient_advised_against(row, key, where, path)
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
    return regions


def _transient_advised_against(row: dict[str, Any], key: str, where: str, path: str) -> bool:
    """A region row's ``transient_contact_advised_against``: the standard's word when the row
    leaves it out (true for the head regions), and never false for skull, forehead and face
    (ISO/TS 15066:2016 does not permit transient contact there)."""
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
    return advised


def _add_locations(regions: dict[str, dict[str, Any]], locations_raw: list[Any],
                   multiplier: float, path: str) -> None:
    """Each ``[[location]]`` row as a :class:`BodyArea` of its region (limits in SI: N, Pa;
    the transient ones ``multiplier`` times the quasi-static), each number once.

    Raises
    ------
    LimitsFileError
        A bad row (named by its position and name), a number given twice, or an unknown region.
    """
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


def _built_regions(regions: dict[str, dict[str, Any]], multiplier: float,
                   path: str) -> tuple[BodyRegion, ...]:
    """The 12 :class:`BodyRegion` head to feet, each with its locations by number and its
    quasi-static force limit [N] the lowest of theirs.

    Raises
    ------
    LimitsFileError
        A region without any location.
    """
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
    return tuple(built)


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
    data_file = resources.files("iso15066_report.core.standard") / "data" / DEFAULT_LIMITS_FILE
    raw = data_file.read_bytes()
    return limits_from_dict(tomllib.loads(raw.decode("utf-8")), file=DEFAULT_LIMITS_FILE,
                            sha256=hashlib.sha256(raw).hexdigest())
