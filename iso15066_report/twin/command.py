"""The ``simulate`` subcommand: its arguments, the canonical command line that regenerates a
campaign (written at the top of its campaign.toml), the :class:`~.campaign_plan.CampaignPlan` the
arguments describe, and the run. The planner (:mod:`iso15066_report.assessment.plan.plan`) reads and
extends the same command, so it lives here in the twin layer rather than in :mod:`.cli`.

Light to import (argparse, shlex): the twin itself is imported when a plan is made.
"""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Sequence

from ..arguments import OBSERVER_OPTIONS, positive_float, positive_int
from ..exit_codes import EXIT_PASS

if TYPE_CHECKING:
    from ..core.actuator.model import ActuatorParams
    from ..io.campaign.campaign import CampaignConfig

SIMULATE_EXAMPLES = """\
examples:
  iso15066-report simulate twin_logs
      abdomen at 2000..6000 rpm, 2 repetitions, HOSM online, ROS 2 MCAP files
  iso15066-report simulate twin_logs --regions abdomen chest skull_and_forehead \\
      --online-observer hosm simple --format csv --jobs 2 --force
      three regions, the online observer alternating by region, CSV pairs, 2 processes
  iso15066-report simulate twin_logs --campaign mine/campaign.toml --speeds 2000 4000 6000
      the actuator, controller and observer of an existing campaign
  iso15066-report simulate twin_logs --observer-hosm-gain 400
      HOSM gain N = 400 instead of Table 2's 50, online and in campaign.toml [observer]
  iso15066-report simulate twin_logs --points chest:3000:3 chest:3650:3 abdomen:5500:3
      measuring points as `iso15066-report plan` lists them (region:rpm:trials)

The same options and seed give byte-identical files (--jobs only changes the speed);
campaign.toml starts with the command that regenerates the folder.
"""


def measuring_point(text: str) -> tuple[str, float, int]:
    """``REGION:RPM:N`` -> (region, speed [rpm], repetitions)."""
    parts = text.split(":")
    if len(parts) != 3:
        raise argparse.ArgumentTypeError(f"expected REGION:RPM:N, got {text!r}")
    region, speed, count = parts
    try:
        value = positive_float(speed)
        repetitions = positive_int(count)
    except argparse.ArgumentTypeError as error:
        raise argparse.ArgumentTypeError(f"{text!r}: {error}") from None
    try:
        from ..core.standard.iso import region_key

        key = region_key(region)
    except (KeyError, ValueError) as error:
        raise argparse.ArgumentTypeError(f"{text!r}: {error}") from None
    return key, value, repetitions


def operating_point(text: str) -> tuple[str, float]:
    """``REGION:RPM`` -> (region key, operating motor speed [rpm])."""
    parts = text.split(":")
    if len(parts) != 2:
        raise argparse.ArgumentTypeError(f"expected REGION:RPM, got {text!r}")
    try:
        value = positive_float(parts[1])
        from ..core.standard.iso import region_key

        key = region_key(parts[0])
    except (argparse.ArgumentTypeError, KeyError, ValueError) as error:
        raise argparse.ArgumentTypeError(f"{text!r}: {error}") from None
    return key, value


def register(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    p = sub.add_parser(
        "simulate",
        help="run the virtual twin and write a simulated campaign folder",
        description=(
            "Simulate collision tests with the virtual twin (double-inertia actuator Eq. 4, "
            "impedance controller Eq. 21 with the online observer, LSPB move 180 -> 270 deg "
            "into a pad with the body region's spring constant) and write OUTDIR/campaign.toml "
            "plus one trial file per body region, speed and repetition."
        ),
        epilog=SIMULATE_EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("outdir", metavar="OUTDIR", help="campaign folder to write (created)")
    p.add_argument("--regions", nargs="+", default=None, metavar="REGION",
                   help="body regions (ISO/TS 15066 keys or names; default abdomen)")
    p.add_argument("--speeds", nargs="+", type=positive_float, default=None, metavar="RPM",
                   help="commanded MOTOR speeds [rpm] (default 2000 3000 4000 5000 6000)")
    p.add_argument("--repetitions", type=positive_int, default=None, metavar="N",
                   help="repetitions per region and speed (default 2)")
    p.add_argument("--points", nargs="+", type=measuring_point, default=None,
                   metavar="REGION:RPM:N",
                   help="measuring points instead of --regions x --speeds x --repetitions: "
                        "N trials of REGION at RPM each (what `iso15066-report plan` prints), "
                        "e.g. chest:3000:3 chest:3650:3; the regions take --online-observer "
                        "in the order they first appear")
    p.add_argument("--operating-speed", nargs="+", type=operating_point, default=None,
                   dest="operating_speeds", metavar="REGION:RPM",
                   help="the application's operating motor speed per region, written to "
                        "campaign.toml [application.regions.REGION] (the verdict is about it)")
    p.add_argument("--application", default=None, metavar="TEXT",
                   help="description of the application, campaign.toml [application]")
    p.add_argument("--head-contact-prevented", default=None, metavar="TEXT",
                   help="how the application prevents transient head contact by design, "
                        "campaign.toml [application] head_contact_prevented_by_design (without "
                        "it an operating speed on skull, forehead or face is not permissible)")
    p.add_argument("--online-observer", nargs="+", choices=("simple", "hosm"), default=["hosm"],
                   dest="online_observers", metavar="NAME",
                   help="observer feeding the controller, cycled over the regions "
                        "(simple or hosm; default hosm)")
    p.add_argument("--format", dest="fmt", choices=("ros2-mcap", "json-mcap", "csv"),
                   default="ros2-mcap", help="trial file format (default ros2-mcap)")
    p.add_argument("--seed", type=int, default=0, help="campaign seed (default 0)")
    p.add_argument("--start-angle", type=float, default=None, metavar="DEG",
                   help="where the move starts [deg] (default 180, seed Section 5.3; the pad is at "
                        "225): a later start shortens the approach, and the log, at low speeds")
    p.add_argument("--campaign", metavar="TOML", default=None,
                   help="take [actuator], [controller] and [observer] from this campaign.toml "
                        "(default: the paper's Table 2)")
    p.add_argument("--actuator-name", metavar="NAME", default=None,
                   help="name the actuator: campaign.toml writes [actuators.NAME] and every "
                        "trial's record names it (with --campaign: take that campaign's "
                        "[actuators.NAME]); folders of several such campaigns make one "
                        "campaign of several actuators")
    p.add_argument("--twin", default=None, metavar="FILE",
                   help="the twin calibrated to a rig (the [twin] block iso15066-report "
                        "calibrate writes): its pads per body region and the rig's inertia "
                        "(default: Table A.3's springs and the campaign's model)")
    for option, field, text in OBSERVER_OPTIONS:  # the same names as analyze's
        p.add_argument(option, dest=f"observer_{field}", type=positive_float, default=None,
                       metavar="X", help=f"{text}, online and in campaign.toml [observer] "
                                         "(default: --campaign's, else Table 2)")
    p.add_argument("--jobs", "-j", type=positive_int, default=1, metavar="N",
                   help="trials simulated in N parallel processes (default 1)")
    p.add_argument("--force", action="store_true",
                   help="replace the campaign.toml and trial files already in OUTDIR")
    p.add_argument("--quiet", "-q", action="store_true", help="no progress bar")
    p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                   help="show tracebacks on errors")
    p.set_defaults(func=run_simulate)


def simulate_command(args: argparse.Namespace) -> str:
    """The canonical command line that regenerates what ``args`` writes (no --jobs/--force)."""
    import shlex

    def number(value: float) -> str:
        return f"{value:g}"

    parts = ["iso15066-report", "simulate", args.outdir]
    if args.points is not None:
        parts += ["--points", *(f"{r}:{number(v)}:{n}" for r, v, n in args.points)]
    else:
        parts += ["--regions", *args.regions, "--speeds", *map(number, args.speeds),
                  "--repetitions", str(args.repetitions)]
    if getattr(args, "operating_speeds", None):
        parts += ["--operating-speed", *(f"{r}:{number(v)}" for r, v in args.operating_speeds)]
    if getattr(args, "application", None):
        parts += ["--application", args.application]
    if getattr(args, "head_contact_prevented", None):
        parts += ["--head-contact-prevented", args.head_contact_prevented]
    parts += ["--online-observer", *args.online_observers, "--format", args.fmt,
              "--seed", str(args.seed)]
    if getattr(args, "start_angle", None) is not None:
        parts += ["--start-angle", number(args.start_angle)]
    if args.campaign is not None:
        parts += ["--campaign", args.campaign]
    if getattr(args, "actuator_name", None) is not None:
        parts += ["--actuator-name", args.actuator_name]
    if getattr(args, "twin", None) is not None:
        parts += ["--twin", args.twin]
    for option, field, _ in OBSERVER_OPTIONS:
        value = getattr(args, f"observer_{field}", None)
        if value is not None:
            parts += [option, number(value)]
    return shlex.join(parts)


def simulate_plan(args: argparse.Namespace) -> "object":
    """The :class:`~iso15066_report.twin.campaign_plan.CampaignPlan` the arguments describe."""
    from .campaign_plan import plan_campaign, plan_points

    _points_or_grid(args)
    parameters = _model_parameters(args)
    try:
        if args.points is not None:
            plan = plan_points(args.points, online_observers=args.online_observers,
                               seed=args.seed, command=simulate_command(args), **parameters)
        else:
            plan = plan_campaign(args.regions, args.speeds, args.repetitions,
                                 online_observers=args.online_observers, seed=args.seed,
                                 command=simulate_command(args), **parameters)
        if getattr(args, "operating_speeds", None) or getattr(args, "application", None):
            plan = _with_application(plan, args)
        name = getattr(args, "actuator_name", None)
        if name is not None:
            plan = _with_actuator_name(plan, name)
        if getattr(args, "twin", None) is not None:
            plan = _with_twin(plan, args.twin)
        return plan
    except ValueError as error:
        from ..errors import CampaignConfigError

        raise CampaignConfigError(f"simulate: {error}") from error


def _points_or_grid(args: argparse.Namespace) -> None:
    """The trials are ``--points``, or the grid ``--regions`` x ``--speeds`` x
    ``--repetitions``, never both: raises when both are given, else fills in the grid's
    defaults (abdomen; 2000 to 6000 rpm in steps of 1000; 2 repetitions) in ``args``."""
    if args.points is not None:
        given = [o for o, v in (("--regions", args.regions), ("--speeds", args.speeds),
                                ("--repetitions", args.repetitions)) if v is not None]
        if given:
            from ..errors import CampaignConfigError

            raise CampaignConfigError(f"simulate: --points replaces {', '.join(given)}; "
                                      "give one or the other")
    else:
        args.regions = ["abdomen"] if args.regions is None else args.regions
        args.speeds = [2000.0, 3000.0, 4000.0, 5000.0, 6000.0] if args.speeds is None else args.speeds
        args.repetitions = 2 if args.repetitions is None else args.repetitions


def _model_parameters(args: argparse.Namespace) -> dict[str, object]:
    """The plan's keyword arguments besides the trials: ``--start-angle``; with
    ``--campaign``, that campaign's actuator, controller and observer besides it; then the
    ``--observer-*`` gains over the observer (or over Table 2's)."""
    parameters: dict[str, object] = {}
    if getattr(args, "start_angle", None) is not None:
        parameters["start_angle_deg"] = float(args.start_angle)
    if args.campaign is not None:
        from pathlib import Path

        from ..io.campaign.campaign import load_campaign_config

        config = load_campaign_config(Path(args.campaign))
        parameters.update(actuator=_campaign_actuator(config, args),
                          controller=config.controller, observer=config.observer)
    gains = {field: getattr(args, f"observer_{field}") for _, field, _ in OBSERVER_OPTIONS
             if getattr(args, f"observer_{field}", None) is not None}
    if gains:  # --observer-*: over --campaign's [observer] (or Table 2)
        import dataclasses

        from ..core.observers.estimators import ObserverParams

        base = parameters.get("observer", ObserverParams())
        parameters["observer"] = dataclasses.replace(base, **gains)  # type: ignore[arg-type]
    return parameters


def _campaign_actuator(config: "CampaignConfig", args: argparse.Namespace) -> "ActuatorParams":
    """The actuator of ``--campaign``'s campaign.toml: its ``[actuator]``, or when it names
    actuators, ``[actuators.NAME]`` of ``--actuator-name`` (or of the only one)."""
    if not config.actuators:
        return config.actuator
    from ..errors import CampaignConfigError

    actuators = config.actuators
    name = getattr(args, "actuator_name", None)
    if name is None and len(actuators) > 1:
        raise CampaignConfigError(
            f"simulate: {args.campaign} has several actuators "
            f"({', '.join(sorted(actuators))}): choose one with --actuator-name")
    name = name if name is not None else next(iter(actuators))
    if name not in actuators:
        raise CampaignConfigError(
            f"simulate: {args.campaign} has no [actuators.{name}] (known actuators: "
            f"{', '.join(sorted(actuators))})")
    return actuators[name]


def _with_application(plan: "object", args: argparse.Namespace) -> "object":
    """``plan`` with campaign.toml ``[application]`` from ``--application``,
    ``--operating-speed`` (one per region) and ``--head-contact-prevented``."""
    import dataclasses

    from ..io.campaign.application import ApplicationSection, OperatingSpeed

    regions = {key: OperatingSpeed(operating_speed_rpm=rpm)
               for key, rpm in (args.operating_speeds or ())}
    if len(regions) != len(args.operating_speeds or ()):
        raise ValueError("--operating-speed gives a region twice")
    return dataclasses.replace(plan, application=ApplicationSection(  # type: ignore[type-var]
        description=args.application or "", regions=regions,
        head_contact_prevented_by_design=getattr(args, "head_contact_prevented", None)))


def _with_actuator_name(plan: "object", name: str) -> "object":
    """``plan`` naming its actuator ``name`` (``--actuator-name``: 1 to
    :data:`~iso15066_report.io.ranges.MAX_ACTUATOR_NAME` printable characters)."""
    import dataclasses

    from ..io.ranges import MAX_ACTUATOR_NAME

    if not name.strip() or len(name) > MAX_ACTUATOR_NAME or not name.isprintable():
        raise ValueError(f"--actuator-name {name[:60]!r} must be 1 to "
                         f"{MAX_ACTUATOR_NAME} printable characters")
    return dataclasses.replace(plan, actuator_name=name)  # type: ignore[type-var]


def _with_twin(plan: "object", path: str) -> "object":
    """``plan`` on the calibrated twin of ``path``: each trial's pad and the rig's inertia (and
    the controller's reaction when the calibration fitted it)."""
    import dataclasses

    from .calibrated import load_twin

    twin = load_twin(path)
    scenarios = tuple(dataclasses.replace(s, **twin.scenario_options(s.body_region))
                      for s in plan.scenarios)  # type: ignore[attr-defined]
    plan = dataclasses.replace(plan, scenarios=scenarios)  # type: ignore[type-var]
    if twin.reaction is not None:
        plan = dataclasses.replace(plan, controller=dataclasses.replace(  # type: ignore[type-var]
            plan.controller, inertia_ratio=twin.reaction))  # type: ignore[attr-defined]
    return plan


def run_simulate(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .campaign import write_campaign

    plan = simulate_plan(args)
    # FileExistsError (an OSError) when OUTDIR holds a campaign and --force is not given.
    paths = write_campaign(plan, Path(args.outdir), args.fmt, jobs=args.jobs,  # type: ignore[arg-type]
                           overwrite=args.force, progress=not args.quiet)
    size = sum(p.stat().st_size for p in paths)
    print(f"wrote campaign.toml and {len(plan.scenarios)} trials ({len(paths) - 1} files, "  # type: ignore[attr-defined]
          f"{size / 1e6:.2f} MB) to {args.outdir}")
    return EXIT_PASS


def parse_simulate(words: Sequence[str]) -> argparse.Namespace:
    """``simulate OUTDIR ...`` (the words after ``iso15066-report``) parsed as the command line
    parses them: the defaults of every option filled in."""
    parser = argparse.ArgumentParser(prog="iso15066-report")
    register(parser.add_subparsers(dest="command", metavar="COMMAND", required=True))
    return parser.parse_args(list(words))
