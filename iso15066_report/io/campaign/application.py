"""``campaign.toml [application]``: what the verdict is about.

A campaign that brackets a limit has trials above it by design: that is how the permissible
speed is found (characterisation). The verdict of a test lab is about the application at the
speed it will run (validation). This section says which speed that is::

    [application]
    description = "pick-and-place cell, contact with the operator's chest and hands"
    operating_speed_rpm = 3000.0          # motor speed [rpm] ...
    # operating_contact_speed = 0.2       # ... or speed of the contact point [m/s]
    # operating_contact_speed_mm_s = 200  # ... or the same in mm/s

    [application.regions.chest]           # per body region where it differs
    operating_speed_rpm = 2500.0

Without the section (or without a speed for a region) the region is characterised, not
validated: the report gives "permissible up to X rpm" and asks for an operating speed.

ISO/TS 15066 (A.3.2) does not permit transient contact with the skull, forehead or face. An
operating speed on a head contact point is NOT PERMISSIBLE unless the section states why such
contact cannot happen::

    head_contact_prevented_by_design = "the arm works below 1.1 m, under the operator's shoulders"

Then the head trials are characterisation only, reported for information.

On a contact-speed campaign (``[trials] speed_mm_s``, :mod:`~iso15066_report.core.standard.speed_axis`)
the operating speed is a contact speed, compared with the trials' speeds directly
(:meth:`OperatingSpeed.axis_speed`: m/s x 1000, mm/s as given); a motor speed in rpm is an
error there (no actuator converts it).
"""

from __future__ import annotations

from pydantic import Field, field_validator, model_validator

from ...core.standard.iso import RAD_PER_S_PER_RPM
from ...core.standard.speed_axis import CONTACT_SPEED_MM_S
from .campaign_sections import known_region_key
from ..recordings.mapping import StrictModel

#: Longest description printed on the title page.
MAX_DESCRIPTION_CHARS = 2000


class OperatingSpeed(StrictModel):
    """One operating speed: motor rpm, or contact-point m/s or mm/s (one of them).

    Attributes
    ----------
    operating_speed_rpm : float
        [rpm] the motor speed at which the application runs, the speed the verdict validates.
    operating_contact_speed : float
        [m/s] the speed of the contact point instead (converted to motor rpm with the
        actuator's gear ratio and lever arm on an actuator rig; compared directly on a
        contact-speed campaign).
    operating_contact_speed_mm_s : float
        [mm/s] the speed of the contact point in mm/s (instead of motor rpm or m/s).
    """

    operating_speed_rpm: float | None = Field(None, gt=0.0, le=1e6, allow_inf_nan=False)
    operating_contact_speed: float | None = Field(None, gt=0.0, le=100.0, allow_inf_nan=False)
    operating_contact_speed_mm_s: float | None = Field(None, gt=0.0, le=1e5,
                                                       allow_inf_nan=False)

    @model_validator(mode="after")
    def _one_form(self) -> "OperatingSpeed":
        given = [self.operating_speed_rpm, self.operating_contact_speed,
                 self.operating_contact_speed_mm_s]
        if sum(v is not None for v in given) > 1:
            raise ValueError("give the operating speed as one of 'operating_speed_rpm', "
                             "'operating_contact_speed' [m/s] or "
                             "'operating_contact_speed_mm_s', not both")
        return self

    def contact_mm_s(self) -> float | None:
        """[mm/s] the operating contact speed as given (m/s x 1000), None when none is given
        in m/s or mm/s.

        >>> OperatingSpeed(operating_contact_speed=0.2).contact_mm_s()
        200.0
        """
        if self.operating_contact_speed_mm_s is not None:
            return float(self.operating_contact_speed_mm_s)
        if self.operating_contact_speed is not None:
            return float(self.operating_contact_speed) * 1000.0
        return None

    def axis_speed(self, axis: str, gear_ratio: float, lever_arm: float) -> float | None:
        """The operating speed on the campaign's speed axis: motor rpm (a contact speed
        converted with the actuator), or on a contact-speed axis the contact speed in mm/s
        (no conversion; an rpm there is refused when the campaign is loaded)."""
        if axis == CONTACT_SPEED_MM_S:
            return self.contact_mm_s()
        return self.motor_rpm(gear_ratio, lever_arm)

    def motor_rpm(self, gear_ratio: float, lever_arm: float) -> float | None:
        """[rpm] the operating motor speed: the rpm given, or the contact speed v [m/s] as
        ``i v / (l 2 pi / 60)`` (contact speed = l x load speed, load speed = motor / i).

        >>> round(OperatingSpeed(operating_contact_speed=0.2).motor_rpm(222.0, 0.145), 1)
        2924.1
        """
        if self.operating_speed_rpm is not None:
            return float(self.operating_speed_rpm)
        contact = self.contact_mm_s()
        if contact is not None:
            return contact / 1000.0 / (RAD_PER_S_PER_RPM * lever_arm) * gear_ratio
        return None


#: Longest contact point name and free text.
MAX_CONTACT_NAME = 80
MAX_CONTACT_TEXT = 500


class ContactPoint(OperatingSpeed):
    """``[application.contact_points.NAME]``: where the robot can touch whom.

    ``body_region`` (key, name or alias), ``location`` (its ISO/TS 15066 Table A.2 number),
    the operating speed (motor rpm, contact speed in m/s, or ``operating_contact_speed_mm_s``
    in mm/s), an optional ``direction`` and ``description``. Each contact point is one verdict.

    Attributes
    ----------
    body_region : str
        The ISO/TS 15066 body region the robot can touch there (key, printed name or alias).
    location : int
        Its ISO/TS 15066 Table A.2 location number (1 to 29): the pressure limits it is judged
        at, also for its trials that name no location.
    direction : str
        The direction of the robot's motion at the contact, in words.
    description : str
        What touches what, in words (printed in the report).
    """

    body_region: str
    location: int | None = Field(None, ge=1, le=29)
    direction: str = Field("", max_length=MAX_CONTACT_TEXT)
    description: str = Field("", max_length=MAX_CONTACT_TEXT)

    @field_validator("body_region")
    @classmethod
    def _known_region(cls, value: str) -> str:
        return known_region_key(value)



class ApplicationSection(OperatingSpeed):
    """``[application]``: the description, the operating speed, per-region speeds and the
    contact points."""

    #: The application in words (the cell, the task, who can be touched where), printed on
    #: the title page.
    description: str = Field("", max_length=MAX_DESCRIPTION_CHARS)
    #: ``[application.regions.NAME]``: an operating speed per body region where it differs
    #: from the section's.
    regions: dict[str, OperatingSpeed] = Field(default_factory=dict)
    #: ``[application.contact_points.NAME]``: the application's contact points, one verdict
    #: each (without them, each body region is one).
    contact_points: dict[str, ContactPoint] = Field(default_factory=dict)

    @field_validator("contact_points")
    @classmethod
    def _names(cls, value: dict[str, ContactPoint]) -> dict[str, ContactPoint]:
        for name in value:
            if not name.strip() or len(name) > MAX_CONTACT_NAME or not name.isprintable():
                raise ValueError(f"contact point name {name[:60]!r} must be 1 to "
                                 f"{MAX_CONTACT_NAME} printable characters")
        return value

    def points_of(self, key: str) -> list[str]:
        """The names of the contact points on body region ``key``, in the file's order."""
        return [name for name, point in self.contact_points.items() if point.body_region == key]

    def point_motor_rpm(self, name: str, key: str, gear_ratio: float,
                        lever_arm: float, axis: str = "motor_rpm") -> float | None:
        """The operating speed of contact point ``name`` (its own, else the region's, else the
        application's) on the speed ``axis``: [rpm] the motor speed, or [mm/s] the contact
        speed on a contact-speed campaign."""
        own = self.contact_points[name].axis_speed(axis, gear_ratio, lever_arm)
        return own if own is not None else self.region_motor_rpm(key, gear_ratio, lever_arm,
                                                                 axis)

    def rpm_keys(self) -> list[str]:
        """The keys giving an operating speed in rpm (``application.operating_speed_rpm``,
        ``application.regions.chest.operating_speed_rpm``, ...): refused on a contact-speed
        campaign, where no actuator converts them."""
        keys = ["application.operating_speed_rpm"] if self.operating_speed_rpm is not None \
            else []
        keys += [f"application.regions.{k}.operating_speed_rpm"
                 for k, v in self.regions.items() if v.operating_speed_rpm is not None]
        keys += [f"application.contact_points.{k}.operating_speed_rpm"
                 for k, v in self.contact_points.items() if v.operating_speed_rpm is not None]
        return keys

    #: How the application prevents transient contact with the head (skull, forehead, face) by
    #: design, in words (a guard, a working height): required for a head contact point with an
    #: operating speed, which is otherwise NOT PERMISSIBLE (ISO/TS 15066 A.3.2); the head trials
    #: are then for information only.
    head_contact_prevented_by_design: str | None = Field(None, max_length=MAX_DESCRIPTION_CHARS)

    @field_validator("head_contact_prevented_by_design")
    @classmethod
    def _reason_given(cls, value: str | None) -> str | None:
        if value is not None and not value.strip():
            raise ValueError("head_contact_prevented_by_design needs the reason: say how the "
                             "application prevents transient contact with the head")
        return None if value is None else value.strip()

    @field_validator("regions")
    @classmethod
    def _known_regions(cls, value: dict[str, OperatingSpeed]) -> dict[str, OperatingSpeed]:
        out: dict[str, OperatingSpeed] = {}
        given: dict[str, str] = {}
        for name, speed in value.items():
            key = known_region_key(name)
            if key in out:  # "Chest" and "chest": which speed holds would depend on the order
                raise ValueError(f"body region {key!r} given twice ({given[key]!r} and "
                                 f"{name!r}): give each region's operating speed once")
            out[key], given[key] = speed, name
        return out

    def region_motor_rpm(self, key: str, gear_ratio: float, lever_arm: float,
                         axis: str = "motor_rpm") -> float | None:
        """The operating speed of region ``key`` (its own, else the section's) on the speed
        ``axis``: [rpm] the motor speed, or [mm/s] the contact speed."""
        own = self.regions.get(key)
        if own is not None:
            speed = own.axis_speed(axis, gear_ratio, lever_arm)
            if speed is not None:
                return speed
        return self.axis_speed(axis, gear_ratio, lever_arm)
