"""What a format reader hands over before validation: :class:`DecodedLog` (SI arrays)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...core.actuator.model import ActuatorParams, ControllerParams
from .trial import TrialMeta


@dataclass
class DecodedLog:
    """Signals of one trial file in SI units, times in seconds from the log's start.

    ``meta``, ``actuator`` and ``controller`` are what the file itself carries (None when it
    carries nothing); ``error`` is the low-level error that cut a truncated file short.
    """

    path: str
    sha256: str
    t: np.ndarray
    motor_position: np.ndarray
    motor_torque: np.ndarray
    force_t: np.ndarray
    force: np.ndarray
    motor_velocity: np.ndarray | None = None
    load_position: np.ndarray | None = None
    online_estimate: np.ndarray | None = None
    meta: TrialMeta | None = None
    actuator: ActuatorParams | None = None
    controller: ControllerParams | None = None
    start_time_ns: int | None = None
    error: Exception | None = None
    warnings: list[str] = field(default_factory=list)
    force_source: str = ""
    """Where the force was read and which mapping key selects another (for messages)."""
    actuator_mismatch: str = ""
    """The file's record names another actuator than the one it is analysed with."""
    record_conflict: str = ""
    motor_signals: bool = True
    """False for a device-only trial (force, and pressure, but no control log): ``t`` is the
    device clock and the motor arrays are placeholders that nothing reads."""
    """The campaign's ``[trials]`` row contradicts the file's record (both values named)."""


def optional_signal(values: np.ndarray | None) -> np.ndarray | None:
    """An optional signal, None when absent or entirely NaN (our writers' "not logged")."""
    if values is None or values.size == 0 or bool(np.all(np.isnan(values))):
        return None
    return values
