"""The planner's ``iso15066-report simulate`` command: the tested points plus the planned ones
on the virtual twin, so plan -> simulate -> analyze rehearses a plan (:mod:`.plan`).

For a campaign the twin made, the command at the top of its campaign.toml is read back
(:func:`regeneration_command`), so the seed, observers and options stay and the tested trials
come out identical; otherwise the command names the campaign's campaign.toml.
"""

from __future__ import annotations

import shlex
from collections import Counter
from pathlib import Path
from typing import Sequence

from ..record import Analysis, RegionPlan


def regeneration_command(folder: Path) -> list[str] | None:
    """The ``iso15066-report simulate`` command at the top of ``folder``'s campaign.toml (what
    the twin writes there), split into words; None for a campaign the twin did not make."""
    toml = Path(folder) / "campaign.toml"
    try:
        with toml.open(encoding="utf-8") as handle:
            head = [handle.readline(), handle.readline()]
    except OSError:
        return None
    if not head[0].startswith("# Simulated campaign") or not head[1].startswith("#"):
        return None
    words = shlex.split(head[1].lstrip("#").strip())
    return words if words[:2] == ["iso15066-report", "simulate"] else None


def simulate_command(analysis: Analysis, regions: Sequence[RegionPlan], folder: Path | None,
                     name: str, outdir: str, *, planned_only: bool = False,
                     actuator_name: str | None = None) -> str:
    """The command that simulates the tested points plus the planned ones into ``outdir``
    (only the planned ones with ``planned_only``; ``actuator_name``: with that actuator of the
    campaign, ``--actuator-name``).

    ``folder`` is where the campaign is (its campaign.toml is read for the command the twin
    wrote there; None: not read), ``name`` how the command names it (``--campaign
    NAME/campaign.toml`` for a campaign the twin did not make).
    """
    from ..twin.command import parse_simulate, simulate_plan
    from ..twin.command import simulate_command as twin_command

    counts: dict[str, Counter[float]] = {}
    observers: dict[str, str] = {}
    for trial in analysis.trials:
        counts.setdefault(trial.body_region, Counter())[trial.speed_rpm] += 1
        observers.setdefault(trial.body_region, trial.online_observer)
    words = None if folder is None else regeneration_command(Path(folder))
    args = None
    if words is not None:
        args = parse_simulate(words[1:])
        original = simulate_plan(args)  # fills the defaults; the exact tested points
        counts = {}
        for s in original.scenarios:  # type: ignore[attr-defined]
            counts.setdefault(s.body_region, Counter())[s.speed_rpm] += 1
            observers[s.body_region] = s.online_observer
    if planned_only:
        counts = {}
    for plan in regions:
        for p in plan.points:
            if p.purpose == "missing" and words is not None and not planned_only:
                continue  # the twin's own command already lists the trials missing here
            counts.setdefault(plan.key, Counter())[p.speed_rpm] += p.repetitions
    order = [k for k in dict.fromkeys([t.body_region for t in analysis.trials] + list(counts))
             if counts.get(k)]
    points = [(k, v, n) for k in order for v, n in sorted(counts.get(k, Counter()).items())]
    online = [observers.get(k, "hosm") if observers.get(k) in ("simple", "hosm") else "hosm"
              for k in order]
    if args is None:
        has_toml = folder is not None and (Path(folder) / "campaign.toml").is_file()
        args = parse_simulate(
            ["simulate", outdir]
            + (["--campaign", f"{name}/campaign.toml"] if has_toml else []))
    args.outdir, args.points, args.online_observers = outdir, points, online
    args.regions = args.speeds = args.repetitions = None
    if actuator_name is not None:
        args.actuator_name = actuator_name
    return twin_command(args)
