"""What a test lab checks beside the limits: repetitions, the device spring, pressure coverage.

Per body region (:func:`region_rules`, merged into the :class:`RegionResult` by the runner):

- the force verdict and the pressure verdict apart, so every verdict says what it covers
  (the pressure verdict is PASS only when every measured trial's pressure checks passed);
- fewer than :data:`MIN_REPETITIONS` repetitions at a measuring point (region and speed) is
  flagged: three per point is what labs do (ISO/PAS 5672:2023 asks for repeated measurements);
- the device's spring rate against the region's K of ISO/TS 15066 Table A.3: a difference over
  :data:`SPRING_RATE_TOLERANCE` is flagged (the measured force then does not represent the
  body region);
- which energy-model speed (Eq. 1-3 with J_hat or with J_d) is the lower: that one is set
  beside the measured speed, because inertia shaping does not act within a short stiff impact
  (the twin's chest and skull peaks follow J_hat, the soft abdomen's J_d), so the lower is the
  one that holds in both cases;
- the heat map of the region's trial with the highest smoothed peak pressure.

Campaign-wide (:func:`pressure_blockers`): a region whose pressure was not assessed keeps the
campaign from a PASS (blocker kind ``"pressure_not_assessed"``).
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from typing import Any, Mapping, Sequence

from ..record import (
    NOT_ASSESSED,
    Blocker,
    CheckReason,
    OverallResult,
    DeviceInfo,
    PressureHeatMap,
    RegionFlag,
    RegionResult,
    TrialResult,
)
from ..impacts.limit_checks import combine, combine_checks
from ...core.standard.iso import BodyRegion

#: Repetitions per measuring point (region and speed) a lab makes.
MIN_REPETITIONS = 3
#: [-] largest relative difference of the device spring rate from the region's K not flagged.
SPRING_RATE_TOLERANCE = 0.10


def repetition_flags(trials: Sequence[TrialResult], region_name: str) -> tuple[RegionFlag, ...]:
    """One ``"few_repetitions"`` flag naming the speeds with fewer than
    :data:`MIN_REPETITIONS` trials (none when every speed has them).

    >>> from types import SimpleNamespace as T
    >>> (flag,) = repetition_flags([T(speed_rpm=2000.0), T(speed_rpm=2000.0),
    ...                             T(speed_rpm=3000.0)], "Chest")
    >>> flag.code, flag.region, flag.speeds, flag.counts, flag.minimum
    ('few_repetitions', 'Chest', (2000.0, 3000.0), (2, 1), 3)
    """
    counts = Counter(round(t.speed_rpm, 6) for t in trials)
    short = [(speed, n) for speed, n in sorted(counts.items()) if n < MIN_REPETITIONS]
    if not short:
        return ()
    return (RegionFlag("few_repetitions", region=region_name,
                       speeds=tuple(float(speed) for speed, _ in short),
                       counts=tuple(n for _, n in short), minimum=MIN_REPETITIONS),)


def spring_rate_flag(region: BodyRegion, device: DeviceInfo) -> RegionFlag | None:
    """The ``"spring_rate_differs"`` flag of a device spring more than 10 % from the region's
    K (Table A.3), None when within or not given.

    >>> from iso15066_report.core.standard.iso import body_region
    >>> flag = spring_rate_flag(body_region("chest"), DeviceInfo(spring_rates=(("chest", 30e3),)))
    >>> flag.code, flag.rate, flag.spring_constant, round(flag.difference, 3)
    ('spring_rate_differs', 30000.0, 25000.0, 0.2)
    >>> spring_rate_flag(body_region("chest"), DeviceInfo(spring_rates=(("chest", 26e3),)))
    """
    rate = device.spring_rate(region.key)
    if rate is None:
        return None
    difference = (rate - region.spring_constant) / region.spring_constant
    if abs(difference) <= SPRING_RATE_TOLERANCE:
        return None
    return RegionFlag("spring_rate_differs", region=region.name, rate=float(rate),
                      spring_constant=float(region.spring_constant),
                      difference=float(difference), tolerance=SPRING_RATE_TOLERANCE)


def energy_model_correction(region: BodyRegion, device: DeviceInfo, enabled: bool) -> float:
    """[-] factor ``sqrt(K / k_device)`` that takes a force measured on the device's spring to
    the body region's K (energy model Eq. 3: F = v sqrt(mu k), same energy, other spring);
    1 when the option is off (the default) or the device gives no spring rate for the region.

    >>> from iso15066_report.core.standard.iso import body_region
    >>> round(energy_model_correction(body_region("chest"),
    ...                               DeviceInfo(spring_rates=(("chest", 30e3),)), True), 4)
    0.9129
    >>> energy_model_correction(body_region("chest"), DeviceInfo(), True)
    1.0
    """
    rate = device.spring_rate(region.key)
    if not enabled or rate is None:
        return 1.0
    return float((region.spring_constant / rate) ** 0.5)


def correction_reasons(measured: float, factor: float) -> tuple[CheckReason, ...]:
    """The check's ``"energy_model_correction"`` reason when the correction changed the value
    (none otherwise)."""
    if factor == 1.0:
        return ()
    return (CheckReason("energy_model_correction", measured=float(measured),
                        factor=float(factor)),)


def region_rules(result: RegionResult, region: BodyRegion, trials: Sequence[TrialResult],
                 device: DeviceInfo, speed_limit: float, speed_limit_basis: str,
                 heat_maps: Mapping[str, PressureHeatMap | None],
                 settings_correction: bool = False) -> dict[str, Any]:
    """The lab's fields of a :class:`RegionResult` (see the module docstring), as keyword
    arguments for ``dataclasses.replace``.

    The force and pressure verdicts (what the region's verdict covers) are over the trials the
    verdict is about: with an operating speed, those at or below it (the confirmation trials;
    the ones above are characterisation); without one, every trial."""
    judged = (trials if result.operating_speed_rpm is None else
              [t for t in trials if t.speed_rpm <= result.operating_speed_rpm])
    measured = [t for t in judged if t.peak_measured]
    flags = list(repetition_flags(trials, region.name))
    spring = spring_rate_flag(region, device)
    if spring is not None:
        flags.append(spring)
    if settings_correction:
        # A device spring equal to K gives the factor 1: applied, changing nothing (not "no
        # spring rate").
        factor = energy_model_correction(region, device, True)
        flags.append(RegionFlag("energy_model_correction", region=region.name, factor=factor)
                     if device.spring_rate(region.key) is not None else
                     RegionFlag("energy_model_correction_not_applied", region=region.name))
    reflected, shaped = result.energy_model_reflected, result.energy_model
    lower = ("" if reflected is None or shaped is None else  # no actuator: no energy model
             "J_hat" if reflected.motor_speed_rpm <= shaped.motor_speed_rpm else "J_d")
    with_map = [t for t in trials if t.pressure_map is not None and heat_maps.get(t.source_file)]
    heat = None
    if with_map:
        worst = max(with_map, key=lambda t: t.pressure_map.smoothed_peak)  # type: ignore[union-attr]
        heat = heat_maps[worst.source_file]
    return {
        "speed_force_limit": speed_limit,
        "speed_limit_basis": speed_limit_basis,
        "force_verdict": combine([t.force_verdict for t in judged]),
        "pressure_verdict": (combine_checks([t.pressure_verdict for t in measured])
                             if measured else NOT_ASSESSED),
        "flags": tuple(flags),
        "energy_model_lower": lower,
        "pressure_heat_map": heat,
    }


#: Blocker kind of a campaign whose pressure was not assessed in an assessed region.
PRESSURE_NOT_ASSESSED = "pressure_not_assessed"


def pressure_blockers(regions: Sequence[RegionResult]) -> tuple[Blocker, ...]:
    """The ``"pressure_not_assessed"`` blocker (INCOMPLETE, exit 4) when an assessed region's
    pressure was not assessed; none otherwise. ISO/TS 15066 requires force and pressure below
    their limits, so a force-only PASS is no PASS."""
    missing = [r.name for r in regions
               if r.verdict != NOT_ASSESSED and r.pressure_verdict == NOT_ASSESSED]
    if not missing:
        return ()
    return (Blocker(PRESSURE_NOT_ASSESSED, regions=tuple(missing)),)


def with_coverage(regions: Sequence[RegionResult], overall: OverallResult) -> OverallResult:
    """``overall`` with what its verdict covers: force and pressure verdicts of the assessed
    regions (pressure PASS only when every assessed region's pressure passed)."""
    assessed = [r for r in regions if r.verdict != NOT_ASSESSED and not r.information_only]
    return dataclasses.replace(
        overall,
        force_verdict=combine_checks([r.force_verdict for r in assessed]),
        pressure_verdict=combine_checks([r.pressure_verdict for r in assessed]),
    )
