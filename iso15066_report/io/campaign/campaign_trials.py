"""campaign.toml's ``[trials]`` table: its rows (one per trial file), the campaign's speed axis
they set (``speed_rpm``: the motor speed of an actuator rig, ``speed_mm_s``: the contact speed of
a robot arm; one campaign, one axis) and each row's contact point.
"""

from __future__ import annotations

from typing import Any

from pydantic import ValidationError

from ...errors import CampaignConfigError
from ...core.standard.speed_axis import CONTACT_SPEED_MM_S, MOTOR_RPM
from .application import ApplicationSection
from .campaign_sections import TrialEntry
from .config_messages import format_validation_error
from ..ranges import MAX_TRIALS


def trial_rows(data: dict[str, Any], source: str) -> dict[str, TrialEntry]:
    """The ``[trials]`` rows by file name, each validated as a :class:`TrialEntry`.

    Raises
    ------
    CampaignConfigError
        ``[trials]`` or a row not a table, more than :data:`.ranges.MAX_TRIALS` rows, or a
        row's bad key or value (named).
    """
    trials_raw = data.get("trials", {})
    if not isinstance(trials_raw, dict):
        raise CampaignConfigError(f"{source}: [trials] must be a table of file names")
    if len(trials_raw) > MAX_TRIALS:
        raise CampaignConfigError(f"{source}: [trials] has {len(trials_raw)} rows, more than "
                                  f"the {MAX_TRIALS} a campaign may list")
    trials: dict[str, TrialEntry] = {}
    for name, row in trials_raw.items():
        if not isinstance(row, dict):
            raise CampaignConfigError(f"{source}: [trials.{name!r}] must be a table")
        try:
            trials[name] = TrialEntry.model_validate(row)
        except ValidationError as error:
            raise CampaignConfigError(
                format_validation_error(source, f"trials.{name}", error, TrialEntry)
            ) from error
    return trials


def _rows_words(names: list[str]) -> str:
    """The first six row names, and how many more."""
    shown = ", ".join(repr(n) for n in names[:6])
    return shown + (f" and {len(names) - 6} more" if len(names) > 6 else "")


def speed_axis(data: dict[str, Any], trials: dict[str, TrialEntry],
                application: ApplicationSection | None, source: str) -> str:
    """The campaign's speed axis from its ``[trials]`` rows (``motor_rpm`` when they give
    ``speed_rpm`` or there are none, ``contact_speed_mm_s`` when they give ``speed_mm_s``).

    Raises
    ------
    CampaignConfigError
        Rows mixing the two (naming both sets), or a contact-speed campaign with an
        ``[actuator]`` / ``[actuators]`` section or an operating speed in rpm (no actuator
        converts between motor and contact speed there).
    """
    by_rpm = [name for name, row in trials.items() if row.speed_rpm is not None]
    by_mm_s = [name for name, row in trials.items() if row.speed_mm_s is not None]
    if by_rpm and by_mm_s:
        raise CampaignConfigError(
            f"{source}: the [trials] rows mix two speed axes: {_rows_words(by_mm_s)} "
            f"{'gives' if len(by_mm_s) == 1 else 'give'} speed_mm_s (contact speed), "
            f"{_rows_words(by_rpm)} {'gives' if len(by_rpm) == 1 else 'give'} speed_rpm "
            "(motor speed); a campaign's fit needs one axis: give every row the same one "
            "(speed_mm_s for a robot arm without motor signals, speed_rpm for an actuator rig)")
    if not by_mm_s:
        return MOTOR_RPM
    rig = [f"[{name}]" for name in ("actuator", "actuators") if name in data]
    if rig:
        raise CampaignConfigError(
            f"{source}: the [trials] rows give contact speeds (speed_mm_s), but the campaign "
            f"has {' and '.join(rig)}: a contact-speed campaign is a robot arm whose motor "
            "signals are not recorded, its speeds are not converted with an actuator; remove "
            f"{' and '.join(rig)}, or give the rows' motor speeds as speed_rpm")
    rpm = [] if application is None else application.rpm_keys()
    if rpm:
        raise CampaignConfigError(
            f"{source}: {', '.join(repr(k) for k in rpm)}: an operating speed in rpm on a "
            "campaign whose [trials] rows give contact speeds (speed_mm_s): no actuator "
            "converts a motor speed to the contact speed; give operating_contact_speed_mm_s "
            "[mm/s] or operating_contact_speed [m/s]")
    return CONTACT_SPEED_MM_S


def check_contact_point(application: ApplicationSection | None, name: str, entry: TrialEntry,
                        source: str) -> None:
    """A ``[trials]`` row's contact point is one of ``[application.contact_points]``, on the
    row's body region."""
    if entry.contact_point is None:
        return
    points = {} if application is None else application.contact_points
    on_region = ", ".join(n for n, p in points.items() if p.body_region == entry.body_region)
    point = points.get(entry.contact_point)
    if point is None or point.body_region != entry.body_region:
        where = "not in [application.contact_points]" if point is None else \
            f"on {point.body_region}"
        raise CampaignConfigError(
            f"{source}: [trials.{name!r}] contact_point {entry.contact_point!r} is {where} "
            f"(contact points on {entry.body_region}: {on_region or 'none'})")
