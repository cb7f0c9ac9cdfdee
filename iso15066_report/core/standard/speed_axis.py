"""The campaign's speed axis: the unit its trial speeds, fits, bounds and permissible speed are
in ("Two kinds of campaign").

- ``motor_rpm``: an actuator rig; the commanded motor speed [rpm] of each trial
  (``[trials] speed_rpm`` or the file's record). A contact-point speed is converted with the
  actuator's gear ratio and lever arm where one is printed.
- ``contact_speed_mm_s``: a robot arm whose motor signals are not recorded; the speed of the
  contact point [mm/s] the lab set for each trial (``[trials] speed_mm_s``). No actuator is
  known, so nothing is converted to or from rpm.

The numbers keep their place in the record (``speed_rpm`` fields hold the axis's value);
``Analysis.speed_axis`` (metrics.json ``speed_axis``) names the unit. Every speed printed goes
through :func:`speed_text` (or :func:`unit`), which reads the axis of the campaign being
analysed or rendered: :func:`using` sets it (the analysis from ``campaign.toml``, the report
and the terminal from ``Analysis.speed_axis``).

>>> speed_text(2450.0)
'2450 rpm'
>>> with using(CONTACT_SPEED_MM_S):
...     speed_text(238.64), unit(), speed_text(0.2 * 1000, 1)
('239 mm/s', 'mm/s', '200.0 mm/s')
"""

from __future__ import annotations

import contextlib
import contextvars
from typing import Iterator, Literal

SpeedAxis = Literal["motor_rpm", "contact_speed_mm_s"]
MOTOR_RPM: SpeedAxis = "motor_rpm"
CONTACT_SPEED_MM_S: SpeedAxis = "contact_speed_mm_s"
AXES: tuple[SpeedAxis, ...] = (MOTOR_RPM, CONTACT_SPEED_MM_S)
#: The printed unit of each axis.
UNITS: dict[str, str] = {MOTOR_RPM: "rpm", CONTACT_SPEED_MM_S: "mm/s"}
#: The axis in words (method sections, the speed column's heading).
WORDS: dict[str, str] = {MOTOR_RPM: "commanded motor speed",
                         CONTACT_SPEED_MM_S: "contact speed of the robot at the contact point"}

_CURRENT: contextvars.ContextVar[str] = contextvars.ContextVar("speed_axis", default=MOTOR_RPM)


def current() -> str:
    """The axis of the campaign being analysed or rendered (default ``motor_rpm``)."""
    return _CURRENT.get()


def is_contact() -> bool:
    """True on a contact-speed (mm/s) axis: no actuator, no rpm, no conversion."""
    return _CURRENT.get() == CONTACT_SPEED_MM_S


def unit(axis: str | None = None) -> str:
    """The printed unit of ``axis`` (default the current one): ``"rpm"`` or ``"mm/s"``."""
    return UNITS[axis or _CURRENT.get()]


def speed_text(value: float, digits: int = 0, space: str = " ") -> str:
    """``value`` with the current axis's unit (``"2450 rpm"``, ``"239 mm/s"``)."""
    return f"{value:.{digits}f}{space}{unit()}"


@contextlib.contextmanager
def using(axis: str | None) -> Iterator[None]:
    """Print speeds in ``axis`` inside the block (None: leave the current one)."""
    if axis is None:
        yield
        return
    if axis not in UNITS:
        raise ValueError(f"unknown speed axis {axis!r} (known: {', '.join(AXES)})")
    token = _CURRENT.set(axis)
    try:
        yield
    finally:
        _CURRENT.reset(token)
