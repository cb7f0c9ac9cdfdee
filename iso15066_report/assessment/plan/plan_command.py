"""The planner's ``iso15066-report simulate`` command: the tested points plus the planned ones
on the virtual twin, so plan -> simulate -> analyze rehearses a plan (:mod:`.plan`).

Everything in the command comes from data: the analysed trials (regions, speeds, repetitions,
online observers), the campaign's campaign.toml (``--campaign``: actuator, controller and
observer; ``[application]``: the operating speeds) and, for a campaign the twin made, its
``[simulation]`` table (seed, file format, start of the move), so the tested trials come out
identical. The comment the twin writes at the top of campaign.toml is never read: a comment is
not a command line (one ``--help`` in it ended ``analyze`` with exit 0).
"""

from __future__ import annotations

import argparse
import dataclasses
from collections import Counter
from pathlib import Path
from typing import Sequence

from ...errors import ReportError
from ...io import CampaignConfig, load_campaign_config
from ...core.observers.estimators import ObserverParams
from ..record import Analysis, RegionPlan


def campaign_of(folder: Path | None) -> CampaignConfig | None:
    """``folder``'s campaign.toml, None when there is none or it cannot be read (the analysis
    has already said why)."""
    if folder is None or not (Path(folder) / "campaign.toml").is_file():
        return None
    try:
        return load_campaign_config(Path(folder) / "campaign.toml")
    except ReportError:
        return None


def twin_arguments(config: CampaignConfig, args: argparse.Namespace) -> argparse.Namespace:
    """``args`` (a parsed ``simulate``) with the settings of a twin-made campaign: its
    ``[simulation]`` seed, format and start angle, its observer gains where they are not
    Table 2's (the same twin, said in the command), its application."""
    simulation = config.simulation
    assert simulation is not None
    args.seed, args.fmt, args.start_angle = (simulation.seed, simulation.format,
                                             simulation.start_angle_deg)
    defaults = ObserverParams()
    for field in (f.name for f in dataclasses.fields(defaults)):
        value = getattr(config.observer, field)
        if value != getattr(defaults, field) and hasattr(args, f"observer_{field}"):
            setattr(args, f"observer_{field}", value)
    if config.application is not None:
        args.application = config.application.description or None
        # the next campaign keeps the statement, or its head contact points become NOT
        # PERMISSIBLE
        args.head_contact_prevented = config.application.head_contact_prevented_by_design
        args.operating_speeds = [(key, speed.operating_speed_rpm) for key, speed
                                 in config.application.regions.items()
                                 if speed.operating_speed_rpm is not None] or None
    if config.actuators and len(config.actuators) == 1:
        args.actuator_name = next(iter(config.actuators))
    return args


def simulate_command(analysis: Analysis, regions: Sequence[RegionPlan], folder: Path | None,
                     name: str, outdir: str, *, planned_only: bool = False,
                     actuator_name: str | None = None) -> str:
    """The command that simulates the tested points plus the planned ones into ``outdir``
    (only the planned ones with ``planned_only``; ``actuator_name``: with that actuator of the
    campaign, ``--actuator-name``).

    ``folder`` is where the campaign is (its campaign.toml gives ``--campaign`` and, for a
    campaign the twin made, :func:`twin_arguments`; None: not read), ``name`` how the
    command names it (``--campaign NAME/campaign.toml``).
    """
    from ...twin.command import parse_simulate
    from ...twin.command import simulate_command as twin_command

    counts: dict[str, Counter[float]] = {}
    observers: dict[str, str] = {}
    for trial in analysis.trials:
        counts.setdefault(trial.body_region, Counter())[trial.speed_rpm] += 1
        observers.setdefault(trial.body_region, trial.online_observer)
    if planned_only:
        counts = {}
    for plan in regions:
        for p in plan.points:
            counts.setdefault(plan.key, Counter())[p.speed_rpm] += p.repetitions
    order = [k for k in dict.fromkeys([t.body_region for t in analysis.trials] + list(counts))
             if counts.get(k)]
    points = [(k, v, n) for k in order for v, n in sorted(counts.get(k, Counter()).items())]
    online = [observers.get(k, "hosm") if observers.get(k) in ("simple", "hosm") else "hosm"
              for k in order]
    args = parse_simulate(["simulate", "OUTDIR"])  # fixed words: the defaults, nothing parsed
    if folder is not None and (Path(folder) / "campaign.toml").is_file():
        config = campaign_of(folder)
        if config is not None and config.simulation is not None:
            # a campaign the twin made: its [simulation] record reproduces it, and the
            # command names no folder (metrics.json is the same however the folder is given)
            args = twin_arguments(config, args)
        else:
            args.campaign = f"{name}/campaign.toml"
    args.outdir, args.points, args.online_observers = outdir, points, online
    args.regions = args.speeds = args.repetitions = None
    if actuator_name is not None:
        args.actuator_name = actuator_name
    return twin_command(args)
