"""A whole simulated campaign: ``campaign.toml`` plus one trial file per (region, speed, repetition).

What ``iso15066-report simulate`` runs. Every trial has its own seed, derived from the campaign
seed and the trial's name, so a trial is the same whether the campaign is simulated whole, in
parallel, or only in part (:func:`simulate_campaign` ``only=``), and the same seed gives the same
bytes.
"""

from __future__ import annotations

import dataclasses
import math
import os
import shutil
import tempfile
import zlib
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Collection, Sequence

from ..actuator.model import ActuatorParams, ControllerParams
from ..standard.iso import body_region, region_key
from ..observers.estimators import ObserverName, ObserverParams
from ..logs.application import ApplicationSection
from ..logs.campaign_sections import ContactGeometry
from .scenario import TwinScenario
from .trial import simulate_trial
from .pressure import contact_pressure_map

#: The twin's force device as campaign.toml [device] states it: expanded uncertainties of a
#: calibrated PRMS-like device (force U = 5 N, pressure 10 % of reading, both k = 2) and the
#: pad springs equal to the regions' K (the twin's pads are drawn around K of Table A.3).
TWIN_DEVICE = {
    "name": "virtual twin: PRMS-like force device, 2 kHz, own clock",
    "serial": "TWIN-0001",
    "calibration_date": "2026-01-01",
    "certificate": "simulated (no calibration certificate)",
    "force_uncertainty_N": 5.0,
    "pressure_uncertainty_percent": 10.0,
}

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


def _trial_file(name: str, fmt: str) -> str:
    return f"{name}.csv" if fmt == "csv" else f"{name}.mcap"


def campaign_toml(plan: CampaignPlan, fmt: str) -> str:
    """The text of ``campaign.toml`` for a plan (deterministic), the command as a comment."""
    from ..logs import CampaignConfig, CampaignInfo, TrialEntry, campaign_toml_text
    from ..logs.campaign_sections import DeviceSection
    from ..logs.simulation import SimulationSection
    from ..logs.trial import TrialMeta

    regions = []
    for s in plan.scenarios:
        if (s.body_region, s.online_observer) not in regions:
            regions.append((s.body_region, s.online_observer))
    first = plan.scenarios[0]
    notes = (
        f"Simulated by the virtual twin (iso15066_report.twin), campaign seed {plan.seed}. "
        f"Online observer per region: {', '.join(f'{r} {o}' for r, o in regions)}. "
        f"LSPB move {first.start_angle_deg:g} -> {first.end_angle_deg:g} deg, pad at "
        f"{first.pad_angle_deg:g} deg; device clock offsets drawn in +-{first.max_clock_offset:g} s."
    )
    trials = {
        _trial_file(s.name, fmt): TrialEntry.from_meta(
            TrialMeta(
                trial_id=s.name,
                body_region=s.body_region,
                speed_rpm=s.speed_rpm,
                repetition=s.repetition,
                online_observer=s.online_observer,
                start_time_ns=s.start_time_ns,
                contact_area=s.contact_area,
                actuator=plan.actuator_name,
            )
        )
        for s in plan.scenarios
    }
    config = CampaignConfig(
        campaign=CampaignInfo(
            id=f"twin-seed-{plan.seed}",
            device="virtual twin: PRMS-like force device, 2 kHz, own clock",
            operator="iso15066-report simulate",
            site="virtual test rig, single joint, Wolfrom actuator (seed Table 2)",
            date="2026-01-01",
            notes=notes,
            simulated=True,
        ),
        actuator=plan.actuator,
        actuators={} if plan.actuator_name is None else {plan.actuator_name: plan.actuator},
        controller=plan.controller,
        observer=plan.observer,
        device=DeviceSection(**TWIN_DEVICE, spring_rate_N_per_mm={
            r: body_region(r).spring_constant_n_per_mm for r, _ in regions}, pad={
            r: f"virtual pad, K of Table A.3 with {first.pad_stiffness_scatter:.0%} scatter"
            for r, _ in regions}),
        contact=plan.contact,
        application=plan.application,
        simulation=SimulationSection(seed=plan.seed, format=fmt,  # type: ignore[arg-type]
                                     start_angle_deg=first.start_angle_deg),
        trials=trials,
    )
    # For a reader only: the planner reads [simulation], never this comment.
    header = "# Simulated campaign: regenerate it byte for byte with\n"
    if plan.command:
        header += f"#   {plan.command}\n"
    return header + campaign_toml_text(config)


def _simulate_and_write(
    scenario: TwinScenario,
    actuator: ActuatorParams,
    controller: ControllerParams,
    observer: ObserverParams,
    folder: str,
    fmt: str,
    contact: ContactGeometry | None = None,
    actuator_name: str | None = None,
) -> list[str]:
    from ..logs import write_trial

    from ..logs.mcap_io import ROSBAG2_CHUNK_SIZE

    trial = simulate_trial(scenario, actuator, controller, observer)
    if actuator_name is not None:  # the record names the actuator it was run with
        trial = trial.replace(meta=dataclasses.replace(trial.meta, actuator=actuator_name))
    # MCAP as ros2 bag record -s mcap writes it: zstd-compressed chunks of 768 KiB.
    paths = [str(p) for p in write_trial(trial, Path(folder), scenario.name, fmt,  # type: ignore[arg-type]
                                         compression="zstd", chunk_size=ROSBAG2_CHUNK_SIZE)]
    if contact is not None:
        from ..logs.pressure_map import PRESSURE_SUFFIX, pressure_map_text

        assert trial.truth is not None
        peak = float(trial.truth.contact_torque.max()) / actuator.lever_arm  # [N] true contact
        target = Path(folder) / f"{scenario.name}{PRESSURE_SUFFIX}"
        target.write_text(pressure_map_text(contact_pressure_map(peak, contact),
                                            contact.cell_size_mm,
                                            f"virtual twin, peak contact force {peak:.3f} N"),
                          encoding="utf-8")
        paths.append(str(target))
    return paths


def _is_campaign_file(path: Path) -> bool:
    return path.name == "campaign.toml" or path.suffix in (".mcap", ".csv")


def write_campaign(
    plan: CampaignPlan,
    folder: Path,
    fmt: str = "ros2-mcap",
    *,
    jobs: int = 1,
    only: Collection[str] | None = None,
    overwrite: bool = False,
    progress: bool = False,
) -> list[Path]:
    """Simulate a plan and write ``campaign.toml`` and the trial files into ``folder``.

    Parameters
    ----------
    plan : CampaignPlan
    folder : Path
        Created if missing. When it already holds a ``campaign.toml`` or trial files, they are
        replaced only with ``overwrite`` (other files, a README for instance, stay).
    fmt : {"ros2-mcap", "json-mcap", "csv"}
    jobs : int
        Worker processes (1: simulate in this process).
    only : collection of str, optional
        Trial names to simulate (campaign.toml still lists all); for partial regeneration:
        with ``overwrite`` only these trials' files (and campaign.toml) are replaced, the
        folder's other trial files stay.
    overwrite : bool
    progress : bool
        Show a tqdm progress bar on stderr.

    Returns
    -------
    list of Path
        campaign.toml, then the trial files in name order.
    """
    folder = Path(folder)
    existing = sorted(p for p in folder.glob("*") if _is_campaign_file(p)) if folder.is_dir() else []
    if existing and not overwrite:
        raise FileExistsError(
            f"{folder}: already holds a campaign ({existing[0].name}, ...); use --force to replace it"
        )
    scenarios = [s for s in plan.scenarios if only is None or s.name in only]
    if only is not None and len(scenarios) != len(set(only)):
        missing = sorted(set(only) - {s.name for s in scenarios})
        raise ValueError(f"not in the campaign: {', '.join(missing)}")
    folder.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".simulate-", dir=folder))
    try:
        written: dict[str, list[str]] = {}
        bar = None
        if progress:
            from tqdm import tqdm

            bar = tqdm(total=len(scenarios), unit="trial", desc="simulating", leave=False,
                       disable=None)  # None: off when stderr is not a terminal
        args = (plan.actuator, plan.controller, plan.observer, str(staging), fmt, plan.contact,
                plan.actuator_name)
        if jobs <= 1:
            for scenario in scenarios:
                written[scenario.name] = _simulate_and_write(scenario, *args)
                if bar is not None:
                    bar.update()
        else:
            with ProcessPoolExecutor(max_workers=jobs) as pool:
                futures = {pool.submit(_simulate_and_write, s, *args): s.name for s in scenarios}
                for future in as_completed(futures):
                    written[futures[future]] = future.result()
                    if bar is not None:
                        bar.update()
        if bar is not None:
            bar.close()
        (staging / "campaign.toml").write_text(campaign_toml(plan, fmt), encoding="utf-8")
        from ..logs.campaign import trial_stem

        for old in existing:  # a partial run replaces only its own trials' files
            if only is None or old.name == "campaign.toml" or trial_stem(old.name) in only:
                old.unlink()
        paths = [folder / "campaign.toml"]
        os.replace(staging / "campaign.toml", paths[0])
        for name in sorted(written):
            for produced in written[name]:
                target = folder / Path(produced).name
                os.replace(produced, target)
                paths.append(target)
        return paths
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def simulate_campaign(
    folder: Path,
    regions: Sequence[str],
    speeds_rpm: Sequence[float],
    repetitions: int,
    fmt: str = "ros2-mcap",
    jobs: int = 1,
    seed: int = 0,
    *,
    online_observers: Sequence[ObserverName] = ("hosm",),
    actuator: ActuatorParams = ActuatorParams(),
    controller: ControllerParams = ControllerParams(),
    observer: ObserverParams = ObserverParams(),
    overwrite: bool = False,
    progress: bool = False,
    command: str = "",
    actuator_name: str | None = None,
) -> list[Path]:
    """Plan and write a simulated campaign (see :func:`plan_campaign`, :func:`write_campaign`);
    ``actuator_name`` names its actuator (:attr:`CampaignPlan.actuator_name`)."""
    plan = plan_campaign(
        regions, speeds_rpm, repetitions, online_observers=online_observers, seed=seed,
        actuator=actuator, controller=controller, observer=observer, command=command,
    )
    if actuator_name is not None:
        plan = dataclasses.replace(plan, actuator_name=actuator_name)
    return write_campaign(plan, folder, fmt, jobs=jobs, overwrite=overwrite, progress=progress)
