"""The one record every reader returns: :class:`Trial` (SI units, float64 arrays).

:class:`TrialMeta` is what a trial is, resolved: SI units, the speed on the campaign's axis,
its id, the file it was read from. A ``campaign.toml`` ``[trials]`` row
(:class:`~iso15066_report.io.campaign.campaign_sections.TrialEntry`) is the lab's input it is
resolved from, a separate type (its units, optional and alternative fields, ranges) whose
module names every field that differs between the two.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...core.actuator.model import ActuatorParams, ControllerParams


@dataclass(frozen=True)
class TrialMeta:
    """What a trial is: which body region, at which commanded speed, which repetition.

    Attributes
    ----------
    trial_id : str
        Unique within the campaign (default: the file stem).
    body_region : str
        Canonical key of :data:`iso15066_report.core.standard.iso.BODY_REGIONS`.
    speed_rpm : float
        [rpm] commanded motor speed.
    repetition : int
        1-based repetition index at this region and speed.
    online_observer : str
        Observer that ran online in the controller (``"simple"``, ``"hosm"`` or ``"none"``).
    source_file : str
        File name (relative to the campaign folder) the trial was read from.
    sha256 : str
        SHA-256 of that file (hex), for the report's traceability appendix.
    start_time_ns : int or None
        Wall-clock start of the recording [ns since the Unix epoch] when the log has one.
    contact_area : float or None
        [m^2] contact area of the pad, when known (enables the pressure check).
    location : int, str or None
        ISO/TS 15066 Table A.2 body location (number or name) within the region.
    peak_pressure : float or None
        [Pa] peak pressure measured for the trial, when given without a map.
    pressure_map : str or None
        Pressure-map file of the trial (relative to the campaign folder), when named.
    contact_point : str or None
        Name of the application's contact point (``[application.contact_points.NAME]``)
        the trial tests; None: its (actuator, body region) is the implicit contact point.
    actuator : str or None
        Name of the actuator (``[actuators.NAME]``): in a file's record the one it was
        recorded with; on a trial the reader returns, the one it is analysed with (None: the
        campaign's single unnamed ``[actuator]``).
    """

    trial_id: str
    body_region: str
    speed_rpm: float
    repetition: int = 1
    online_observer: str = "none"
    source_file: str = ""
    sha256: str = ""
    start_time_ns: int | None = None
    contact_area: float | None = None
    location: int | str | None = None
    peak_pressure: float | None = None
    pressure_map: str | None = None
    actuator: str | None = None
    contact_point: str | None = None


@dataclass(frozen=True, eq=False)
class GroundTruth:
    """What only a simulation knows, on the control clock ``Trial.t`` (readers never need it).

    Attributes
    ----------
    contact_torque : ndarray
        [N m] true load-side contact (disturbance) torque.
    load_position : ndarray
        [rad] true load angle.
    clock_offset : float or None
        [s] true device-to-control clock offset, ``t_control = t_device + offset``.
    """

    contact_torque: np.ndarray
    load_position: np.ndarray
    clock_offset: float | None = None

    def __eq__(self, other: object) -> bool:
        return (
            isinstance(other, GroundTruth)
            and self.clock_offset == other.clock_offset
            and _arrays_equal(self, other)
        )


_ARRAY_FIELDS = (
    "t",
    "motor_position",
    "motor_torque",
    "force_t",
    "force",
    "motor_velocity",
    "load_position",
    "online_estimate",
)


@dataclass(frozen=True, eq=False)
class Trial:
    """One collision test, as every reader returns it.

    Time is in seconds from the log's start; the force device has its own clock.

    Attributes
    ----------
    t : ndarray
        [s] control-loop sample times (nominal 1 kHz).
    motor_position : ndarray
        [rad] motor-side encoder angle.
    motor_torque : ndarray
        [N m] motor-side torque (current x torque constant when the log has current).
    force_t : ndarray
        [s] device sample times on the device's own clock (nominal 2 kHz).
    force : ndarray
        [N] measured contact force.
    meta : TrialMeta
    actuator : ActuatorParams
    controller : ControllerParams
    motor_velocity, load_position, online_estimate : ndarray or None
        [rad/s], [rad], [N m load side] optional signals.
    clock_offset : float or None
        [s] device-to-control clock offset found by alignment: ``t_control = t_device + offset``.
    warnings : tuple of str
        Non-fatal findings (a salvaged truncated file, ...), carried into the report.
    truth : GroundTruth or None
        Simulation ground truth; None for recordings.
    alignment_correlation : float or None
        [-] normalised correlation of force and model contact torque at ``clock_offset``
        (None without an alignment).
    actuator_mismatch : str
        Empty, or the sentence saying that the file's own record names another actuator
        (name or parameters) than ``actuator``, the one the trial is analysed with (the
        trial is then flagged, never PASS).
    record_conflict : str
        Empty, or the sentence naming each value where the campaign's ``[trials]`` row
        contradicts the file's own record (the trial is then flagged, never PASS).
    motor_signals : bool
        False for a device-only trial (the measuring device's force, and pressure, without a
        control log): ``t`` is then the device clock ``force_t`` and ``motor_position`` /
        ``motor_torque`` are zeros that nothing reads; the verdict stands on the force, the
        observers, the free-motion check and the clock alignment are not assessed.
    salvaged : bool
        True when the file was truncated and only its intact part was read (the trial is
        then flagged, never PASS: what followed the cut is not known).
    """

    t: np.ndarray
    motor_position: np.ndarray
    motor_torque: np.ndarray
    force_t: np.ndarray
    force: np.ndarray
    meta: TrialMeta
    actuator: ActuatorParams = field(default_factory=ActuatorParams)
    controller: ControllerParams = field(default_factory=ControllerParams)
    motor_velocity: np.ndarray | None = None
    load_position: np.ndarray | None = None
    online_estimate: np.ndarray | None = None
    clock_offset: float | None = None
    warnings: tuple[str, ...] = ()
    truth: GroundTruth | None = None
    alignment_correlation: float | None = None
    actuator_mismatch: str = ""
    record_conflict: str = ""
    motor_signals: bool = True
    salvaged: bool = False

    def __post_init__(self) -> None:
        for name in _ARRAY_FIELDS:
            value = getattr(self, name)
            if value is not None:
                array = np.ascontiguousarray(value, dtype=np.float64)
                array.setflags(write=False)
                object.__setattr__(self, name, array)

    def replace(self, **changes: Any) -> "Trial":
        """A copy with some fields changed (``dataclasses.replace``)."""
        return dataclasses.replace(self, **changes)

    @property
    def force_on_control_clock(self) -> np.ndarray:
        """[N] force resampled (linear interpolation) onto ``t`` using ``clock_offset``.

        Without an alignment (``clock_offset`` None) the two clocks are taken as equal.
        Outside the device's record the force is 0.
        """
        offset = 0.0 if self.clock_offset is None else self.clock_offset
        return np.interp(self.t, self.force_t + offset, self.force, left=0.0, right=0.0)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Trial):
            return NotImplemented
        scalars = ("meta", "actuator", "controller", "clock_offset", "warnings", "truth",
                   "alignment_correlation", "actuator_mismatch", "record_conflict",
                   "motor_signals", "salvaged")
        return all(getattr(self, n) == getattr(other, n) for n in scalars) and _arrays_equal(
            self, other
        )

    __hash__ = None  # type: ignore[assignment]


def _arrays_equal(a: object, b: object) -> bool:
    for f in dataclasses.fields(a):  # type: ignore[arg-type]
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            if x is None or y is None or not np.array_equal(x, y):
                return False
    return True
