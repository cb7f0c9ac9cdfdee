"""A lab's limits table against the package's.

- A table that names an edition the package ships (:data:`KNOWN_EDITIONS`: ISO/TS 15066:2016)
  must equal it value for value: a table called "ISO/TS 15066:2016" with the skull at 200 N
  would print the standard's name over values the standard does not give. It is refused
  (:func:`refuse_misnamed`, a :class:`~.limits.LimitsFileError` naming the first differences).
- A table under another name may differ (a stricter company rule, a newer edition); every
  value in it that is laxer than the package's (:func:`laxer_values`) is listed on the title
  page and in metrics.json, so a signer sees what the verdict stands on.

Laxer means: a higher quasi-static force or pressure, a higher transient multiplier, a location
the package has that the table leaves out (its region's most conservative location may be
gone), or a lower effective spring constant K or effective mass m_H (Table A.3: the energy
model's speed v = F / sqrt(mu K), Eq. 1-3, rises as K or m_H falls).
"""

from __future__ import annotations

from dataclasses import dataclass

from pathlib import Path

from .limits import LimitsFileError, LimitsTable
from .limits_file import default_limits, load_limits

#: Quantity codes of a :class:`LimitDeviation`.
QUASI_STATIC_FORCE = "quasi_static_force"
QUASI_STATIC_PRESSURE = "quasi_static_pressure"
TRANSIENT_MULTIPLIER = "transient_multiplier"
SPRING_CONSTANT = "spring_constant"
EFFECTIVE_MASS = "effective_mass"
LOCATION_MISSING = "location_missing"
LOCATION_ADDED = "location_added"
#: The quantities where a lower value than the package's is the laxer one.
LOWER_IS_LAXER = frozenset({SPRING_CONSTANT, EFFECTIVE_MASS})
#: Differences named in a refusal at most.
NAMED_IN_REFUSAL = 5


@dataclass(frozen=True)
class LimitDeviation:
    """One value of a limits table that differs from the package's table.

    Attributes
    ----------
    quantity : str
        What differs: ``"quasi_static_force"`` [N], ``"quasi_static_pressure"`` [Pa],
        ``"transient_multiplier"`` [-], ``"spring_constant"`` [N/m], ``"effective_mass"``
        [kg], ``"location_missing"`` (the package has the location, the table does not) or
        ``"location_added"``.
    region : str
        Body region key (empty for the transient multiplier).
    location : int or None
        Table A.2 location number (None for region-wide values).
    value, package_value : float or None
        The table's value and the package's, SI (None for a location missing or added).
    """

    quantity: str
    region: str
    location: int | None
    value: float | None
    package_value: float | None

    @property
    def laxer(self) -> bool:
        """True when the table's value lets more force or speed through than the package's."""
        if self.quantity == LOCATION_MISSING:
            return True
        if self.value is None or self.package_value is None:
            return False
        if self.quantity in LOWER_IS_LAXER:
            return self.value < self.package_value
        return self.value > self.package_value


#: The editions the package ships a table of, by normalised name.
KNOWN_EDITIONS = ("ISO/TS 15066:2016",)


def _normalised(name: str) -> str:
    return "".join(name.split()).casefold()


def names_known_edition(table: LimitsTable) -> bool:
    """True when ``table`` is named for an edition the package ships (spaces and letter case
    aside: "iso/ts 15066 : 2016" is that edition too).

    >>> names_known_edition(default_limits())
    True
    """
    return _normalised(table.edition) in {_normalised(e) for e in KNOWN_EDITIONS}


def deviations(table: LimitsTable, reference: LimitsTable | None = None
               ) -> tuple[LimitDeviation, ...]:
    """Every value of ``table`` that differs from ``reference`` (default the package's), in
    the standard's order (the multiplier, then region by region, location by location).

    >>> deviations(default_limits())
    ()
    """
    reference = default_limits() if reference is None else reference
    out = []
    if table.transient_multiplier != reference.transient_multiplier:
        out.append(LimitDeviation(TRANSIENT_MULTIPLIER, "", None, table.transient_multiplier,
                                  reference.transient_multiplier))
    for ours in reference.regions:
        theirs = table.region(ours.key)
        for quantity, mine, given in ((SPRING_CONSTANT, ours.spring_constant,
                                       theirs.spring_constant),
                                      (EFFECTIVE_MASS, ours.human_mass, theirs.human_mass)):
            if given != mine:
                out.append(LimitDeviation(quantity, ours.key, None, given, mine))
        given_areas = {a.number: a for a in theirs.areas}
        for area in ours.areas:
            other = given_areas.pop(area.number, None)
            if other is None:
                out.append(LimitDeviation(LOCATION_MISSING, ours.key, area.number, None, None))
                continue
            for quantity, mine, given in (
                    (QUASI_STATIC_FORCE, area.quasi_static_force_limit,
                     other.quasi_static_force_limit),
                    (QUASI_STATIC_PRESSURE, area.quasi_static_pressure_limit,
                     other.quasi_static_pressure_limit)):
                if given != mine:
                    out.append(LimitDeviation(quantity, ours.key, area.number, given, mine))
        out.extend(LimitDeviation(LOCATION_ADDED, ours.key, number, None, None)
                   for number in sorted(given_areas))
    return tuple(out)


def laxer_values(table: LimitsTable) -> tuple[LimitDeviation, ...]:
    """The values of ``table`` laxer than the package's (empty for the package's own)."""
    return tuple(d for d in deviations(table) if d.laxer)


def deviation_words(d: LimitDeviation) -> str:
    """One deviation in the standard's units and words.

    >>> deviation_words(LimitDeviation(QUASI_STATIC_FORCE, "chest", 8, 200.0, 140.0))
    'Chest, location 8: quasi-static force 200 N (ISO/TS 15066:2016: 140 N)'
    >>> deviation_words(LimitDeviation(TRANSIENT_MULTIPLIER, "", None, 2.0, 1.5))
    'All regions: transient multiplier 2 (ISO/TS 15066:2016: 1.5)'
    """
    reference = default_limits()
    where = reference.region(d.region).name if d.region else "All regions"
    if d.location is not None:
        where += f", location {d.location}"
    if d.quantity == LOCATION_MISSING:
        return f"{where}: left out (it is in {reference.edition})"
    if d.quantity == LOCATION_ADDED:
        return f"{where}: not in {reference.edition}"
    scale, unit, words = {
        QUASI_STATIC_FORCE: (1.0, "N", "quasi-static force"),
        QUASI_STATIC_PRESSURE: (1.0e-4, "N/cm^2", "quasi-static pressure"),
        TRANSIENT_MULTIPLIER: (1.0, "", "transient multiplier"),
        SPRING_CONSTANT: (1.0e-3, "N/mm", "effective spring constant K"),
        EFFECTIVE_MASS: (1.0, "kg", "effective mass"),
    }[d.quantity]
    value = f"{(d.value or 0.0) * scale:g}{' ' + unit if unit else ''}"
    package = f"{(d.package_value or 0.0) * scale:g}{' ' + unit if unit else ''}"
    return f"{where}: {words} {value} ({reference.edition}: {package})"


def refuse_misnamed(table: LimitsTable) -> LimitsTable:
    """``table``, unless it names an edition the package ships and differs from it.

    Raises
    ------
    LimitsFileError
        Naming the file, the edition and the first differences.
    """
    if not names_known_edition(table):
        return table
    found = deviations(table)
    if not found:
        return table
    named = "; ".join(deviation_words(d) for d in found[:NAMED_IN_REFUSAL])
    more = f"; and {len(found) - NAMED_IN_REFUSAL} more" if len(found) > NAMED_IN_REFUSAL else ""
    raise LimitsFileError(
        f"{table.file}: [edition] name {table.edition!r} is the standard's, but the values "
        f"differ from it ({named}{more}): a table under the standard's name must equal it; "
        "give a company rule or another edition its own name")


def load_lab_limits(path: Path | str) -> LimitsTable:
    """A lab's limits table (``--limits``, ``[analysis] limits``): :func:`~.limits_file.load_limits`,
    refused when it names the package's edition with other values (:func:`refuse_misnamed`)."""
    return refuse_misnamed(load_limits(path))
