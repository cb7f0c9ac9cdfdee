"""The plan of a simulated campaign: its trials, one :class:`~.scenario.TwinScenario` each, and the
model they run on (what :func:`iso15066_report.twin.campaign.write_campaign` simulates and writes).

Every trial has its own seed, derived from the campaign seed and the trial's name, so a trial is
the same whether the campaign is simulated whole, in parallel, or only in part
(:func:`~iso15066_report.twin.campaign.write_campaign` ``only=``), and the same seed gives the
same bytes.
"""

from __future__ import annotations

import dataclasses
import math
import zlib
from dataclasses import dataclass
from typing import Sequence

from ..core.actuator.model import ActuatorParams, ControllerParams
from ..core.standard.iso import region_key
from ..core.observers.estimators import ObserverName, ObserverParams
from ..io.campaign.application import ApplicationSection
from ..io.campaign.campaign_sections import ContactGeometry
from .scenario import TwinScenario


#: [ns] wall-clock start of the first trial of a simulated campaign (2026-01-01 09:00 UTC).
CAMPAIGN_START_NS = 1_767_258_000 * 10**9
#: [s] wall-clock spacing of consecutive trials in a simulated campaign.
TRIAL_SPACING = 60.0


@dataclass(frozen=True)
class CampaignPlan:
    """Everything a simulated campaign is made of (what ``campaign.toml`` and the files show).

    Attributes
    ----------
    scenarios : tuple of TwinScenario
        One per trial, in file-name order.
    actuator, controller, observer
        Parameters of the twin and of ``campaign.toml``.
    seed : int
        Campaign seed.
    command : str
        The command line that regenerates the campaign (written at the top of campaign.toml).
    contact : ContactGeometry
        The impactor's face and edge: each trial gets a pressure map of its peak contact force
        (:mod:`iso15066_report.twin.pressure`), ``NAME.pressure.csv`` beside it.
    application : ApplicationSection or None
        campaign.toml ``[application]``: the operating speeds the verdict is about.
    actuator_name : str or None
        Names the actuator: campaign.toml then writes ``[actuators.NAME]`` and every trial's
        record names it (campaigns of several actuators are folders of such trials).
    """

    scenarios: tuple[TwinScenario, ...]
    actuator: ActuatorParams = ActuatorParams()
    controller: ControllerParams = ControllerParams()
    observer: ObserverParams = ObserverParams()
    seed: int = 0
    command: str = ""
    contact: ContactGeometry = ContactGeometry()
    application: "ApplicationSection | None" = None
    actuator_name: str | None = None


def trial_seed(campaign_seed: int, name: str) -> int:
    """Seed of one trial: CRC-32 of ``"<campaign seed>/<trial name>"`` (stable, order-free).

    >>> trial_seed(0, "abdomen_01000rpm_r1")
    4014977433
    """
    return zlib.crc32(f"{campaign_seed}/{name}".encode())


def plan_campaign(
    regions: Sequence[str],
    speeds_rpm: Sequence[float],
    repetitions: int,
    *,
    online_observers: Sequence[ObserverName] = ("hosm",),
    seed: int = 0,
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(),
    observer: ObserverParams = ObserverParams(),
    command: str = "",
    **scenario_options: object,
) -> CampaignPlan:
    """The trials of a campaign: every region x speed x repetition.

    Parameters
    ----------
    regions : sequence of str
        Body regions (keys, names or aliases); duplicates are an error.
    speeds_rpm : sequence of float
        [rpm] commanded motor speeds.
    repetitions : int
        Repetitions per (region, speed), at least 1.
    online_observers : sequence of {"simple", "hosm"}
        Cycled over the regions in the order given: region j runs ``online_observers[j % n]``
        online (one controller per body region, so repetitions are true repeats).
    seed : int
        Campaign seed (see :func:`trial_seed`).
    actuator, controller, observer
        Parameters of the twin (and of the written campaign.toml).
    command : str
        Regeneration command to record.
    **scenario_options
        Any other :class:`TwinScenario` field, the same for every trial.
    """
    keys = [region_key(r) for r in regions]
    if len(set(keys)) != len(keys):
        raise ValueError(f"body regions given twice: {', '.join(keys)}")
    if not speeds_rpm or any(not s > 0 for s in speeds_rpm):
        raise ValueError(f"speeds must be positive rpm values, got {list(speeds_rpm)}")
    return plan_points(
        [(key, float(speed), repetitions) for key in keys for speed in speeds_rpm],
        online_observers=online_observers, seed=seed, actuator=actuator,
        controller=controller, observer=observer, command=command, **scenario_options,
    )


def plan_points(
    points: Sequence[tuple[str, float, int]],
    *,
    online_observers: Sequence[ObserverName] = ("hosm",),
    seed: int = 0,
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(),
    observer: ObserverParams = ObserverParams(),
    command: str = "",
    **scenario_options: object,
) -> CampaignPlan:
    """The trials of a campaign given as measuring points (what a test plan lists).

    Parameters
    ----------
    points : sequence of (region, speed [rpm], repetitions)
        Each region and speed once (whole rpm: the trial names carry them); repetitions
        1..n at each point. The regions take
        ``online_observers`` cyclically in the order they first appear.
    online_observers, seed, actuator, controller, observer, command, **scenario_options
        As for :func:`plan_campaign`.

    >>> plan = plan_points([("chest", 3000.0, 2), ("abdomen", 5000.0, 1), ("chest", 3500.0, 1)],
    ...                    online_observers=("simple", "hosm"))
    >>> [(s.name, s.online_observer) for s in plan.scenarios]  # doctest: +NORMALIZE_WHITESPACE
    [('abdomen_05000rpm_r1', 'hosm'), ('chest_03000rpm_r1', 'simple'),
     ('chest_03000rpm_r2', 'simple'), ('chest_03500rpm_r1', 'simple')]
    """
    if not points:
        raise ValueError("no measuring points given")
    if not online_observers or any(o not in ("simple", "hosm") for o in online_observers):
        raise ValueError(f"online observers must be 'simple' or 'hosm', got {list(online_observers)}")
    unknown = set(scenario_options) - {f.name for f in dataclasses.fields(TwinScenario)}
    if unknown:
        raise ValueError(f"unknown scenario options: {', '.join(sorted(unknown))}")
    order: list[str] = []
    scenarios = []
    for region, speed, repetitions in points:
        key = region_key(region)
        if not speed > 0 or not math.isfinite(speed):
            raise ValueError(f"speeds must be positive rpm values, got {speed} for {key}")
        if repetitions < 1:
            raise ValueError(f"repetitions must be at least 1, got {repetitions}")
        if key not in order:
            order.append(key)
        online = online_observers[order.index(key) % len(online_observers)]
        for repetition in range(1, repetitions + 1):
            scenarios.append(TwinScenario(key, float(speed), repetition, online,
                                          **scenario_options))  # type: ignore[arg-type]
    scenarios.sort(key=lambda s: s.name)
    names = [s.name for s in scenarios]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:  # speeds equal after rounding to whole rpm would share a file and a seed
        speeds = sorted({p[1] for p in points})
        raise ValueError(
            f"speeds {speeds} give the same trial name twice ({', '.join(twice)}); "
            "give each speed once, in whole rpm"
        )
    for scenario in scenarios:  # fail here, not in a worker: the pad must be hit at cruise speed
        scenario.move(actuator).time_at(math.radians(scenario.pad_angle_deg))
    final = tuple(
        dataclasses.replace(
            s,
            seed=trial_seed(seed, s.name),
            start_time_ns=CAMPAIGN_START_NS + int(round(k * TRIAL_SPACING * 1e9)),
        )
        for k, s in enumerate(scenarios)
    )
    return CampaignPlan(final, actuator, controller, observer, seed, command)
