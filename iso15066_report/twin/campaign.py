"""A whole simulated campaign written: ``campaign.toml`` plus one trial file per (region, speed,
repetition) of a :class:`~.campaign_plan.CampaignPlan`.

What ``iso15066-report simulate`` runs. Each trial's seed comes with the plan
(:func:`~.campaign_plan.trial_seed`), so a trial is the same whether the campaign is simulated
whole, in parallel, or only in part (:func:`write_campaign` ``only=``), and the same seed gives
the same bytes.
"""

from __future__ import annotations

import dataclasses
import os
import shutil
import tempfile
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Collection, Sequence

from ..core.actuator.model import ActuatorParams, ControllerParams
from ..core.standard.iso import body_region
from ..core.observers.estimators import ObserverName, ObserverParams
from ..io.campaign.campaign_sections import ContactGeometry
from .campaign_plan import CampaignPlan, plan_campaign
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


def _trial_file(name: str, fmt: str) -> str:
    return f"{name}.csv" if fmt == "csv" else f"{name}.mcap"


def campaign_toml(plan: CampaignPlan, fmt: str) -> str:
    """The text of ``campaign.toml`` for a plan (deterministic), the command as a comment."""
    from ..io import CampaignConfig, CampaignInfo, TrialEntry, campaign_toml_text
    from ..io.campaign.campaign_sections import DeviceSection
    from ..io.campaign.simulation import SimulationSection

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
        _trial_file(s.name, fmt): TrialEntry.from_meta(s.meta(plan.actuator_name))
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
    from ..io import write_trial

    from ..io.recordings.mcap_io import ROSBAG2_CHUNK_SIZE

    trial = simulate_trial(scenario, actuator, controller, observer)
    if actuator_name is not None:  # the record names the actuator it was run with
        trial = trial.replace(meta=dataclasses.replace(trial.meta, actuator=actuator_name))
    # MCAP as ros2 bag record -s mcap writes it: zstd-compressed chunks of 768 KiB.
    paths = [str(p) for p in write_trial(trial, Path(folder), scenario.name, fmt,  # type: ignore[arg-type]
                                         compression="zstd", chunk_size=ROSBAG2_CHUNK_SIZE)]
    if contact is not None:
        from ..io.recordings.pressure_map import PRESSURE_SUFFIX, pressure_map_text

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
    existing = _campaign_files(folder, overwrite)
    scenarios = [s for s in plan.scenarios if only is None or s.name in only]
    if only is not None and len(scenarios) != len(set(only)):
        missing = sorted(set(only) - {s.name for s in scenarios})
        raise ValueError(f"not in the campaign: {', '.join(missing)}")
    folder.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=".simulate-", dir=folder))
    try:
        written = _simulate_trials(plan, scenarios, staging, fmt, jobs, progress)
        (staging / "campaign.toml").write_text(campaign_toml(plan, fmt), encoding="utf-8")
        return _replace_campaign_files(folder, staging, existing, written, only)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _campaign_files(folder: Path, overwrite: bool) -> list[Path]:
    """The ``campaign.toml`` and trial files ``folder`` already holds, in name order; raises
    FileExistsError when there are some and ``overwrite`` is not set."""
    existing = sorted(p for p in folder.glob("*") if _is_campaign_file(p)) if folder.is_dir() else []
    if existing and not overwrite:
        raise FileExistsError(
            f"{folder}: already holds a campaign ({existing[0].name}, ...); use --force to replace it"
        )
    return existing


def _simulate_trials(
    plan: CampaignPlan,
    scenarios: Sequence[TwinScenario],
    staging: Path,
    fmt: str,
    jobs: int,
    progress: bool,
) -> dict[str, list[str]]:
    """Simulate ``scenarios`` on the plan's model and write their files into ``staging``, in
    this process (``jobs`` 1) or in ``jobs`` worker processes, with a tqdm bar on stderr when
    ``progress``; returns the files written [paths], by trial name."""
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
    return written


def _replace_campaign_files(
    folder: Path,
    staging: Path,
    existing: Sequence[Path],
    written: dict[str, list[str]],
    only: Collection[str] | None,
) -> list[Path]:
    """Move the staged campaign.toml and trial files into ``folder``, after removing the
    ``existing`` files they replace (a partial run, ``only``, replaces only its own trials'
    files and campaign.toml); returns campaign.toml, then the trial files in name order."""
    from ..io.campaign.campaign import trial_stem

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
    """Plan and write a simulated campaign (see :func:`~.campaign_plan.plan_campaign`,
    :func:`write_campaign`); ``actuator_name`` names its actuator
    (:attr:`CampaignPlan.actuator_name`)."""
    plan = plan_campaign(
        regions, speeds_rpm, repetitions, online_observers=online_observers, seed=seed,
        actuator=actuator, controller=controller, observer=observer, command=command,
    )
    if actuator_name is not None:
        plan = dataclasses.replace(plan, actuator_name=actuator_name)
    return write_campaign(plan, folder, fmt, jobs=jobs, overwrite=overwrite, progress=progress)
